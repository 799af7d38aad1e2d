// The learning environment's core: one simulated STRIDE stepped by actions, in C++ so that the
// Python environment (`stride.envs.StrideWalk`, python/) pays one call per step and the
// vectorized one one call per batch. A step is `ticks_per_step` control periods of the same loop
// `stride sim` runs (read -> controller -> write), with the action applied at one of two levels:
//   joint targets:  a in [-1, 1]^4, q_des = q_neutral + joint_scale_rad a, the H-LIP's PD gains;
//   step residual:  a in [-1, 1]^2, the H-LIP runs and its planned step gets
//                   (step_length_scale_m a0, step_time_scale_s a1) added (control::StepResidual).
// Observations are what the hardware measures (docs/python.md lists them), plus the desired
// speed and, at the residual level, the H-LIP's own state estimate. Reward and termination use
// the simulation's ground truth, which no observation contains.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/interfaces.hpp"
#include "evaluate/benchmark.hpp"
#include "registry/registry.hpp"
#include "runtime/scenario.hpp"

namespace stride::control {
class WalkingController;
}

namespace stride::learn {

enum class ActionLevel : std::uint8_t {
  kJointTargets,  ///< the policy is the controller
  kStepResidual,  ///< the policy corrects the H-LIP's step
};
/// "joint_targets" / "step_residual"; throws std::invalid_argument naming the allowed words.
ActionLevel parse_action_level(std::string_view word);
std::string_view name(ActionLevel level);

struct EnvOptions {
  ActionLevel action = ActionLevel::kStepResidual;
  int ticks_per_step = 1;             ///< control periods per step() (1: the policy runs at 1 kHz)
  double episode_s = 20.0;            ///< truncated at this simulated time
  double step_length_scale_m = 0.05;  ///< residual action 1 adds this to the step length
  double step_time_scale_s = 0.05;    ///< ... and this to the step duration
  double joint_scale_rad = 0.5;       ///< joint action 1 moves the target this far from neutral
  double reward_speed_scale_mps = 0.1;  ///< reward exp(-((v - v_des) / this)^2) per second
  double fall_penalty = 1.0;            ///< subtracted once when the episode ends in a fall
  double alive_reward_per_s = 0.0;      ///< added per second the robot has not fallen
  /// Draw the robot model from `ranges` at every reset (the benchmark's randomized-model battery).
  bool randomize = false;
  evaluate::ModelRanges ranges;
};

/// Throws std::invalid_argument naming the option and its range.
void check(const EnvOptions& options);

/// What one step() produced besides the observation.
struct StepResult {
  double reward = 0.0;
  bool terminated = false;  ///< fell: the robot collapsed or its controller latched damping
  bool truncated = false;   ///< episode_s reached
};

class WalkEnv {
 public:
  /// `scenario`: the resolved scenario every episode starts from (its controller must be the
  /// H-LIP, `controller.type: hlip`, at either level: the joint level takes its neutral pose and
  /// gains). Throws config::ConfigError / std::invalid_argument.
  WalkEnv(const runtime::Scenario& scenario, const EnvOptions& options);
  ~WalkEnv();
  WalkEnv(WalkEnv&&) noexcept;
  WalkEnv& operator=(WalkEnv&&) noexcept;

  int observation_size() const;
  int action_size() const;
  std::span<const std::string_view> observation_names() const;
  /// Bounds of each observation entry (the encoders' range, the IMU's, ...), for the space.
  std::span<const double> observation_low() const;
  std::span<const double> observation_high() const;

  /// A new episode: the scenario with `scenario.seed` = seed (sensor errors, noise, terrain) and,
  /// with randomize, a model drawn from a generator seeded by `seed`. Writes the first
  /// observation into `obs` (observation_size() values).
  /// `overrides` (dotted key, YAML value) apply to this episode only, after the seed and the
  /// model draw: a push drawn per episode, a speed, a terrain.
  void reset(std::uint64_t seed, std::span<double> obs,
             const std::vector<runtime::Override>& overrides = {});
  /// Applies `action` (action_size() values in [-1, 1]; clipped) for ticks_per_step periods.
  /// Throws std::invalid_argument for a non-finite action or a step after the episode ended.
  StepResult step(std::span<const double> action, std::span<double> obs);

  double time_s() const;
  bool done() const { return done_; }
  /// The last episode's scenario (before the first reset: the one given).
  const runtime::Scenario& scenario() const { return *scenario_; }
  /// What the last reset drew (model factors by name; empty without randomize).
  const std::map<std::string, double>& draws() const { return draws_; }
  /// The last episode's robot and controller; throws std::logic_error before the first reset.
  const Backend& backend() const;
  const Controller& controller() const;
  const EnvOptions& options() const { return options_; }

 private:
  void observe(std::span<double> obs) const;
  void tick(const JointCommand& command);

  std::string base_yaml_;
  EnvOptions options_;
  registry::Registry registry_;
  std::unique_ptr<runtime::Scenario> scenario_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<Controller> controller_;
  control::WalkingController* walker_ = nullptr;  // controller_ as the H-LIP
  Observation obs_;
  JointCommand neutral_;  // the joint level's command at action 0
  std::map<std::string, double> draws_;
  double velocity_desired_mps_ = 0.0;
  bool done_ = true;
};

/// `count` environments stepped together: one call steps them all, each in its row of the
/// caller's arrays (what the vectorized Python environment hands over without copying).
class WalkEnvBatch {
 public:
  WalkEnvBatch(const runtime::Scenario& scenario, const EnvOptions& options, int count);
  int size() const { return static_cast<int>(envs_.size()); }
  WalkEnv& env(int i) { return envs_.at(static_cast<std::size_t>(i)); }
  /// Every environment i gets seeds[i]; obs is size() x observation_size(), row-major.
  void reset(std::span<const std::uint64_t> seeds, std::span<double> obs);
  /// actions: size() x action_size(); the outputs one row / value per environment. An
  /// environment whose episode has ended is not stepped (its row keeps its last observation,
  /// reward 0, and its flags say why it ended): reset it with env(i).reset().
  void step(std::span<const double> actions, std::span<double> obs, std::span<double> rewards,
            std::span<std::uint8_t> terminated, std::span<std::uint8_t> truncated);

 private:
  std::vector<WalkEnv> envs_;
};

}  // namespace stride::learn
