// Pieces of `stride hw` that `stride node hardware` shares (implemented in cmd_hw.cpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/node_support.hpp"
#include "config/config.hpp"
#include "hw/hardware_robot.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {

/// config/hw/default.yaml (the working directory's, then the source tree's). Throws ConfigError.
std::filesystem::path default_hw_file();

/// `stride node propellers` (cmd_node_propellers.cpp).
int run_propellers_node(const NodeArgs& a, const std::string& hw_file);

/// The resolved tree of a hardware run: the scenario with an `hw` section from `hw_file`
/// (config/hw/default.yaml if "") unless it already has one (a run folder's config.yaml), then
/// the overrides. Throws ConfigError naming the file and key.
config::Config load_hw_run_config(const std::string& scenario_arg, const std::string& hw_file,
                                  const std::vector<runtime::Override>& sets);

/// What the loop's real-time pacer counted.
struct PacerStats {
  long cycles = 0;
  long overruns = 0;
  double max_wake_latency_s = 0.0;
};

/// The run folder's hw.json: fault, notes, lifecycle state, pacing, link statistics, round-trip
/// quantiles.
std::string hw_run_json(const hw::HardwareRobot& robot, const PacerStats& pacing, bool dry_run,
                        bool interrupted);

}  // namespace stride::app
