// The control library's entry in the registry: `controller.type: hlip`, the H-LIP walker.
#pragma once

#include "registry/registry.hpp"

namespace stride::control {

/// Adds "hlip" (WalkingController from the `controller` section).
void register_controllers(registry::Registry& registry);

}  // namespace stride::control
