// The real robot's entry in the registry: back-end kind "hw", section `hw`.
#pragma once

#include <memory>

#include "hw/hardware_robot.hpp"
#include "registry/registry.hpp"

namespace stride::hw {

/// The `hw` section with what the robot's world and rate decide (the gravity the pitch filter
/// expects, the link period). Throws config::ConfigError naming file and key.
HwParams hw_params_of(const registry::BackendContext& context);

/// The real robot of a resolved tree, with the Linux devices of its `hw` section (absent ones
/// recorded, see open_sensors). start() does the handshake.
std::unique_ptr<HardwareRobot> make_hardware_robot(const registry::BackendContext& context);

/// Adds "hw".
void register_backend(registry::Registry& registry);

}  // namespace stride::hw
