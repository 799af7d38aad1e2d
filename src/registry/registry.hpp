// The registry: names to factories, for controllers (`controller.type`) and back-ends (the kind
// of robot a run drives: "sim", "hw", ...). Each library registers what it has (control/ the
// H-LIP walker, examples/ the tutorial's controller, sim/ the MuJoCo robot, hw/ the real one),
// and the code that builds a run asks the registry by name, so the runtime that runs it knows
// only the core interfaces. A Registry is a plain object: no global table, no static
// registration.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "config/config.hpp"
#include "core/interfaces.hpp"
#include "model/robot_description.hpp"

namespace stride::registry {

/// What a controller factory gets: the robot it controls and its `controller` section (which it
/// reads and validates, naming file, key and range in every error).
struct ControllerContext {
  const model::RobotDescription& robot;
  config::Section section;
  /// The whole resolved tree (for a controller that hands the scenario on: the Python one);
  /// null where none is at hand.
  const config::Config* tree = nullptr;
};

/// What a back-end factory gets: the whole resolved tree (it reads its own section), the robot,
/// the world, the run's seed and the control period.
struct BackendContext {
  const config::Config& config;
  const model::RobotDescription& robot;
  double gravity_mps2 = 9.81;
  std::uint64_t seed = 0;
  double control_period_s = 1e-3;
  bool dry_run = true;  ///< hardware: the motors are never enabled
};

using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerContext&)>;
using BackendFactory = std::function<std::unique_ptr<Backend>(const BackendContext&)>;
/// Reads and validates a back-end's section without building the back-end (so a run on one
/// back-end still rejects a typo in another's section).
using SectionCheck = std::function<void(const BackendContext&)>;

class Registry {
 public:
  /// Throws std::invalid_argument if `type` is already registered.
  void add_controller(std::string type, ControllerFactory make);
  /// `section`: the top-level config section the back-end owns ("sim", "hw").
  void add_backend(std::string kind, std::string section, BackendFactory make, SectionCheck check);

  /// Builds a `type` controller; throws config::ConfigError naming the known types.
  std::unique_ptr<Controller> make_controller(std::string_view type,
                                              const ControllerContext& context) const;
  /// Builds a `kind` back-end; throws config::ConfigError naming the known kinds.
  std::unique_ptr<Backend> make_backend(std::string_view kind, const BackendContext& context) const;
  /// Checks the section of every registered back-end the tree has.
  void check_backend_sections(const BackendContext& context) const;

  std::vector<std::string> controller_types() const;
  std::vector<std::string> backend_kinds() const;

 private:
  struct ControllerEntry {
    std::string type;
    ControllerFactory make;
  };
  struct BackendEntry {
    std::string kind, section;
    BackendFactory make;
    SectionCheck check;
  };
  std::vector<ControllerEntry> controllers_;
  std::vector<BackendEntry> backends_;
};

}  // namespace stride::registry
