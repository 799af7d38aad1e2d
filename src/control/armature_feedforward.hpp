// The torque each joint spends on its motor's rotor. Reflected through the gearbox, a rotor of
// J_r becomes J_r N^2 at the joint (0.025 kg m^2 on STRIDE, more than a leg about its hip), and a
// PD servo that does not know it lets the swing leg lag its target: the steps fall short and the
// robot walks slow (docs/controller.md). Header-only and allocation-free: the control loop's.
#pragma once

#include "core/interfaces.hpp"

namespace stride::control {

/// Adds J_a q̈_des to a command's feed-forward torque, with q̈_des the change of the joint
/// velocity targets over one control period. The targets come from a smooth swing curve and
/// the IK; where they jump by design (the legs swap roles at a stance switch), restart() skips
/// that tick.
class ArmatureFeedforward {
 public:
  /// armature_kgm2: J_r N^2 at each joint (0: nothing is added); rate_hz: the control rate.
  ArmatureFeedforward(double armature_kgm2, double rate_hz)
      : armature_kgm2_(armature_kgm2), rate_hz_(rate_hz) {}
  /// The next targets are not a continuation of the last ones.
  void restart() { have_prev_ = false; }
  /// Adds the torque to cmd.tau_ff_Nm from its qd_des_radps. valid = false (a failed IK, targets
  /// that are a fallback) adds nothing and restarts.
  void add_to(JointCommand& cmd, bool valid) {
    if (valid && have_prev_) {
      for (int j = 0; j < kNumJoints; ++j) {
        cmd.tau_ff_Nm[j] += armature_kgm2_ * (cmd.qd_des_radps[j] - qd_des_prev_[j]) * rate_hz_;
      }
    }
    qd_des_prev_ = cmd.qd_des_radps;
    have_prev_ = valid;
  }

 private:
  double armature_kgm2_;
  double rate_hz_;
  JointArray qd_des_prev_{};
  bool have_prev_ = false;
};

}  // namespace stride::control
