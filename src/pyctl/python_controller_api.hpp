// The boundary between stride and the Python controller plug-in (`controller.type: python`).
// The plug-in (python_controller.cpp, a shared object loaded with dlopen only when a scenario
// names a Python controller) holds everything that touches the interpreter, so nothing else in
// stride links libpython: the `stride` tool loads libpython for it at that moment, and inside a
// Python process (the `stride` module) the interpreter's own symbols serve it.
#pragma once

#include <string>
#include <vector>

#include "core/interfaces.hpp"

namespace stride::pyctl {

/// What the plug-in needs to build a Python controller, as plain data.
struct PythonControllerSpec {
  std::string module;  ///< "pkg.mod:Class"
  std::string key;     ///< where `module` was set ("file: controller.module"), for errors
  std::vector<std::string> sys_path;  ///< prepended to sys.path (the stride package's first)
  std::string config_yaml;            ///< the controller section, for the class's own keys
  std::string scenario_yaml;          ///< the whole resolved scenario
  double control_period_s = 1e-3;
  double damping_kd_Nms_per_rad = 1.0;  ///< the safe state's damping (also after an exception)
};

/// The plug-in's one entry point: a new controller, or null with `error` set (one line naming
/// the module and what Python said).
using MakeController = Controller* (*)(const PythonControllerSpec& spec, std::string* error);
inline constexpr const char* kMakeControllerSymbol = "stride_make_python_controller";

}  // namespace stride::pyctl
