#include "policy/policy_controller.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

#include "config/config.hpp"

namespace stride::policy {

PolicyController::PolicyController(const model::RobotDescription& robot,
                                   const control::WalkingParams& params, Mlp mlp,
                                   const PolicyInfo& info)
    : walker_(robot, params), mlp_(std::move(mlp)), info_(info) {
  if (info_.action != "step_residual") {
    throw std::invalid_argument("policy action '" + info_.action +
                                "': only step_residual policies are deployed in C++");
  }
  if (mlp_.output_size() != 2) {
    throw std::invalid_argument("a step_residual policy has 2 outputs, this one " +
                                std::to_string(mlp_.output_size()));
  }
  if (mlp_.input_size() != kResidualObservationSize) {
    throw std::invalid_argument("policy inputs " + std::to_string(mlp_.input_size()) +
                                ", the step_residual observation has " +
                                std::to_string(kResidualObservationSize));
  }
  for (int i = 0; i < kResidualObservationSize; ++i) {
    if (info_.observation[static_cast<std::size_t>(i)] != kObservationNames[i]) {
      throw std::invalid_argument("policy input " + std::to_string(i) + " is '" +
                                  info_.observation[static_cast<std::size_t>(i)] +
                                  "', the environment's '" + std::string(kObservationNames[i]) +
                                  "'");
    }
  }
}

void PolicyController::reset(const Observation& first) {
  walker_.reset(first);
  tick_ = 0;
  action_ = {};
}

JointCommand PolicyController::update(const Observation& obs) {
  if (tick_ % info_.ticks_per_step == 0) {
    fill_observation(obs, walker_.velocity_desired_mps(), &walker_, obs_);
    mlp_.evaluate(obs_, action_);
    walker_.set_step_residual(
        {info_.step_length_scale_m * action_[0], info_.step_time_scale_s * action_[1]});
  }
  ++tick_;
  return walker_.update(obs);
}

void register_controllers(registry::Registry& registry) {
  registry.add_controller("hlip_policy", [](const registry::ControllerContext& c) {
    const config::Section& s = c.section;
    std::filesystem::path file = s.string("policy_file");
    if (file.is_relative()) {
      const std::filesystem::path source = s.source_of("policy_file");
      if (source.has_parent_path() && std::filesystem::exists(source)) {
        file = source.parent_path() / file;
      }
    }
    PolicyInfo info;
    Mlp mlp;
    try {
      mlp = load_mlp(file, &info);
    } catch (const std::exception& e) {
      s.fail("policy_file", e.what());
    }
    try {
      return std::make_unique<PolicyController>(c.robot, control::parse_walking_params(s),
                                                std::move(mlp), info);
    } catch (const std::invalid_argument& e) {
      s.fail("policy_file", file.string() + ": " + e.what());
    }
  });
}

}  // namespace stride::policy
