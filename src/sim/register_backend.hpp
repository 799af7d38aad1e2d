// The simulation's entry in the registry: back-end kind "sim", section `sim`.
#pragma once

#include <memory>

#include "registry/registry.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::sim {

/// The MuJoCo back-end of a resolved tree (its `sim` and `rig` sections, the world's gravity, the
/// seed).
std::unique_ptr<MujocoBackend> make_mujoco_backend(const registry::BackendContext& context);

/// Adds "sim".
void register_backend(registry::Registry& registry);

}  // namespace stride::sim
