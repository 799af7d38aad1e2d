// The examples' entries in the registry: `controller.type: raibert`, the tutorial's controller
// (docs/tutorials/write-a-controller.md). A controller of your own registers the same way.
#pragma once

#include "registry/registry.hpp"

namespace stride::examples {

void register_controllers(registry::Registry& registry);

}  // namespace stride::examples
