#include "control/register_controllers.hpp"

#include "control/walking_controller.hpp"

namespace stride::control {

void register_controllers(registry::Registry& registry) {
  registry.add_controller("hlip", [](const registry::ControllerContext& c) {
    return std::make_unique<WalkingController>(c.robot, parse_walking_params(c.section));
  });
}

}  // namespace stride::control
