// AVR micro-benchmark for simavr (tests/simavr CycleBench): the firmware's hot functions, each
// between GPIOR0 markers with interrupts off, so SimBoard measures their exact CPU cycles.
// Inputs come from volatile memory so the compiler cannot fold the work away.
#include <avr/io.h>
#include <stdint.h>
#include <util/crc16.h>

#include "control/servo/fixed_servo.h"
#include "control/servo/joint_servo.h"
#include "control/servo/velocity_estimator.h"
#include "crc16_avr.h"  // before protocol.h: the decoder takes its CRC (as the firmware does)
#include "protocol/protocol.h"
// The firmware's own markers stay silent here: the bench brackets whole functions with its ids.
#define STRIDE_FW_MARK_BEGIN(id) (GPIOR0 = 40 + (id))
#define STRIDE_FW_MARK_END(id) (GPIOR0 = 0x80 | (40 + (id)))
#include "controller.h"

namespace servo = stride::servo;
namespace proto = stride::protocol;

volatile uint8_t g_bytes[64];
volatile float g_in[8];
volatile float g_sink;
volatile uint16_t g_sink16;

#define MARK_BEGIN(id) (GPIOR0 = (id))
#define MARK_END(id) (GPIOR0 = 0x80 | (id))

// Byte loops in functions of their own, as the firmware's receive loop: inside the large main()
// they would measure main's register spills instead.
// As the firmware's decode_rx(): runs of up to 16 bytes through decoder_push_bytes.
__attribute__((noinline)) uint8_t decode_bytes(proto::Decoder& d, const uint8_t* p, uint8_t n) {
  uint8_t r = 0;
  while (n > 0) {
    uint8_t used = 0;
    r = proto::decoder_push_bytes(d, p, n > 16 ? 16 : n, used);
    p += used;
    n = static_cast<uint8_t>(n - used);
  }
  return r;
}

uint8_t stride::firmware::g_crc16_split[512] __attribute__((aligned(256)));

int main() {
  for (uint8_t i = 0; i < 64; ++i) g_bytes[i] = static_cast<uint8_t>(i * 37u + 11u);
  for (uint8_t i = 0; i < 8; ++i) g_in[i] = 0.1f * static_cast<float>(i + 1);
  uint8_t buf[64];
  for (uint8_t i = 0; i < 64; ++i) buf[i] = g_bytes[i];

  // 1: CRC over 51 bytes (a telemetry frame), the AVR's table form; 2: the shift/xor form.
  MARK_BEGIN(1);
  uint16_t crc = proto::kCrcInit;
  for (uint8_t i = 0; i < 51; ++i) crc = proto::crc16_update(crc, buf[i]);
  MARK_END(1);
  g_sink16 = crc;
  MARK_BEGIN(2);
  crc = proto::kCrcInit;
  for (uint8_t i = 0; i < 51; ++i) crc = proto::crc16_update_bytewise(crc, buf[i]);
  MARK_END(2);
  g_sink16 = crc;

  const servo::MotorParams motor = {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f};
  const servo::JointLimits lim = {-1.7f, 2.2f, 5.0f, 1.0f, 0.2f};
  const servo::ServoCommand cmd = {servo::kModeActive, g_in[0], g_in[1], 20.0f, 0.1f, g_in[2]};
  const float q = g_in[3], qd = g_in[4];
  // 3: servo_update, active, with a MotorDrive derived once (the firmware's path).
  const servo::MotorDrive drive = servo::motor_drive(motor, 12.0f);
  MARK_BEGIN(3);
  servo::ServoOutput out = servo::servo_update(cmd, q, qd, lim, drive);
  MARK_END(3);
  g_sink = out.duty;
  // 4: the same through the MotorParams form (derives the drive per call: the simulation's path).
  MARK_BEGIN(4);
  out = servo::servo_update(cmd, q, qd, lim, motor, 12.0f);
  MARK_END(4);
  g_sink = out.duty;
  // 5: motor_drive itself.
  MARK_BEGIN(5);
  const servo::MotorDrive d2 = servo::motor_drive(motor, g_in[5]);
  MARK_END(5);
  g_sink = d2.duty_voltage_limit;

  // 6: estimator update, window 10, steady 4 ms period (memos hit), measured after warm-up.
  servo::VelocityEstimator est = {};
  const servo::VelocityEstimatorParams params = {100.0f, 10};
  float pos = 0.0f;
  for (uint8_t k = 0; k < 40; ++k) {
    pos += 0.00315f;
    servo::velocity_estimator_update(est, params, pos, 0.004f);
  }
  pos += g_in[6];
  MARK_BEGIN(6);
  g_sink = servo::velocity_estimator_update(est, params, pos, 0.004f);
  MARK_END(6);
  // 7: one soft-float division, 8: one multiplication, 9: int32 -> float.
  const float a = g_in[5], b = g_in[6];
  MARK_BEGIN(7);
  g_sink = a / b;
  MARK_END(7);
  MARK_BEGIN(8);
  g_sink = a * b;
  MARK_END(8);
  const int32_t n = static_cast<int32_t>(g_bytes[3]) * 1000;
  MARK_BEGIN(9);
  g_sink = static_cast<float>(n);
  MARK_END(9);
  // 10: CRC-16, 51 bytes, avr-libc's _crc_xmodem_update (inline asm, same update, init 0).
  MARK_BEGIN(10);
  crc = proto::kCrcInit;
  for (uint8_t i = 0; i < 51; ++i) crc = _crc_xmodem_update(crc, buf[i]);
  MARK_END(10);
  g_sink16 = crc;
  // 11: int32 x int32 -> int64, >> 16 back to int32; 12: int32 x int32 -> int32; 13: int16 x
  // int16 -> int32 (the fixed-point servo's multiplications).
  const int32_t x32 = static_cast<int32_t>(g_bytes[5]) * 100003L,
                y32 = static_cast<int32_t>(g_bytes[6]) * 7001L;
  volatile int32_t sink32;
  MARK_BEGIN(11);
  sink32 = static_cast<int32_t>((static_cast<int64_t>(x32) * y32) >> 16);
  MARK_END(11);
  MARK_BEGIN(12);
  sink32 = x32 * y32;
  MARK_END(12);
  const int16_t x16 = static_cast<int16_t>(x32), y16 = static_cast<int16_t>(y32);
  MARK_BEGIN(13);
  sink32 = static_cast<int32_t>(x16) * y16;
  MARK_END(13);
  (void)sink32;

  // 14: fixed_servo_update, active, inside every limit (the firmware's path since the 1 kHz
  // build); 15: fixed_velocity_update, W = 10, steady, filter on; 16: counts -> angle.
  const servo::EncoderConfig enc = {1993.6f};
  const servo::FixedJointLimits flim = servo::fixed_joint_limits_derive(lim, enc);
  const servo::FixedMotorDrive fdrive = servo::fixed_motor_drive_derive(motor, 12.0f);
  const servo::FixedServoCommand fcmd = {servo::kModeActive,
                                         static_cast<int16_t>(g_bytes[7] * 10),
                                         static_cast<int16_t>(g_bytes[8] * 5),
                                         2000,
                                         100,
                                         static_cast<int16_t>(g_bytes[9])};
  const int16_t fq = static_cast<int16_t>(g_bytes[10] * 7), fqd = static_cast<int16_t>(g_bytes[11]);
  MARK_BEGIN(14);
  const servo::FixedServoOutput fout = servo::fixed_servo_update(fcmd, fq, fqd, flim, fdrive);
  MARK_END(14);
  g_sink16 = static_cast<uint16_t>(fout.duty_e4);
  const servo::FixedVelocityParams fvp = servo::fixed_velocity_derive(params, enc, 1e-3f);
  servo::FixedVelocityEstimator fest;
  servo::fixed_velocity_reset(fest, 0);
  int32_t fc = 0;
  for (uint8_t k = 0; k < 40; ++k) servo::fixed_velocity_update(fest, fvp, fc += 2, 1);
  fc += g_bytes[12] & 3;
  MARK_BEGIN(15);
  sink32 = servo::fixed_velocity_update(fest, fvp, fc, 1);
  MARK_END(15);
  MARK_BEGIN(16);
  g_sink16 = static_cast<uint16_t>(servo::fixed_counts_to_angle_e4(fc, flim));
  MARK_END(16);

  // 17..21: the firmware's link and cycle work, exact (controller.h, the decoder, the encoder):
  // one JointCommand frame decoded byte by byte, handled, one armed 4-joint control cycle, the
  // telemetry fill and its encode.
  namespace fw = stride::firmware;
  static fw::Controller ctl;
  fw::crc16_fast_init();  // as main.cpp: before any frame is decoded
  fw::controller_init(ctl);
  static proto::Message cfg;
  cfg.type = proto::kMsgConfig;
  cfg.body.config.watchdog_timeout_ms = 50;
  cfg.body.config.velocity_window_samples = 10;
  cfg.body.config.velocity_cutoff_hz = 100.0f;
  cfg.body.config.encoder_counts_per_rev = 1993.6f;
  cfg.body.config.motor = {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f};
  for (uint8_t j = 0; j < 4; ++j) cfg.body.config.joint[j] = {-1.7f, 2.2f, 5.0f, 1.0f, 0.2f};
  int32_t counts[4] = {0, 0, 0, 0};
  fw::controller_handle(ctl, cfg, 0, counts);
  proto::Message zero = {};
  zero.type = proto::kMsgSetZero;
  zero.body.set_zero.joint_mask = 0x0F;
  fw::controller_handle(ctl, zero, 0, counts);
  proto::Message arm = {};
  arm.type = proto::kMsgArm;
  fw::controller_handle(ctl, arm, 0, counts);
  static proto::Message jc;
  jc.type = proto::kMsgJointCommand;
  jc.seq = 7;
  jc.body.joint_command.mode = proto::kCommandActive;
  for (uint8_t j = 0; j < 4; ++j) {
    jc.body.joint_command.joint[j] = {static_cast<int16_t>(100 * j + g_bytes[13]), 50, 2000, 100,
                                      static_cast<int16_t>(300 - 200 * j)};
  }
  static uint8_t frame[proto::kMaxFrameBytes];
  const uint16_t flen = proto::encode_message(jc, frame, sizeof frame);
  static proto::Decoder dec;
  proto::decoder_reset(dec);
  uint8_t result = 0;
  for (uint8_t k = 0; k < 30; ++k) {  // warm-up cycles (estimator history), then one command
    for (uint8_t j = 0; j < 4; ++j) counts[j] += static_cast<int32_t>(j + 1);
    fw::controller_handle(ctl, jc, k + 1u, counts);  // a command per cycle, as at a 1 kHz link
    fw::controller_cycle(ctl, counts, k + 1u, 1, proto::nan_f());
  }
  MARK_BEGIN(17);
  result = decode_bytes(dec, frame, static_cast<uint8_t>(flen));
  MARK_END(17);

  g_sink16 = result;
  MARK_BEGIN(18);
  fw::controller_handle(ctl, dec.msg, 31, counts);
  MARK_END(18);
  for (uint8_t j = 0; j < 4; ++j) counts[j] += static_cast<int32_t>(j + 1);
  MARK_BEGIN(19);
  fw::controller_cycle(ctl, counts, 32, 1, proto::nan_f());
  MARK_END(19);
  static proto::TelemetryMsg tm;
  MARK_BEGIN(20);
  fw::controller_telemetry(ctl, 400, 0, 0, tm);
  MARK_END(20);
  static uint8_t tx[proto::kMaxFrameBytes];
  MARK_BEGIN(21);
  const uint16_t tlen = proto::encode_telemetry(tm, 9, tx, sizeof tx);
  MARK_END(21);
  // 22: the firmware's encoder (crc16_avr.h), 23: its CRC alone over the same 51 bytes as id 1;
  // 24 marks that both equal the protocol's (the frame byte for byte, the CRC value) and that the
  // command decoded through the firmware's CRC (id 17) was accepted.
  static uint8_t tx2[proto::kMaxFrameBytes];
  MARK_BEGIN(22);
  const uint16_t tlen2 = fw::encode_telemetry_fast(tm, 9, tx2);
  MARK_END(22);
  uint16_t fcrc;
  MARK_BEGIN(23);
  fcrc = fw::crc16_fast(buf, 51);
  MARK_END(23);
  bool same = tlen == tlen2 && fcrc == proto::crc16(buf, 51) && result == proto::kDecodeAccepted;
  for (uint16_t i = 0; i < tlen; ++i) same = same && tx[i] == tx2[i];
  if (same) {
    MARK_BEGIN(24);
    MARK_END(24);
  }
  g_sink16 = static_cast<uint16_t>(ctl.bridge[0].high_clocks + ctl.safety.fault);
  GPIOR0 = 0x7F;  // done
  for (;;) {
  }
}
