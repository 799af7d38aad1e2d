// `controller.type: hlip_policy`: the H-LIP with a trained residual policy deployed in C++
// (docs/python.md, "Deploying a policy"). Every `ticks_per_step` ticks it builds the policy
// observation the learning environment builds, evaluates the MLP and holds the action as the
// H-LIP's step residual, exactly as stride.envs.StrideWalk(action="step_residual") applied it
// in training. No Python, no allocation in update().
#pragma once

#include <array>
#include <memory>

#include "control/walking_controller.hpp"
#include "policy/mlp.hpp"
#include "policy/observation.hpp"
#include "registry/registry.hpp"

namespace stride::policy {

class PolicyController final : public Controller {
 public:
  /// Throws std::invalid_argument if the policy's inputs are not the environment's observation
  /// or its action level is not step_residual.
  PolicyController(const model::RobotDescription& robot, const control::WalkingParams& params,
                   Mlp mlp, const PolicyInfo& info);

  void reset(const Observation& first) override;
  JointCommand update(const Observation& obs) override;
  void request_stop() override { walker_.request_stop(); }
  const ControllerState& state() const override { return walker_.state(); }
  std::span<const std::string_view> telemetry_names() const override {
    return walker_.telemetry_names();
  }
  std::span<const double> telemetry() const override { return walker_.telemetry(); }
  double velocity_desired_mps() const override { return walker_.velocity_desired_mps(); }
  void set_velocity_desired(double v) override { walker_.set_velocity_desired(v); }
  JointCommand safe_command() const override { return walker_.safe_command(); }
  /// The last action the policy gave (in [-1, 1]).
  const std::array<double, 2>& last_action() const { return action_; }

 private:
  control::WalkingController walker_;
  Mlp mlp_;
  PolicyInfo info_;
  std::array<double, kResidualObservationSize> obs_{};
  std::array<double, 2> action_{};
  long tick_ = 0;
};

/// Registers "hlip_policy": the H-LIP's keys plus `policy_file` (relative to the file that sets
/// it).
void register_controllers(registry::Registry& registry);

}  // namespace stride::policy
