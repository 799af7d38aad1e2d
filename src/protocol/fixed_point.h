// Float <-> fixed-point conversions of the wire format: round to nearest (ties away from zero),
// saturate finite out-of-range values to the field's range and report it, refuse NaN/inf.
//
// Freestanding (as src/control/servo): C++11 subset, no std::, no <cmath>, float only, so the host
// and avr-gcc (32-bit double) evaluate the same single-precision expressions.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

namespace stride {
namespace protocol {

/// Bits of the value returned by the conversions (several may be set).
enum ConvertFlag : uint8_t {
  kConvertOk = 0,
  kConvertSaturated = 1u << 0,  ///< a finite value was outside its field's range and was clamped
  kConvertInvalid = 1u << 1,    ///< NaN/inf, a negative gain or an unknown enum: do not send
};

/// Raw bits of a float (IEEE-754 binary32 on both the host and AVR).
inline uint32_t float_bits(float x) {
  static_assert(sizeof(float) == 4, "IEEE-754 binary32 float expected");
  uint32_t bits;
  __builtin_memcpy(&bits, &x, sizeof bits);
  return bits;
}

/// The float with these raw bits.
inline float float_from_bits(uint32_t bits) {
  float x;
  __builtin_memcpy(&x, &bits, sizeof x);
  return x;
}

/// True unless x is NaN or +-inf; inspects the exponent bits so it also holds under -ffast-math.
inline bool finite_f(float x) { return (float_bits(x) & 0x7F800000u) != 0x7F800000u; }

/// A quiet NaN, without <cmath>.
inline float nan_f() { return float_from_bits(0x7FC00000u); }

namespace detail {

/// round(value * scale) limited to [lo, hi]. lo/hi must be exact in float (|.| <= 2^24), which
/// every field here (at most 16 bits) is. Ties round away from zero. Saturation is flagged only
/// when the rounded value would leave the range, so e.g. 3.27674 rad still encodes as 32767 units
/// without a flag.
inline int32_t to_fixed(float value, float scale, int32_t lo, int32_t hi, uint8_t& flags) {
  const float x = value * scale;
  if (!finite_f(x)) {  // NaN/inf value, or a finite one whose product overflows float
    if (finite_f(value)) {
      flags |= kConvertSaturated;
      return value > 0.0f ? hi : lo;
    }
    flags |= kConvertInvalid;
    return 0;
  }
  const float lo_f = static_cast<float>(lo);
  const float hi_f = static_cast<float>(hi);
  if (x >= hi_f + 0.5f) {
    flags |= kConvertSaturated;
    return hi;
  }
  if (x <= lo_f - 0.5f) {
    flags |= kConvertSaturated;
    return lo;
  }
  // Truncate, then round on the exact remainder: x - trunc(x) is exact for |x| < 2^23, unlike
  // the classic (x + 0.5f), which rounds 0.49999997f up to 1.
  int32_t t = static_cast<int32_t>(x);
  const float frac = x - static_cast<float>(t);
  if (frac >= 0.5f) {
    ++t;
  } else if (frac <= -0.5f) {
    --t;
  }
  return t;
}

}  // namespace detail

/// value (SI) in units of 1/scale as int16, range [-32767, 32767] (symmetric: -32768 is left
/// free so telemetry can use it as the "not a number" sentinel).
inline int16_t to_i16(float value, float scale, uint8_t& flags) {
  return static_cast<int16_t>(detail::to_fixed(value, scale, -32767, 32767, flags));
}

/// value (SI) in units of 1/scale as uint16, range [0, hi]. A negative value saturates to 0.
inline uint16_t to_u16(float value, float scale, uint16_t hi, uint8_t& flags) {
  return static_cast<uint16_t>(detail::to_fixed(value, scale, 0, hi, flags));
}

/// Signed raw value times its LSB. Multiplying by the (inexact) float LSB instead of dividing by
/// the scale is ~3x cheaper on AVR; its error is < 0.01 LSB, so to_i16 gives back the same raw.
inline float from_i16(int16_t raw, float lsb) { return static_cast<float>(raw) * lsb; }

/// Unsigned raw value times its LSB (see from_i16).
inline float from_u16(uint16_t raw, float lsb) { return static_cast<float>(raw) * lsb; }

}  // namespace protocol
}  // namespace stride
