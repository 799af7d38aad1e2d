// AVR micro-benchmark for simavr (tests/simavr CycleBench): the firmware's hot functions, each
// between GPIOR0 markers with interrupts off, so SimBoard measures their exact CPU cycles.
// Inputs come from volatile memory so the compiler cannot fold the work away.
#include <avr/io.h>
#include <stdint.h>
#include <util/crc16.h>

#include "control/servo/fixed_servo.h"
#include "control/servo/joint_servo.h"
#include "control/servo/velocity_estimator.h"
#include "protocol/protocol.h"

namespace servo = stride::servo;
namespace proto = stride::protocol;

volatile uint8_t g_bytes[64];
volatile float g_in[8];
volatile float g_sink;
volatile uint16_t g_sink16;

#define MARK_BEGIN(id) (GPIOR0 = (id))
#define MARK_END(id) (GPIOR0 = 0x80 | (id))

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
  GPIOR0 = 0x7F;  // done
  for (;;) {
  }
}
