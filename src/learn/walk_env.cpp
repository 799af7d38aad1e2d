#include "learn/walk_env.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

#include "builtin/builtin.hpp"
#include "control/walking_controller.hpp"
#include "policy/observation.hpp"

namespace stride::learn {
namespace {

constexpr int kBaseSize = policy::kBaseObservationSize;
constexpr int kResidualSize = policy::kResidualObservationSize;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("stride.envs: " + what);
}

}  // namespace

ActionLevel parse_action_level(std::string_view word) {
  if (word == "joint_targets") return ActionLevel::kJointTargets;
  if (word == "step_residual") return ActionLevel::kStepResidual;
  throw std::invalid_argument("stride.envs: action '" + std::string(word) +
                              "': expected joint_targets or step_residual");
}

std::string_view name(ActionLevel level) {
  return level == ActionLevel::kJointTargets ? "joint_targets" : "step_residual";
}

void check(const EnvOptions& o) {
  require(o.ticks_per_step >= 1 && o.ticks_per_step <= 10000,
          "ticks_per_step " + std::to_string(o.ticks_per_step) + ": expected 1..10000");
  require(std::isfinite(o.episode_s) && o.episode_s > 0.0 && o.episode_s <= 3600.0,
          "episode_s " + std::to_string(o.episode_s) + ": expected (0, 3600] s");
  require(std::isfinite(o.step_length_scale_m) && o.step_length_scale_m >= 0.0 &&
              o.step_length_scale_m <= 0.2,
          "step_length_scale_m: expected [0, 0.2] m");
  require(std::isfinite(o.step_time_scale_s) && o.step_time_scale_s >= 0.0 &&
              o.step_time_scale_s <= 0.3,
          "step_time_scale_s: expected [0, 0.3] s");
  require(std::isfinite(o.joint_scale_rad) && o.joint_scale_rad > 0.0 && o.joint_scale_rad <= 3.2,
          "joint_scale_rad: expected (0, 3.2] rad");
  require(std::isfinite(o.reward_speed_scale_mps) && o.reward_speed_scale_mps > 0.0,
          "reward_speed_scale_mps: expected > 0 m/s");
  require(std::isfinite(o.fall_penalty) && o.fall_penalty >= 0.0, "fall_penalty: expected >= 0");
  require(std::isfinite(o.alive_reward_per_s) && o.alive_reward_per_s >= 0.0,
          "alive_reward_per_s: expected >= 0");
}

WalkEnv::WalkEnv(const runtime::Scenario& scenario, const EnvOptions& options)
    : base_yaml_(scenario.config.to_yaml()),
      options_(options),
      registry_(builtin::make_registry()),
      scenario_(std::make_unique<runtime::Scenario>(scenario)) {
  check(options_);
  if (scenario.controller_type != "hlip") {
    throw std::invalid_argument("stride.envs: scenario '" + scenario.name +
                                "' has controller.type '" + scenario.controller_type +
                                "'; the environment needs the H-LIP ('hlip')");
  }
  builtin::validate(registry_, scenario);
}

WalkEnv::~WalkEnv() = default;
WalkEnv::WalkEnv(WalkEnv&&) noexcept = default;
WalkEnv& WalkEnv::operator=(WalkEnv&&) noexcept = default;

int WalkEnv::observation_size() const {
  return options_.action == ActionLevel::kStepResidual ? kResidualSize : kBaseSize;
}
int WalkEnv::action_size() const {
  return options_.action == ActionLevel::kStepResidual ? 2 : kNumJoints;
}
std::span<const std::string_view> WalkEnv::observation_names() const {
  return std::span(policy::kObservationNames).first(static_cast<std::size_t>(observation_size()));
}
std::span<const double> WalkEnv::observation_low() const {
  return std::span(policy::kObservationLow).first(static_cast<std::size_t>(observation_size()));
}
std::span<const double> WalkEnv::observation_high() const {
  return std::span(policy::kObservationHigh).first(static_cast<std::size_t>(observation_size()));
}

double WalkEnv::time_s() const { return obs_.time_s; }

const Backend& WalkEnv::backend() const {
  if (!backend_) throw std::logic_error("stride.envs: no robot before the first reset()");
  return *backend_;
}
const Controller& WalkEnv::controller() const {
  if (!controller_) throw std::logic_error("stride.envs: no controller before the first reset()");
  return *controller_;
}

void WalkEnv::reset(std::uint64_t seed, std::span<double> obs,
                    const std::vector<runtime::Override>& overrides) {
  require(obs.size() == static_cast<std::size_t>(observation_size()),
          "reset: observation buffer has " + std::to_string(obs.size()) + " values, expected " +
              std::to_string(observation_size()));
  if (backend_) backend_->stop();
  config::Config c = config::Config::from_string(base_yaml_, "stride.envs scenario");
  c.set("scenario.seed", std::to_string(seed), "stride.envs reset(seed)");
  draws_.clear();
  if (options_.randomize) {
    std::mt19937_64 rng(seed);
    const evaluate::ModelDraw d =
        evaluate::draw_model_error(options_.ranges, rng, "stride.envs randomize");
    for (const auto& o : d.overrides) c.set(o.key, o.value, o.source);
    draws_ = d.draws;
  }
  for (const auto& o : overrides) c.set(o.key, o.value, o.source);
  scenario_ = std::make_unique<runtime::Scenario>(runtime::scenario_from_config(std::move(c)));
  builtin::Built b = builtin::build(registry_, *scenario_, "sim");
  backend_ = std::move(b.backend);
  controller_ = std::move(b.controller);
  walker_ = dynamic_cast<control::WalkingController*>(controller_.get());
  if (walker_ == nullptr)
    throw std::logic_error("stride.envs: the hlip controller is not an H-LIP");
  velocity_desired_mps_ = walker_->velocity_desired_mps();
  obs_ = backend_->read();
  controller_->reset(obs_);
  if (options_.action == ActionLevel::kJointTargets) {
    // The H-LIP's own first command (its held posture and PD gains) is the joint level's zero.
    neutral_ = controller_->update(obs_);
    neutral_.mode = JointMode::kActive;
    neutral_.qd_des_radps.fill(0.0);
    neutral_.tau_ff_Nm.fill(0.0);
    controller_->reset(obs_);
  }
  done_ = false;
  observe(obs);
}

void WalkEnv::observe(std::span<double> out) const {
  // The layout a deployed policy sees too (policy/observation.hpp). A NaN from a sensor stays a
  // NaN for the policy to see; the bounds are infinite there.
  policy::fill_observation(obs_, velocity_desired_mps_,
                           options_.action == ActionLevel::kStepResidual ? walker_ : nullptr, out);
}

void WalkEnv::tick(const JointCommand& command) {
  backend_->write(command);
  obs_ = backend_->read();
}

StepResult WalkEnv::step(std::span<const double> action, std::span<double> obs) {
  require(!done_, "step() after the episode ended: call reset()");
  require(action.size() == static_cast<std::size_t>(action_size()),
          "step: action has " + std::to_string(action.size()) + " values, expected " +
              std::to_string(action_size()) + " (" + std::string(name(options_.action)) + ")");
  require(obs.size() == static_cast<std::size_t>(observation_size()),
          "step: observation buffer has " + std::to_string(obs.size()) + " values, expected " +
              std::to_string(observation_size()));
  std::array<double, kNumJoints> a{};
  for (std::size_t i = 0; i < action.size(); ++i) {
    require(std::isfinite(action[i]), "step: action[" + std::to_string(i) + "] is not finite");
    a[i] = std::clamp(action[i], -1.0, 1.0);
  }
  if (options_.action == ActionLevel::kStepResidual) {
    walker_->set_step_residual(
        {options_.step_length_scale_m * a[0], options_.step_time_scale_s * a[1]});
  }
  const Diagnostics* diag = backend_->diagnostics();
  const double dt = 1.0 / scenario_->control_rate_hz;
  StepResult r;
  for (int k = 0; k < options_.ticks_per_step; ++k) {
    JointCommand cmd;
    if (options_.action == ActionLevel::kStepResidual) {
      cmd = controller_->update(obs_);
    } else {
      cmd = neutral_;
      for (int j = 0; j < kNumJoints; ++j) cmd.q_des_rad[j] += options_.joint_scale_rad * a[j];
    }
    tick(cmd);
    const double dv = (diag->base_xd_mps - velocity_desired_mps_) / options_.reward_speed_scale_mps;
    r.reward += dt * (std::exp(-dv * dv) + options_.alive_reward_per_s);
    const bool fell = diag->collapsed || controller_->state().walk_state == WalkState::kFallen;
    if (fell) {
      r.terminated = true;
      r.reward -= options_.fall_penalty;
      break;
    }
    if (obs_.time_s >= options_.episode_s - 1e-9) {
      r.truncated = true;
      break;
    }
  }
  done_ = r.terminated || r.truncated;
  if (done_) backend_->stop();
  observe(obs);
  return r;
}

WalkEnvBatch::WalkEnvBatch(const runtime::Scenario& scenario, const EnvOptions& options,
                           int count) {
  require(count >= 1 && count <= 4096,
          "batch of " + std::to_string(count) + " environments: expected 1..4096");
  envs_.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) envs_.emplace_back(scenario, options);
}

void WalkEnvBatch::reset(std::span<const std::uint64_t> seeds, std::span<double> obs) {
  const std::size_t n = envs_.size();
  const auto no = static_cast<std::size_t>(envs_[0].observation_size());
  require(seeds.size() == n, "reset: " + std::to_string(seeds.size()) + " seeds for " +
                                 std::to_string(n) + " environments");
  require(obs.size() == n * no, "reset: observation buffer has " + std::to_string(obs.size()) +
                                    " values, expected " + std::to_string(n * no));
  for (std::size_t i = 0; i < n; ++i) envs_[i].reset(seeds[i], obs.subspan(i * no, no));
}

void WalkEnvBatch::step(std::span<const double> actions, std::span<double> obs,
                        std::span<double> rewards, std::span<std::uint8_t> terminated,
                        std::span<std::uint8_t> truncated) {
  const std::size_t n = envs_.size();
  const auto na = static_cast<std::size_t>(envs_[0].action_size());
  const auto no = static_cast<std::size_t>(envs_[0].observation_size());
  require(actions.size() == n * na, "step: actions hold " + std::to_string(actions.size()) +
                                        " values, expected " + std::to_string(n * na));
  require(obs.size() == n * no && rewards.size() == n && terminated.size() == n &&
              truncated.size() == n,
          "step: output buffers do not match the batch");
  for (std::size_t i = 0; i < n; ++i) {
    if (envs_[i].done()) {
      rewards[i] = 0.0;
      continue;
    }
    const StepResult r = envs_[i].step(actions.subspan(i * na, na), obs.subspan(i * no, no));
    rewards[i] = r.reward;
    terminated[i] = r.terminated ? 1 : 0;
    truncated[i] = r.truncated ? 1 : 0;
  }
}

}  // namespace stride::learn
