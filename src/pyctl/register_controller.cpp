#include "pyctl/register_controller.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <memory>
#include <string>

#include "config/config.hpp"
#include "pyctl/python_controller_api.hpp"

namespace stride::pyctl {
namespace {

namespace fs = std::filesystem;

// A file's directory from a source_of() text ("path/file.yaml", "--set", ...).
fs::path base_dir_of(const std::string& source) {
  const fs::path p(source);
  return p.has_parent_path() && fs::exists(p) ? p.parent_path() : fs::current_path();
}

// The plug-in, loaded once per process and never unloaded: the interpreter keeps its code.
MakeController load_plugin(const std::string& key) {
  // Inside a Python process the interpreter's symbols are there; in the stride tool they are
  // made global first, so the plug-in and the modules it imports resolve against one libpython.
  if (dlsym(RTLD_DEFAULT, "Py_IsInitialized") == nullptr &&
      dlopen(STRIDE_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    throw config::ConfigError(key + ": python: cannot load " + STRIDE_LIBPYTHON + ": " + dlerror());
  }
  void* plugin = dlopen(STRIDE_PYCTL_PLUGIN, RTLD_NOW | RTLD_LOCAL);
  if (plugin == nullptr) {
    throw config::ConfigError(key + ": python: cannot load the plug-in " +
                              std::string(STRIDE_PYCTL_PLUGIN) + ": " + dlerror() +
                              " (build the stride_python_controller target)");
  }
  auto make = reinterpret_cast<MakeController>(dlsym(plugin, kMakeControllerSymbol));
  if (make == nullptr) {
    throw config::ConfigError(key + ": python: the plug-in has no " +
                              std::string(kMakeControllerSymbol));
  }
  return make;
}

std::unique_ptr<Controller> make(const registry::ControllerContext& c) {
  const config::Section& s = c.section;
  PythonControllerSpec spec;
  spec.module = s.string("module");
  spec.key = s.source_of("module") + ": " + s.key_path("module");
  spec.sys_path.push_back(STRIDE_PYTHON_DIR);  // the stride package of this build
  if (s.has("python_path")) {
    const fs::path base = base_dir_of(s.source_of("python_path"));
    for (const auto& p : s.strings("python_path")) {
      const fs::path dir = fs::path(p).is_absolute() ? fs::path(p) : base / p;
      if (!fs::is_directory(dir)) {
        s.fail("python_path", "'" + p + "': no such directory (" + dir.string() + ")");
      }
      spec.sys_path.push_back(fs::weakly_canonical(dir).string());
    }
  }
  spec.damping_kd_Nms_per_rad = s.number_or("damping_kd_Nms_per_rad", 1.0, 0.0, 100.0);
  spec.control_period_s = 1.0 / s.number("rate_hz", 50.0, 10000.0);
  spec.config_yaml = s.take_yaml();
  if (c.tree != nullptr) spec.scenario_yaml = c.tree->to_yaml();
  std::string error;
  Controller* controller = load_plugin(spec.key)(spec, &error);
  if (controller == nullptr) throw config::ConfigError(error);
  return std::unique_ptr<Controller>(controller);
}

}  // namespace

void register_controller(registry::Registry& registry) { registry.add_controller("python", make); }

}  // namespace stride::pyctl
