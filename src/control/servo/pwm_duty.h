// Signed duty -> VNH5019 inputs (INA, INB, PWM compare value), freestanding: the motor
// controller firmware drives its bridges with it, and the simulation applies the same quantized
// duty to its motors (sim.motors.pwm_duty_quantization), so neither can drift from the other.
//
// 20 kHz fast PWM, mode 14 (TOP = ICR), prescaler 1: f = 16 MHz / (1 + ICR) = 20 kHz for
// ICR = 799, so one period is 800 timer clocks. In non-inverting fast PWM the output is high for
// OCR + 1 clocks (OCR = TOP: high the whole period), i.e. duty = (OCR + 1) / (ICR + 1). So a
// wanted duty d maps to a high time of h = round(|d| * 800) clocks and OCR = h - 1; h = 0 (where
// OCR = 0 would still leave a 1-clock spike) disconnects the pin instead. The applied duty is then
// exactly h / 800 (resolution 1.25e-3), and that quantised value is what telemetry reports.
// Upstream fed duty * 255 / 100 into analogWrite() against TOP = 100: 2.55x too much, saturated
// above 39 %.
//
// Zero duty is a brake, not a coast: the VNH5019's PWM input gates its low-side switches, so
// INA = INB = 0 shorts the winding to ground only while PWM is high (Pololu's library brakes with
// INA = INB = 0 and the brake strength on PWM). The firmware therefore holds PWM high in brake,
// which is the V = 0 state the servo and the simulation model (back-EMF damping of the shorted
// motor).
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace servo {

/// Timer TOP for 20 kHz at 16 MHz, prescaler 1.
const uint16_t kPwmTop = 799;
/// Timer clocks per PWM period.
const uint16_t kPwmPeriodClocks = kPwmTop + 1;

/// What one H-bridge gets.
struct BridgeCommand {
  uint16_t high_clocks;  ///< PWM high time per period, 0 .. kPwmPeriodClocks (brake: full)
  int8_t direction;      ///< +1: INA = 1, INB = 0; -1: INA = 0, INB = 1; 0: brake INA = INB = 0
};

/// The bridge command for a signed duty in 1e-4 units (the integer servo's output; |duty| above
/// 10000 is treated as 10000). h = round(|d| * 800 / 1e4) = round(0.08 |d|), computed as
/// (|d| * 5243 + 2^15) >> 16 (5243 / 2^16 = 0.0800018): exact for every |d| <= 10000, because
/// 0.08 |d| is a multiple of 0.04 and never within 0.02 of a rounding tie (firmware_logic_test).
inline BridgeCommand bridge_from_duty_e4(int16_t duty_e4) {
  BridgeCommand c = {kPwmPeriodClocks, 0};
  uint16_t mag = static_cast<uint16_t>(duty_e4 < 0 ? -static_cast<int32_t>(duty_e4) : duty_e4);
  if (mag > 10000u) mag = 10000u;
  const uint16_t h = static_cast<uint16_t>((static_cast<uint32_t>(mag) * 5243u + 32768u) >> 16);
  if (h == 0) return c;
  c.high_clocks = h;
  c.direction = duty_e4 < 0 ? -1 : 1;
  return c;
}

/// The applied duty in telemetry units (1e-4): 1e4 h / 800 = 12.5 h, rounded half away from zero
/// in integers (exact; the float path h / 800.f * 1e4f can land one unit low at the ties).
inline int16_t duty_e4(const BridgeCommand& c) {
  if (c.direction == 0) return 0;
  const int16_t mag = static_cast<int16_t>((25u * c.high_clocks + 1u) / 2u);
  return c.direction < 0 ? static_cast<int16_t>(-mag) : mag;
}

/// Output-compare value for a high time of 1 .. kPwmPeriodClocks clocks (see the header comment;
/// 0 is clamped to 1 clock, bridge_from_duty_e4 never produces it).
inline uint16_t pwm_compare_value(uint16_t high_clocks) {
  if (high_clocks == 0) return 0;
  return high_clocks > kPwmPeriodClocks ? kPwmTop : static_cast<uint16_t>(high_clocks - 1u);
}

}  // namespace servo
}  // namespace stride
