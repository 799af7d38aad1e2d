// A scenario: one YAML file (robot, world, controller, back-end sections, run settings) resolved,
// overridden and read into what every run needs. The controller's and the back-ends' own sections
// are read by their factories (registry/registry.hpp) when a run is built; only then is the whole
// tree checked for unknown keys.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "log/mcap_writer.hpp"
#include "model/robot_description.hpp"

namespace stride::runtime {

struct Scenario {
  config::Config config;  ///< the resolved tree (what config.yaml shows)
  std::string name;
  std::string description;
  double duration_s = 0.0;
  double stop_at_s = -1.0;  ///< optional `scenario.stop_at_s`: stop walking then (< 0: never)
  std::uint64_t seed = 0;
  model::RobotDescription robot;
  double gravity_mps2 = 9.81;       ///< `world.gravity_mps2`
  std::string controller_type;      ///< `controller.type` (default "hlip"), a registry name
  double control_rate_hz = 1000.0;  ///< `controller.rate_hz`: the loop's rate
  log::McapWriterOptions mcap;      ///< optional `log.mcap` section (chunking of log.mcap)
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

/// Loads `path`, applies the overrides in order and reads the run settings, the robot and the
/// world. Throws config::ConfigError with file (or option), key and allowed range.
Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides);
/// Same, with ("dotted.key", "value") pairs attributed to --set.
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, std::string>>& sets);
/// Reads an already-resolved tree (e.g. a run folder's config.yaml).
Scenario scenario_from_config(config::Config config);

}  // namespace stride::runtime
