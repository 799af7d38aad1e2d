// Brushed DC gearmotor model at the output shaft (paper eq. 11-12), shared by the host simulation
// and the Arduino firmware.
//
// Freestanding on purpose: this header is compiled both as host C++20 and by avr-gcc 5.4 (C++11,
// no libstdc++, 32-bit double). Hence: no std::, no <cmath>, no heap, no exceptions, float only
// (float literals everywhere, so host and AVR evaluate the same single-precision expressions).
//
// Model, with all mechanical quantities at the output shaft of the gearbox:
//   V = k_e N omega + R I,   tau / N = k_t I
//   => V   = k_e N omega + R tau / (k_t N)          (torque_to_voltage, eq. 12)
//   => tau = k_t N (V - k_e N omega) / R             (voltage_to_torque, its exact inverse)
//          = voltage_gain * V - back_emf_damping * omega
// Armature inductance is neglected: the electrical time constant (~1 ms for this motor class) is
// shorter than what the servo can act on, and the paper's model neglects it too.
//
// Why the simulation splits voltage_to_torque into two parts (walking notes, item 1): at 0.5 ms
// explicit Euler with the tiny pelvis pitch inertia (~1.6e-3 kg m^2), an explicitly applied
// velocity-proportional torque of >~2 N m s/rad per joint is numerically unstable, and the
// back-EMF term alone is ~1 N m s/rad. So the simulation puts back_emf_damping_Nms_per_rad() into
// the joint's MJCF `damping` (integrated implicitly by MuJoCo) and applies only
// voltage_gain_Nm_per_V() * V explicitly. The sum is the same motor torque.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace servo {

// Tiny float helpers: <cmath> is not available to the firmware build.

/// Pi as a float, so every expression that uses it stays in single precision.
const float kPi = 3.14159265358979f;

/// True unless x is NaN or +-inf; inspects the exponent bits so it also holds under -ffast-math.
inline bool is_finite(float x) {
  static_assert(sizeof(float) == 4, "IEEE-754 binary32 float expected");
  uint32_t bits;
  __builtin_memcpy(&bits, &x, sizeof bits);
  return (bits & 0x7F800000u) != 0x7F800000u;
}

/// The IEEE-754 bits of x.
inline uint32_t float_bits_u32(float x) {
  uint32_t bits;
  __builtin_memcpy(&bits, &x, sizeof bits);
  return bits;
}

// Sign tests on the bits. On the AVR a soft-float comparison costs ~40-60 CPU cycles, these a few;
// the results are those of the float comparisons they replace (named in each comment).

/// x > 0 && is_finite(x): excludes +-0, NaN, +-inf and negatives.
inline bool is_positive_finite(float x) {
  const uint32_t bits = float_bits_u32(x);
  return (bits & 0x80000000u) == 0 && bits != 0 && (bits & 0x7F800000u) != 0x7F800000u;
}

/// x < 0 for a non-NaN x (-0 is not negative).
inline bool is_negative(float x) {
  const uint32_t bits = float_bits_u32(x);
  return (bits & 0x80000000u) != 0 && (bits & 0x7FFFFFFFu) != 0;
}

/// |x|.
inline float abs_f(float x) { return x < 0.0f ? -x : x; }

/// x limited to [lo, hi] (lo <= hi expected; NaN x is returned unchanged, so check first).
inline float clamp_f(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

/// The smaller of a and b.
inline float min_f(float a, float b) { return a < b ? a : b; }

/// Electrical and gear constants of one DC gearmotor (motor-side k_t, k_e; SI units).
struct MotorParams {
  float resistance_ohm;                ///< armature resistance R (ohm), > 0
  float torque_constant_Nm_per_A;      ///< motor-side torque constant k_t (N m/A), > 0
  float back_emf_constant_Vs_per_rad;  ///< motor-side back-EMF constant k_e (V s/rad), > 0
  float gear_ratio;                    ///< gear reduction N (motor turns per output turn), > 0
  float voltage_limit_V;               ///< rated voltage; the servo never commands |V| above it
};

/// True if every MotorParams field is finite and strictly positive (the divisions below need it).
inline bool motor_params_valid(const MotorParams& p) {
  return is_positive_finite(p.resistance_ohm) && is_positive_finite(p.torque_constant_Nm_per_A) &&
         is_positive_finite(p.back_emf_constant_Vs_per_rad) && is_positive_finite(p.gear_ratio) &&
         is_positive_finite(p.voltage_limit_V);
}

/// Terminal voltage (V) that produces output torque tau_out_Nm at output speed omega_out_radps
/// (rad/s); eq. 12, unclamped.
inline float torque_to_voltage(const MotorParams& p, float tau_out_Nm, float omega_out_radps) {
  const float kt_n = p.torque_constant_Nm_per_A * p.gear_ratio;
  const float ke_n = p.back_emf_constant_Vs_per_rad * p.gear_ratio;
  return ke_n * omega_out_radps + p.resistance_ohm * tau_out_Nm / kt_n;
}

/// Output torque (N m) at terminal voltage voltage_V and output speed omega_out_radps (rad/s);
/// the simulation's motor physics, exact inverse of torque_to_voltage.
inline float voltage_to_torque(const MotorParams& p, float voltage_V, float omega_out_radps) {
  const float kt_n = p.torque_constant_Nm_per_A * p.gear_ratio;
  const float ke_n = p.back_emf_constant_Vs_per_rad * p.gear_ratio;
  return kt_n * (voltage_V - ke_n * omega_out_radps) / p.resistance_ohm;
}

/// Armature current (A) at terminal voltage voltage_V and output speed omega_out_radps (rad/s).
inline float current_A(const MotorParams& p, float voltage_V, float omega_out_radps) {
  const float ke_n = p.back_emf_constant_Vs_per_rad * p.gear_ratio;
  return (voltage_V - ke_n * omega_out_radps) / p.resistance_ohm;
}

/// Back-EMF damping (N m s/rad) at the output shaft, (k_t N)(k_e N)/R: the part of
/// voltage_to_torque proportional to -omega (the simulation applies it implicitly).
inline float back_emf_damping_Nms_per_rad(const MotorParams& p) {
  const float kt_n = p.torque_constant_Nm_per_A * p.gear_ratio;
  const float ke_n = p.back_emf_constant_Vs_per_rad * p.gear_ratio;
  return kt_n * ke_n / p.resistance_ohm;
}

/// Voltage-to-torque gain (N m/V) at the output shaft, k_t N / R: the part of voltage_to_torque
/// proportional to V (the simulation applies it explicitly).
inline float voltage_gain_Nm_per_V(const MotorParams& p) {
  return p.torque_constant_Nm_per_A * p.gear_ratio / p.resistance_ohm;
}

}  // namespace servo
}  // namespace stride
