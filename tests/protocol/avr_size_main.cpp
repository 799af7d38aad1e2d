// Minimal AVR program for protocol_avr_size: the firmware's use of the protocol (decode commands
// byte by byte, encode one telemetry frame per cycle), so avr-size shows its flash and RAM cost.
#include "protocol/protocol.h"

namespace {

stride::protocol::Decoder g_decoder;  // .bss: the decoder's RAM
uint8_t g_tx[stride::protocol::kMaxFrameBytes];

}  // namespace

// Stand-ins for the UART data register and the servo, so nothing is optimised away.
volatile uint8_t g_uart_rx;
volatile uint8_t g_uart_tx;
volatile float g_q_des;

int main() {
  using namespace stride::protocol;
  uint16_t seq = 0;
  for (;;) {
    if (decoder_push(g_decoder, g_uart_rx) == kDecodeAccepted) {
      if (const JointCommandMsg* cmd = as_joint_command(g_decoder.msg)) {
        JointCommandSi si;
        joint_command_to_si(*cmd, si);
        g_q_des = si.joint[0].q_des_rad;
      }
    }
    TelemetrySi t = {};
    t.velocity_radps[0] = g_q_des;
    t.last_seq_received = g_decoder.last_seq;
    t.rx_rejected = static_cast<uint16_t>(rejected_total(g_decoder.stats));
    TelemetryMsg msg;
    telemetry_from_si(t, msg);
    const uint16_t n = encode_telemetry(msg, seq++, g_tx, sizeof g_tx);
    for (uint16_t i = 0; i < n; ++i) g_uart_tx = g_tx[i];
  }
}
