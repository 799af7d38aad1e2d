// Pieces of `stride hw` that `stride node hardware` shares (implemented in cmd_hw.cpp).
#pragma once

#include <string>
#include <vector>

#include "config/config.hpp"
#include "hw/hardware_robot.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {

/// The resolved tree of a hardware run: the scenario with an `hw` section from `hw_file`
/// (config/hw/default.yaml if "") unless it already has one (a run folder's config.yaml), then
/// the overrides. Throws ConfigError naming the file and key.
config::Config load_hw_run_config(const std::string& scenario_arg, const std::string& hw_file,
                                  const std::vector<runtime::Override>& sets);

/// The run folder's hw.json: fault, notes, pacer, link statistics, round-trip quantiles.
std::string hw_run_json(const hw::HardwareRobot& robot, bool dry_run, bool interrupted);

}  // namespace stride::app
