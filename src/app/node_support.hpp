// Shared pieces of the DDS commands (stride node, launch, topic, bench dds): arguments, the
// bus configuration and a Ctrl-C / SIGTERM flag.
#pragma once

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "bus/bus_config.hpp"

namespace stride::app {

/// Options common to the nodes: a scenario, its overrides and the bus settings.
struct NodeArgs {
  std::string scenario;                                   ///< file or name
  std::vector<std::pair<std::string, std::string>> sets;  ///< scenario --set (and --duration...)
  std::vector<std::pair<std::string, std::string>> bus_sets;  ///< --set bus.<key>=...
  std::string bus_file;                                       ///< --bus FILE (default file if "")
  std::string out_dir;                                        ///< --out DIR
  bool log = true;                                            ///< not --no-log
  bool real_time = false;  ///< --real-time: the sim node paces its cycles to the wall clock
};

/// Parses [<scenario>] [--duration S] [--seed N] [--out DIR] [--no-log] [--real-time] [--bus FILE]
/// [--set key=value]...; `need_scenario` makes the scenario mandatory. Throws ConfigError.
NodeArgs parse_node_args(const std::vector<std::string>& args, bool need_scenario);

/// The bus settings of these arguments.
bus::BusConfig node_bus_config(const NodeArgs& a);

/// Set by SIGINT/SIGTERM once install_stop_signals() ran; every wait of the DDS commands polls it.
const std::atomic<bool>& stop_requested();
void install_stop_signals();

}  // namespace stride::app
