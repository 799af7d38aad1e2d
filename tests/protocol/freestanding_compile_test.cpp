// Not a GoogleTest: compiled as freestanding C++11 (and by avr-g++ when present) to keep the
// protocol headers firmware-clean. It instantiates every function, as the firmware would.
#include "protocol/protocol.h"

namespace {

stride::protocol::Decoder g_decoder;  // static: zero-initialised, as in the firmware
uint16_t g_seq;

}  // namespace

uint16_t stride_protocol_freestanding_check(const uint8_t* rx, uint16_t rx_len, uint8_t* tx,
                                            uint16_t tx_size) {
  using namespace stride::protocol;
  uint16_t sent = 0;
  for (uint16_t i = 0; i < rx_len; ++i) {
    if (decoder_push(g_decoder, rx[i]) != kDecodeAccepted) continue;
    if (const JointCommandMsg* cmd = as_joint_command(g_decoder.msg)) {
      JointCommandSi si;
      joint_command_to_si(*cmd, si);
      sent = static_cast<uint16_t>(sent + encode_joint_command_si(si, g_seq++, tx, tx_size));
    } else if (const SetZeroMsg* z = as_set_zero(g_decoder.msg)) {
      SetZeroSi si;
      set_zero_to_si(*z, si);
      SetZeroMsg back;
      if (set_zero_from_si(si, back) == kConvertOk) {
        sent = static_cast<uint16_t>(sent + encode_set_zero(back, g_seq++, tx, tx_size));
      }
    } else if (const ConfigMsg* c = as_config(g_decoder.msg)) {
      sent = static_cast<uint16_t>(sent + encode_config(*c, g_seq++, tx, tx_size));
    } else if (const TelemetryMsg* t = as_telemetry(g_decoder.msg)) {
      TelemetrySi si;
      telemetry_to_si(*t, si);
      TelemetryMsg back;
      telemetry_from_si(si, back);
      sent = static_cast<uint16_t>(sent + encode_telemetry(back, g_seq++, tx, tx_size));
    } else {
      sent = static_cast<uint16_t>(
          sent + encode_message(g_decoder.msg, tx, tx_size) + encode_arm(g_seq, tx, tx_size) +
          encode_disarm(g_seq, tx, tx_size) + encode_heartbeat(g_seq, tx, tx_size));
    }
  }
  const uint32_t bad = rejected_total(g_decoder.stats);
  if (bad > 1000u) decoder_reset(g_decoder);
  return static_cast<uint16_t>(sent + crc16(tx, tx_size) + seq_delta(g_seq, 3));
}
