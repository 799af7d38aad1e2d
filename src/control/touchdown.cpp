#include "control/touchdown.hpp"

namespace stride::control {

TouchdownCause TouchdownDetector::update(const TouchdownParams& p, double t_phase, double t_nominal,
                                         double t_end, bool switch_closed, double swing_z_m,
                                         double swing_z_target_m) {
  if (!switch_closed) seen_open_ = true;
  TouchdownCause cause = TouchdownCause::kNone;
  if (switch_closed && seen_open_ && t_phase >= p.min_phase * t_nominal &&
      swing_z_m <= p.switch_height_max_m) {
    cause = TouchdownCause::kSwitch;
  } else if (p.blocked_margin_m > 0.0 && t_phase >= t_end &&
             swing_z_m - swing_z_target_m >= p.blocked_margin_m) {
    cause = TouchdownCause::kBlocked;
  } else if (t_phase >= p.timeout_phase * t_end) {
    cause = TouchdownCause::kTimeout;
  }
  if (cause != TouchdownCause::kNone) ++counts_[static_cast<int>(cause)];
  return cause;
}

}  // namespace stride::control
