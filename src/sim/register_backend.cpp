#include "sim/register_backend.hpp"

#include "model/rig_description.hpp"

namespace stride::sim {
namespace {

// The propellers the simulation pushes with are the real rig's (the top-level `rig`).
model::RigDescription rig_of(const registry::BackendContext& c) {
  return model::parse_rig_description(c.config.section("rig"));
}

SimParams params_of(const registry::BackendContext& c, const model::RigDescription& rig) {
  return parse_sim_params(c.config.section("sim"), rig, c.control_period_s, c.gravity_mps2);
}

}  // namespace

std::unique_ptr<MujocoBackend> make_mujoco_backend(const registry::BackendContext& c) {
  const model::RigDescription rig = rig_of(c);
  return std::make_unique<MujocoBackend>(c.robot, rig, params_of(c, rig), c.seed);
}

void register_backend(registry::Registry& registry) {
  registry.add_backend(
      "sim", "sim",
      [](const registry::BackendContext& c) -> std::unique_ptr<Backend> {
        return make_mujoco_backend(c);
      },
      [](const registry::BackendContext& c) { params_of(c, rig_of(c)); });
}

}  // namespace stride::sim
