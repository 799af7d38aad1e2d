// Joint angles between two reports of the motor controller. Its link reports the joints at the
// link rate (250-500 Hz on the Mega, docs/firmware.md) while the controller runs at 1 kHz; a
// held report repeats the same angle for several ticks and then jumps, which controllers that
// use joint velocities or differences see as noise. The hardware back-end therefore advances the
// last reported angle by the reported velocity over the time since the report, and the
// simulation does the same with its modelled link, through this one function.
#pragma once

#include <algorithm>

namespace stride {

/// The joint angle (rad) age_s (s) after a report of reported_rad (rad) moving at
/// reported_radps (rad/s); the age is limited to [0, max_age_s] (one link period: an older
/// report is stale, which the back-end's telemetry timeout turns into a fault).
constexpr double predicted_joint_angle(double reported_rad, double reported_radps, double age_s,
                                       double max_age_s) {
  return reported_rad + reported_radps * std::clamp(age_s, 0.0, max_age_s);
}

}  // namespace stride
