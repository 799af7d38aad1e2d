// A scenario: one YAML file (robot, controller, sim, run settings) resolved, overridden and
// validated into the objects of one run, and the run itself with its run folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "control/walking_controller.hpp"
#include "controllers/raibert_walker.hpp"
#include "log/mcap_writer.hpp"
#include "model/robot_description.hpp"
#include "runtime/metrics.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::runtime {

struct Scenario {
  config::Config config;  ///< the resolved tree (what config.yaml shows)
  std::string name;
  std::string description;
  double duration_s = 0.0;
  double stop_at_s = -1.0;  ///< optional `scenario.stop_at_s`: stop walking then (< 0: never)
  std::uint64_t seed = 0;
  model::RobotDescription robot;
  /// `controller.type`: "hlip" (the default when absent, WalkingController) or "raibert"
  /// (examples/controllers/, the tutorial's example). make_controller() builds it.
  std::string controller_type = "hlip";
  control::WalkingParams controller;  ///< hlip: all of it; raibert: only rate_hz is set
  examples::RaibertParams raibert;    ///< raibert only
  sim::SimParams sim;
  log::McapWriterOptions mcap;  ///< optional `log.mcap` section (chunking of log.mcap)
};

/// One command-line override of the resolved tree; `source` names it in error messages.
struct Override {
  std::string key;    ///< dotted path, e.g. "controller.hlip.z0_m"
  std::string value;  ///< YAML scalar or list
  std::string source = "--set";
};

/// A scenario argument: an existing file, or a name under config/scenarios/ (the working
/// directory's, then the source tree's). Throws config::ConfigError listing the known names.
std::filesystem::path resolve_scenario(const std::string& arg);

/// Loads `path`, applies the overrides in order, validates everything and rejects unknown keys.
/// Throws config::ConfigError with file (or option), key and allowed range.
Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides);
/// Same, with ("dotted.key", "value") pairs attributed to --set.
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, std::string>>& sets);
/// Validates an already-resolved tree (e.g. a run folder's config.yaml).
Scenario scenario_from_config(config::Config config);

/// The scenario's controller (`controller.type`).
std::unique_ptr<Controller> make_controller(const Scenario& scenario);

struct RunOutput {
  Summary summary;
  long cycles = 0;
};

/// Makes an extra per-cycle sink once the run's back-end exists (e.g. a video recorder that reads
/// the MuJoCo state); the caller owns it (it may outlive the run). Null result: none.
using ExtraLogFactory = std::function<CycleLog*(sim::MujocoBackend& backend)>;

/// Runs the scenario in simulation. With a non-empty out_dir, writes summary.json, report.md,
/// config.yaml, cycles.csv and log.mcap there (the folder is created).
RunOutput run_simulation(const Scenario& scenario, const std::filesystem::path& out_dir,
                         const ExtraLogFactory& extra_log = {});

/// report.md content: the summary as a human-readable table.
std::string summary_markdown(const Scenario& scenario, const Summary& summary);

/// summary.json content.
std::string summary_json(const Scenario& scenario, const Summary& summary);

}  // namespace stride::runtime
