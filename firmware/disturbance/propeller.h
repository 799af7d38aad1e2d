// The propeller firmware's logic without hardware access, freestanding (firmware + host tests):
// PropellerConfig (thrust curve, ramp, failsafe), arming, thrust -> DShot throttle through the
// curve, ramp limit, failsafe to zero thrust on link loss, telemetry.
#pragma once

#include <stdint.h>  // C header on purpose: avr-libc has no <cstdint>

#include "dshot.h"
#include "protocol/protocol.h"

namespace stride {
namespace firmware {

const uint8_t kPropellers = protocol::kNumPropellers;
/// The failsafe bound the issue sets (link loss -> zero thrust within 100 ms); Config may shorten it.
const uint16_t kPropFailsafeMaxMs = 100;

struct PropellerController {
  protocol::PropellerConfigMsg config;
  uint8_t configured;
  uint8_t config_rejected;
  uint8_t armed;
  uint8_t failsafe;         ///< latched until the next Arm
  uint32_t last_command_ms;
  float target_N[kPropellers];  ///< commanded thrust (N), clamped into the curve
  float thrust_N[kPropellers];  ///< after the ramp limit
  uint16_t throttle[kPropellers];
  uint16_t last_seq_received;
};

inline void propeller_init(PropellerController& c) { __builtin_memset(&c, 0, sizeof c); }

/// Range checks of a PropellerConfig: 2..8 points, throttles strictly increasing in 48..2047,
/// thrusts >= 0 and non-decreasing, ramp > 0, failsafe 1..100 ms.
inline bool propeller_config_ok(const protocol::PropellerConfigMsg& m) {
  if (!protocol::propeller_config_valid(m)) return false;
  if (m.points < 2 || m.points > protocol::kThrustCurveMaxPoints) return false;
  if (m.failsafe_ms == 0 || m.failsafe_ms > kPropFailsafeMaxMs) return false;
  if (!(m.ramp_N_per_s > 0.0f)) return false;
  for (uint8_t i = 0; i < m.points; ++i) {
    if (m.throttle[i] < kDshotMinThrottle || m.throttle[i] > kDshotMaxThrottle) return false;
    if (!(m.thrust_N[i] >= 0.0f)) return false;
    if (i > 0 && (m.throttle[i] <= m.throttle[i - 1] || m.thrust_N[i] < m.thrust_N[i - 1])) {
      return false;
    }
  }
  return true;
}

/// DShot value for a thrust (N): 0 (motor stop) for <= 0, else the smallest throttle whose
/// linearly interpolated curve thrust reaches it (rounded up), the top point's above the curve.
inline uint16_t thrust_to_throttle(const protocol::PropellerConfigMsg& m, float thrust_N) {
  if (!(thrust_N > 0.0f)) return 0;
  const uint8_t n = m.points;
  if (thrust_N >= m.thrust_N[n - 1]) return m.throttle[n - 1];
  for (uint8_t i = 1; i < n; ++i) {
    if (thrust_N <= m.thrust_N[i]) {
      const float t0 = m.thrust_N[i - 1];
      const float span = m.thrust_N[i] - t0;
      const float u0 = static_cast<float>(m.throttle[i - 1]);
      const float du = static_cast<float>(m.throttle[i] - m.throttle[i - 1]);
      const float u = span > 0.0f ? u0 + du * (thrust_N - t0) / span : u0;
      uint16_t v = static_cast<uint16_t>(u);
      if (static_cast<float>(v) < u) ++v;
      return v < m.throttle[i - 1] ? m.throttle[i - 1] : v;
    }
  }
  return m.throttle[n - 1];
}

inline void propeller_zero(PropellerController& c) {
  for (uint8_t p = 0; p < kPropellers; ++p) {
    c.target_N[p] = 0.0f;
    c.thrust_N[p] = 0.0f;
    c.throttle[p] = 0;
  }
}

/// An accepted frame at tick now_ms.
inline void propeller_handle(PropellerController& c, const protocol::Message& msg,
                             uint32_t now_ms) {
  c.last_seq_received = msg.seq;
  switch (msg.type) {
    case protocol::kMsgPropellerCommand: {
      if (!c.armed) break;  // never stored while disarmed: no stale thrust at the next Arm
      const float top = c.config.thrust_N[c.config.points - 1];
      for (uint8_t p = 0; p < kPropellers; ++p) {
        float f = protocol::from_i16(msg.body.propeller_command.thrust_mN[p], 1e-3f);
        if (f < 0.0f) f = 0.0f;
        c.target_N[p] = f > top ? top : f;
      }
      c.last_command_ms = now_ms;
      break;
    }
    case protocol::kMsgPropellerConfig:
      if (c.armed || !propeller_config_ok(msg.body.propeller_config)) {
        c.config_rejected = 1;
        break;
      }
      c.config = msg.body.propeller_config;
      c.configured = 1;
      c.config_rejected = 0;
      break;
    case protocol::kMsgArm:
      if (!c.configured) break;
      c.armed = 1;
      c.failsafe = 0;
      c.last_command_ms = now_ms;
      propeller_zero(c);
      break;
    case protocol::kMsgDisarm:
      c.armed = 0;
      propeller_zero(c);
      break;
    default:
      break;
  }
}

/// One control tick at now_ms, dt_s after the previous: failsafe, ramp, throttle.
inline void propeller_tick(PropellerController& c, uint32_t now_ms, float dt_s) {
  if (c.armed && now_ms - c.last_command_ms >= c.config.failsafe_ms) {
    c.armed = 0;
    c.failsafe = 1;
  }
  if (!c.armed) {
    propeller_zero(c);
    return;
  }
  const float step = c.config.ramp_N_per_s * dt_s;
  for (uint8_t p = 0; p < kPropellers; ++p) {
    const float d = c.target_N[p] - c.thrust_N[p];
    c.thrust_N[p] = d > step ? c.thrust_N[p] + step
                             : (d < -step ? c.thrust_N[p] - step : c.target_N[p]);
    c.throttle[p] = thrust_to_throttle(c.config, c.thrust_N[p]);
  }
}

inline void propeller_telemetry(const PropellerController& c, uint16_t rx_rejected,
                                uint16_t dshot_frames, uint16_t loop_time_us, uint16_t extra,
                                protocol::PropellerTelemetryMsg& t) {
  for (uint8_t p = 0; p < kPropellers; ++p) {
    t.throttle[p] = c.throttle[p];
    uint8_t flags = 0;
    t.thrust_mN[p] = protocol::to_i16(c.thrust_N[p], 1e3f, flags);
  }
  uint16_t s = extra;
  if (c.armed) s |= protocol::kPropArmed;
  if (c.configured) s |= protocol::kPropConfigured;
  if (c.failsafe) s |= protocol::kPropFailsafe;
  if (c.config_rejected) s |= protocol::kPropConfigRejected;
  t.status = s;
  t.last_seq_received = c.last_seq_received;
  t.rx_rejected = rx_rejected;
  t.dshot_frames = dshot_frames;
  t.loop_time_us = loop_time_us;
}

}  // namespace firmware
}  // namespace stride
