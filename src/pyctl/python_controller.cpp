// The Python controller plug-in: a Controller whose reset(), update() and state() are a Python
// object's methods (docs/python.md, "A Python controller in the loop"). Observations and
// commands cross as the `stride` module's own Observation and JointCommand objects (pybind11
// shares their type registration between the module and this plug-in), so a class written for
// `stride.Simulation` runs unchanged here.
//
// Unlike every C++ controller, a tick here allocates (Python objects): the deployment path for a
// learned policy is a C++ controller; this one is for research and for policies in training.
#include <pybind11/embed.h>
#include <pybind11/pybind11.h>

#include <cstdio>
#include <string>

#include "pyctl/python_controller_api.hpp"

namespace py = pybind11;

namespace stride::pyctl {
namespace {

// The interpreter is process-wide by nature: started once by the first Python controller of a
// process that has none (the `stride` tool), kept to the process's end (finalizing it under
// objects the module still holds is unsafe), and its GIL released so any thread may take it.
void ensure_interpreter() {
  if (Py_IsInitialized()) return;
  py::initialize_interpreter(/*init_signal_handlers=*/false);
  PyEval_SaveThread();
}

class PythonController final : public Controller {
 public:
  explicit PythonController(const PythonControllerSpec& spec) : spec_(spec) {
    py::gil_scoped_acquire gil;
    try {
      bind();
    } catch (...) {
      clear();  // the members' references go while the GIL is held, before it is released
      throw;
    }
  }

  ~PythonController() override {
    py::gil_scoped_acquire gil;
    clear();
  }

 private:
  void clear() { reset_ = update_ = state_fn_ = stop_fn_ = set_v_fn_ = instance_ = py::object(); }

  void bind() {
    const PythonControllerSpec& spec = spec_;
    py::module_ sys = py::module_::import("sys");
    py::list path = sys.attr("path");
    for (auto it = spec.sys_path.rbegin(); it != spec.sys_path.rend(); ++it) path.insert(0, *it);
    // The module's types first: observations and commands are cast to and from them.
    py::module_::import("stride._stride");
    const auto colon = spec.module.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == spec.module.size()) {
      throw std::invalid_argument(spec.key + ": '" + spec.module +
                                  "': expected 'package.module:Class'");
    }
    py::module_ mod = py::module_::import(spec.module.substr(0, colon).c_str());
    py::object cls = mod.attr(spec.module.substr(colon + 1).c_str());
    py::dict context;
    context["config"] = py::module_::import("yaml").attr("safe_load")(spec.config_yaml);
    context["scenario_yaml"] = spec.scenario_yaml;
    context["control_period_s"] = spec.control_period_s;
    instance_ = cls(context);
    for (const char* required : {"reset", "update"}) {
      if (!py::hasattr(instance_, required)) {
        throw std::invalid_argument(spec.key + ": " + spec.module + " has no " + required +
                                    "() method");
      }
    }
    reset_ = instance_.attr("reset");
    update_ = instance_.attr("update");
    if (py::hasattr(instance_, "state")) state_fn_ = instance_.attr("state");
    if (py::hasattr(instance_, "request_stop")) stop_fn_ = instance_.attr("request_stop");
    if (py::hasattr(instance_, "set_velocity_desired")) {
      set_v_fn_ = instance_.attr("set_velocity_desired");
    }
  }

 public:
  void reset(const Observation& first) override {
    state_ = ControllerState{};
    failed_ = false;
    py::gil_scoped_acquire gil;
    try {
      reset_(py::cast(first));
      read_state();
    } catch (py::error_already_set& e) {
      fail("reset", e);
    }
  }

  JointCommand update(const Observation& obs) override {
    if (failed_) return safe_command();
    py::gil_scoped_acquire gil;
    try {
      const JointCommand cmd = update_(py::cast(obs)).cast<JointCommand>();
      read_state();
      return cmd;
    } catch (py::error_already_set& e) {
      fail("update", e);
    } catch (const py::cast_error& e) {
      fail_text("update", std::string("did not return a stride.JointCommand: ") + e.what());
    }
    return safe_command();
  }

  void request_stop() override {
    if (!stop_fn_) return;
    py::gil_scoped_acquire gil;
    try {
      stop_fn_();
    } catch (py::error_already_set& e) {
      fail("request_stop", e);
    }
  }

  const ControllerState& state() const override { return state_; }
  double velocity_desired_mps() const override { return state_.velocity_desired_mps; }
  void set_velocity_desired(double v) override {
    if (!set_v_fn_) return;
    py::gil_scoped_acquire gil;
    try {
      set_v_fn_(v);
    } catch (py::error_already_set& e) {
      fail("set_velocity_desired", e);
    }
  }
  JointCommand safe_command() const override {
    JointCommand c;
    c.mode = JointMode::kDamping;
    c.kd_Nms_per_rad.fill(spec_.damping_kd_Nms_per_rad);
    return c;
  }

 private:
  void read_state() {
    if (state_fn_) state_ = state_fn_().cast<ControllerState>();
  }
  // A Python exception is the controller's fault: one line on stderr, damping from then on,
  // kFallen with kFaultControllerFailed, so that the run ends as a fault and says why.
  void fail(const char* where, py::error_already_set& e) { fail_text(where, e.what()); }
  void fail_text(const char* where, const std::string& what) {
    std::string line = what.substr(0, what.find('\n'));
    std::fprintf(stderr, "%s: %s.%s(): %s\n", spec_.key.c_str(), spec_.module.c_str(), where,
                 line.c_str());
    failed_ = true;
    state_.walk_state = WalkState::kFallen;
    state_.fault_flags |= kFaultControllerFailed;
  }

  PythonControllerSpec spec_;
  py::object instance_, reset_, update_, state_fn_, stop_fn_, set_v_fn_;
  ControllerState state_;
  bool failed_ = false;
};

}  // namespace
}  // namespace stride::pyctl

extern "C" __attribute__((visibility("default"))) stride::Controller* stride_make_python_controller(
    const stride::pyctl::PythonControllerSpec& spec, std::string* error) {
  try {
    stride::pyctl::ensure_interpreter();
    return new stride::pyctl::PythonController(spec);
  } catch (py::error_already_set& e) {
    const std::string what = e.what();
    *error = spec.key + ": " + spec.module + ": " + what.substr(0, what.find('\n'));
  } catch (const std::exception& e) {
    *error = e.what();
  }
  return nullptr;
}
