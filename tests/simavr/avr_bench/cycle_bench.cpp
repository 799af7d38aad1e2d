// AVR micro-benchmark for simavr (tests/simavr CycleBench): the firmware's hot functions, each
// between GPIOR0 markers with interrupts off, so SimBoard measures their exact CPU cycles.
// Inputs come from volatile memory so the compiler cannot fold the work away.
#include <avr/io.h>
#include <stdint.h>
#include <util/crc16.h>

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
  GPIOR0 = 0x7F;  // done
  for (;;) {
  }
}
