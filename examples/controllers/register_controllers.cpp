#include "controllers/register_controllers.hpp"

#include "controllers/raibert_walker.hpp"

namespace stride::examples {

void register_controllers(registry::Registry& registry) {
  registry.add_controller("raibert", [](const registry::ControllerContext& c) {
    return std::make_unique<RaibertWalker>(c.robot, parse_raibert_params(c.section));
  });
}

}  // namespace stride::examples
