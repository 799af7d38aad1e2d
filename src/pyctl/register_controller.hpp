// `controller.type: python`: a controller written in Python, run inside stride's loop
// (docs/python.md). Its section:
//   type: python
//   module: package.module:Class     # imported with the paths below first on sys.path
//   python_path: [dir, ...]          # optional, relative to the file that sets it
//   damping_kd_Nms_per_rad: 1.0      # optional: the safe state's damping
//   ...                              # anything else: the class's own keys (it checks them)
#pragma once

#include "registry/registry.hpp"

namespace stride::pyctl {

void register_controller(registry::Registry& registry);

}  // namespace stride::pyctl
