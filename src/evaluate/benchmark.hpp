// A benchmark file (`stride evaluate <benchmark.yaml>`, docs/benchmark.md): controllers, and the
// batteries of conditions every controller is scored under -- speed tracking, propeller pushes,
// terrains, a randomized model, faults -- each condition run as seeded trials. Expanded into
// sweep cells (sweep/sweep_spec.hpp), so the sweep's runner, resumption and sharding run them.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "runtime/scenario.hpp"
#include "sweep/sweep_spec.hpp"

namespace stride::evaluate {

/// One controller under test: a scenario, the key its desired speed is set through, and the
/// overrides that make it this controller (e.g. adaptation on).
struct ControllerEntry {
  std::string name;
  sweep::ScenarioRef scenario;
  std::string speed_key;  ///< dotted key of the desired forward speed (m/s)
  std::vector<runtime::Override> overrides;
};

/// What makes a trial a success (docs/benchmark.md, "Success").
struct SuccessRule {
  /// Walked to the end of the run (outcome "walked"): never fell, never went to a fault stop.
  bool must_walk = true;
  /// Also |mean speed - desired| over the run's last half at most this (m/s); unset: not graded.
  std::optional<double> max_velocity_error_mps;
  /// Fault trials: the stack recovered or reached the safe state in time (summary `faults`).
  bool fault_handled = false;
};

/// One cell of the benchmark: a battery's condition, run by every controller for every trial.
struct Condition {
  std::string battery;  ///< speed, push, terrain, mismatch, faults
  std::string id;       ///< unique, filesystem-safe ("push_held_fore_8N")
  /// What the condition is, for the scorecard: numbers (force_N, impulse_Ns, speed_mps...) and
  /// words (direction, material). A held push has duration_s null.
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> words;
  std::vector<runtime::Override> overrides;  ///< the same for every trial
  double duration_s = 0.0;
  SuccessRule success;
  /// Per-trial draws (seeded by condition and trial, the same for every controller).
  enum class Draw : std::uint8_t { kNone, kPushPhase, kModel };
  Draw draw = Draw::kNone;
  double push_start_s = 0.0;  ///< kPushPhase: the push starts in [start, start + window)
  double push_window_s = 0.0;
  std::string push_template;  ///< kPushPhase: the disturbance with "{start}" for the time
};

/// Ranges the randomized-model battery draws from, each uniform (docs/benchmark.md).
struct ModelRanges {
  std::array<double, 2> mass_scale{1.0, 1.0};
  std::array<double, 2> inertia_scale{1.0, 1.0};
  double com_offset_m = 0.0;  ///< each of x and z uniform in [-this, this]
  std::array<double, 2> link_length_scale{1.0, 1.0};
  std::array<double, 2> motor_constant_scale{1.0, 1.0};
  std::array<double, 2> rotor_inertia_scale{1.0, 1.0};
  std::array<double, 2> coulomb_friction_scale{1.0, 1.0};
  std::array<double, 2> latency_s{0.0, 0.0};  ///< rounded to whole control periods
};

struct Spec {
  std::filesystem::path file;
  std::string name;
  std::string description;
  int trials = 1;
  std::uint64_t seed_base = 1;  ///< trial k of every cell runs seed seed_base + k
  std::vector<ControllerEntry> controllers;
  std::vector<Condition> conditions;  ///< in battery order
  ModelRanges model_ranges;
  bool quick = false;
};

struct LoadOptions {
  bool quick = false;         ///< apply each battery's `quick:` replacements and quick.trials
  std::optional<int> trials;  ///< --trials
  /// --controllers: names of the file's controllers, or scenario names/paths to add as
  /// controllers (speed key `controller.<type>.velocity_desired_mps`). Empty: the file's.
  std::vector<std::string> controllers;
};

/// Loads and validates a benchmark file. Throws config::ConfigError (one line: file, key).
Spec load_benchmark(const std::filesystem::path& file, const LoadOptions& options = {});

/// One run: controller x condition x trial.
struct Trial {
  const ControllerEntry* controller = nullptr;
  const Condition* condition = nullptr;
  int trial = 0;
  std::map<std::string, double> draws;  ///< what this trial drew (push start, model factors)
  sweep::Cell cell;                     ///< the run as the sweep machinery runs it
};

/// All trials in stable order (controllers, conditions, trials); each trial's scenario is loaded
/// with its overrides (a bad key in any throws before anything runs). `cell.index` is the
/// position, what --shard splits on.
std::vector<Trial> expand_trials(const Spec& spec);

/// One robot drawn from `ranges`: the sim.model_error (and link latency) overrides, and the
/// values drawn, by name. Used by the randomized-model battery and by the learning environment's
/// domain randomization, so both draw the same robots.
struct ModelDraw {
  std::vector<runtime::Override> overrides;
  std::map<std::string, double> draws;
};
ModelDraw draw_model_error(const ModelRanges& ranges, std::mt19937_64& rng,
                           const std::string& source);

/// The override that sets a condition's push given the drawn start time (exposed for tests).
std::string push_disturbance(const Condition& c, double start_s);

}  // namespace stride::evaluate
