// The Python module `stride._stride` (pybind11): the same scenarios, back-ends, controllers, run
// folders and logs as the `stride` command, for Python users and the learning environment.
// The Python package around it (python/stride/) adds the environments and the run reader.
// Arrays inside Observation and JointCommand are handed to Python as numpy views of the C++
// struct (no copy; the view keeps its owner alive); the environments write into numpy buffers
// the caller owns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "control/walking_controller.hpp"
#include "core/interfaces.hpp"
#include "learn/walk_env.hpp"
#include "log/mcap_flatten.hpp"
#include "policy/mlp.hpp"
#include "policy/observation.hpp"
#include "render/gl_context.hpp"
#include "render/render_params.hpp"
#include "render/scene_renderer.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace stride::python {
namespace {

// A numpy view of a fixed-size array member of a bound object (writable, no copy).
template <std::size_t N>
py::array_t<double> view(std::array<double, N>& a, const py::object& owner) {
  return py::array_t<double>({static_cast<py::ssize_t>(N)}, {sizeof(double)}, a.data(), owner);
}

template <std::size_t N>
void assign(std::array<double, N>& a, const py::array_t<double, py::array::forcecast>& v,
            const char* what) {
  if (v.ndim() != 1 || static_cast<std::size_t>(v.shape(0)) != N) {
    throw py::value_error(std::string(what) + ": expected " + std::to_string(N) + " values");
  }
  for (std::size_t i = 0; i < N; ++i) a[i] = v.at(static_cast<py::ssize_t>(i));
}

// A flat double buffer of exactly `n` values, C-contiguous and writable, named in errors.
std::span<double> out_buffer(py::array_t<double>& a, std::size_t n, const char* what) {
  if (!(a.flags() & py::array::c_style) || !a.writeable() ||
      static_cast<std::size_t>(a.size()) != n) {
    throw py::value_error(std::string(what) +
                          ": expected a writable C-contiguous float64 array of " +
                          std::to_string(n) + " values");
  }
  return {a.mutable_data(), n};
}

template <class T>
std::span<T> out_buffer_t(py::array_t<T>& a, std::size_t n, const char* what) {
  if (!(a.flags() & py::array::c_style) || !a.writeable() ||
      static_cast<std::size_t>(a.size()) != n) {
    throw py::value_error(std::string(what) + ": expected a writable C-contiguous array of " +
                          std::to_string(n) + " values");
  }
  return {a.mutable_data(), n};
}

py::dict telemetry_dict(const TelemetrySource& s) {
  py::dict d;
  const auto names = s.telemetry_names();
  const auto values = s.telemetry();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    d[py::str(std::string(names[i]))] = values[i];
  }
  return d;
}

py::dict state_dict(const ControllerState& s) {
  py::dict d;
  d["walk_state"] = std::string(name(s.walk_state));
  d["stance"] = std::string(name(s.stance));
  d["steps"] = s.steps;
  d["phase_time_s"] = s.phase_time_s;
  d["velocity_desired_mps"] = s.velocity_desired_mps;
  d["velocity_command_mps"] = s.velocity_command_mps;
  d["last_step_length_m"] = s.last_step_length_m;
  d["fault_flags"] = s.fault_flags;
  return d;
}

py::dict diagnostics_dict(const Diagnostics& g) {
  py::dict d;
  d["base_x_m"] = g.base_x_m;
  d["base_z_m"] = g.base_z_m;
  d["base_xd_mps"] = g.base_xd_mps;
  d["pitch_rad"] = g.pitch_rad;
  d["com_x_m"] = g.com_x_m;
  d["com_z_m"] = g.com_z_m;
  d["com_xd_mps"] = g.com_xd_mps;
  auto arr = [](const auto& a) { return py::array_t<double>(a.size(), a.data()); };
  d["q_rad"] = arr(g.q_rad);
  d["qd_radps"] = arr(g.qd_radps);
  d["torque_Nm"] = arr(g.torque_Nm);
  d["voltage_V"] = arr(g.voltage_V);
  d["current_A"] = arr(g.current_A);
  d["foot_force_N"] = arr(g.foot_force_N);
  d["foot_x_m"] = arr(g.foot_x_m);
  d["foot_xd_mps"] = arr(g.foot_xd_mps);
  d["push_force_N"] = arr(g.push_force_N);
  d["collapsed"] = g.collapsed;
  return d;
}

std::vector<runtime::Override> overrides_of(
    const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<runtime::Override> o;
  for (const auto& [k, v] : pairs) o.push_back({k, v, "stride.load_scenario overrides"});
  return o;
}

// The simulated robot as a Python object: the back-end `stride sim` builds for the scenario.
class Simulation {
 public:
  explicit Simulation(const runtime::Scenario& s)
      : scenario_(s), registry_(builtin::make_registry()) {
    builtin::validate(registry_, scenario_);
    backend_ = registry_.make_backend("sim", builtin::backend_context(scenario_));
    backend_->start();
  }
  ~Simulation() { backend_->stop(); }
  Observation read() { return backend_->read(); }
  void write(const JointCommand& c) { backend_->write(c); }
  void stop() { backend_->stop(); }
  py::object diagnostics() const {
    const Diagnostics* d = backend_->diagnostics();
    return d ? py::object(diagnostics_dict(*d)) : py::none();
  }
  py::dict telemetry() const { return telemetry_dict(*backend_); }
  double control_period_s() const { return 1.0 / scenario_.control_rate_hz; }

 private:
  runtime::Scenario scenario_;
  registry::Registry registry_;
  std::unique_ptr<Backend> backend_;
};

// A registered C++ controller (the scenario's, or another `controller.type`).
class ControllerHandle {
 public:
  ControllerHandle(const runtime::Scenario& s, std::optional<std::string> type)
      : scenario_(s), registry_(builtin::make_registry()) {
    controller_ = registry_.make_controller(
        type.value_or(scenario_.controller_type),
        {scenario_.robot, scenario_.config.section("controller"), &scenario_.config});
  }
  void reset(const Observation& o) { controller_->reset(o); }
  JointCommand update(const Observation& o) { return controller_->update(o); }
  void request_stop() { controller_->request_stop(); }
  ControllerState state() const { return controller_->state(); }
  void set_step_residual(double length_m, double time_s) {
    auto* walker = dynamic_cast<control::WalkingController*>(controller_.get());
    if (walker == nullptr) throw py::type_error("set_step_residual: not an H-LIP controller");
    walker->set_step_residual({length_m, time_s});
  }
  py::dict telemetry() const { return telemetry_dict(*controller_); }
  double velocity_desired() const { return controller_->velocity_desired_mps(); }
  void set_velocity_desired(double v) { controller_->set_velocity_desired(v); }
  JointCommand safe_command() const { return controller_->safe_command(); }

 private:
  runtime::Scenario scenario_;
  registry::Registry registry_;
  std::unique_ptr<Controller> controller_;
};

learn::EnvOptions env_options(const std::string& action, int ticks_per_step, double episode_s,
                              bool randomize, const std::string& benchmark, const py::dict& extra) {
  learn::EnvOptions o;
  o.action = learn::parse_action_level(action);
  o.ticks_per_step = ticks_per_step;
  o.episode_s = episode_s;
  o.randomize = randomize;
  if (randomize) {
    const fs::path file = benchmark.empty() ? config::find_config_file("benchmarks/stride.yaml")
                                            : fs::path(benchmark);
    o.ranges = evaluate::load_benchmark(file).model_ranges;
  }
  for (const auto& [k, v] : extra) {
    const std::string key = py::str(k);
    const double x = v.cast<double>();
    if (key == "step_length_scale_m")
      o.step_length_scale_m = x;
    else if (key == "step_time_scale_s")
      o.step_time_scale_s = x;
    else if (key == "joint_scale_rad")
      o.joint_scale_rad = x;
    else if (key == "reward_speed_scale_mps")
      o.reward_speed_scale_mps = x;
    else if (key == "fall_penalty")
      o.fall_penalty = x;
    else if (key == "alive_reward_per_s")
      o.alive_reward_per_s = x;
    else
      throw py::value_error("stride.envs: unknown option '" + key +
                            "' (step_length_scale_m, step_time_scale_s, joint_scale_rad, "
                            "reward_speed_scale_mps, fall_penalty, alive_reward_per_s)");
  }
  learn::check(o);
  return o;
}

// The environment's frames: the same offscreen scene as `stride sim --video` (config/render/
// default.yaml), of environment i's robot now. The scene is rebuilt when a reset made a new model.
class EnvRenderer {
 public:
  EnvRenderer()
      : params_(render::load_picture_settings(config::find_config_file("render/default.yaml"), {})
                    .render) {}
  py::array_t<std::uint8_t> frame(learn::WalkEnvBatch& batch, int i) {
    const auto* sim = dynamic_cast<const sim::MujocoBackend*>(&batch.env(i).backend());
    if (sim == nullptr) throw py::value_error("stride.envs: render needs the simulated robot");
    gl_.make_current();
    if (sim->model() != model_) {
      renderer_ = std::make_unique<render::SceneRenderer>(
          sim->model(), params_, render::RenderTarget::kOffscreen, params_.width_px,
          params_.height_px, &sim->terrain_track());
      model_ = sim->model();
    }
    const Diagnostics* d = sim->diagnostics();
    renderer_->update(sim->model(), sim->data(), d ? d->push_force_N : std::array<double, 2>{});
    renderer_->render({0, 0, params_.width_px, params_.height_px});
    py::array_t<std::uint8_t> rgb({params_.height_px, params_.width_px, 3});
    renderer_->read_rgb({rgb.mutable_data(), static_cast<std::size_t>(rgb.size())});
    return rgb;
  }

 private:
  render::RenderParams params_;
  render::HeadlessGlContext gl_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  const mjModel* model_ = nullptr;
};

std::vector<std::string> names_of(std::span<const std::string_view> n) {
  return {n.begin(), n.end()};
}

// Every message of the chosen topics, flattened as `stride log export-csv` does: per topic, the
// column names and one list of text values per column (the Python side makes numbers of them).
py::dict read_log(const std::string& path, const std::vector<std::string>& topics) {
  // Columns of text values per channel, filled row by row (log::flatten_mcap decodes).
  struct Table {
    std::vector<std::vector<std::string>> columns;
    std::vector<double> time_s;
    std::uint64_t ragged = 0;  // messages with other sequence lengths: not a table row
  };
  const std::set<std::string> wanted(topics.begin(), topics.end());
  std::map<std::string, Table> tables_of;
  const log::FlattenedLog flat = log::flatten_mcap(
      path, wanted,
      [&](log::FlattenedTopic& t, std::uint64_t log_time_ns, const std::vector<std::string>& names,
          const std::vector<std::string>& values) {
        Table& table = tables_of[t.topic];
        if (names != t.header) {
          ++table.ragged;
          return;
        }
        if (table.columns.empty()) table.columns.resize(names.size());
        table.time_s.push_back(static_cast<double>(log_time_ns) * 1e-9);
        for (std::size_t k = 0; k < values.size(); ++k) table.columns[k].push_back(values[k]);
      });
  const log::McapScan& scan = flat.scan;
  py::dict result, tables, problems;
  std::set<std::string> seen;
  for (const auto& [id, ch] : scan.channels) {
    seen.insert(ch.topic);
    auto it = flat.topics.find(id);
    if (it == flat.topics.end()) continue;
    const log::FlattenedTopic& t = it->second;
    if (!t.error.empty()) {
      problems[py::str(ch.topic)] = t.error;
      continue;
    }
    Table& tab = tables_of[ch.topic];
    tab.columns.resize(t.header.size());
    py::dict table;
    table["log_time_s"] = py::array_t<double>(tab.time_s.size(), tab.time_s.data());
    for (std::size_t k = 0; k < t.header.size(); ++k) table[py::str(t.header[k])] = tab.columns[k];
    tables[py::str(ch.topic)] = table;
    if (t.bad + tab.ragged > 0) {
      problems[py::str(ch.topic)] = std::to_string(t.bad + tab.ragged) + " malformed messages";
    }
  }
  for (const auto& w : wanted) {
    if (seen.count(w) == 0) {
      std::string known;
      for (const auto& s : seen) known += (known.empty() ? "" : ", ") + s;
      throw py::key_error(path + ": no topic " + w + " (topics: " + known + ")");
    }
  }
  result["topics"] = tables;
  result["problems"] = problems;
  result["complete"] = scan.complete;
  result["stopped"] = scan.stopped;
  py::list crc;
  for (const auto& p : scan.problems) crc.append(p);
  result["file_problems"] = crc;
  return result;
}

}  // namespace
}  // namespace stride::python

PYBIND11_MODULE(_stride, m) {
  using namespace stride;
  using namespace stride::python;
  m.doc() = "stride: STRIDE's scenarios, simulation, controllers, runs and logs (docs/python.md)";
  py::register_exception<config::ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::enum_<JointMode>(m, "JointMode")
      .value("DISABLED", JointMode::kDisabled)
      .value("DAMPING", JointMode::kDamping)
      .value("ACTIVE", JointMode::kActive);

  py::enum_<WalkState>(m, "WalkState")
      .value("HOLD", WalkState::kHold)
      .value("TOUCHDOWN", WalkState::kTouchdown)
      .value("WALKING", WalkState::kWalking)
      .value("STOPPED", WalkState::kStopped)
      .value("FALLEN", WalkState::kFallen);
  py::enum_<Side>(m, "Side").value("RIGHT", Side::kRight).value("LEFT", Side::kLeft);

  py::class_<ControllerState>(m, "ControllerState",
                              "What every walking controller reports each cycle (a Python "
                              "controller's state() returns one).")
      .def(py::init<>())
      .def_readwrite("walk_state", &ControllerState::walk_state)
      .def_readwrite("stance", &ControllerState::stance)
      .def_readwrite("steps", &ControllerState::steps)
      .def_readwrite("phase_time_s", &ControllerState::phase_time_s)
      .def_readwrite("velocity_desired_mps", &ControllerState::velocity_desired_mps)
      .def_readwrite("velocity_command_mps", &ControllerState::velocity_command_mps)
      .def_readwrite("last_step_length_m", &ControllerState::last_step_length_m)
      .def_readwrite("fault_flags", &ControllerState::fault_flags);

  py::class_<Observation>(m, "Observation", "What the robot measures (SI units, radians).")
      .def(py::init<>())
      .def_readwrite("time_s", &Observation::time_s)
      .def_property(
          "joint_position_rad",
          [](py::object self) { return view(self.cast<Observation&>().joint_position_rad, self); },
          [](Observation& o, const py::array_t<double, py::array::forcecast>& v) {
            assign(o.joint_position_rad, v, "joint_position_rad");
          })
      .def_property(
          "joint_velocity_radps",
          [](py::object self) {
            return view(self.cast<Observation&>().joint_velocity_radps, self);
          },
          [](Observation& o, const py::array_t<double, py::array::forcecast>& v) {
            assign(o.joint_velocity_radps, v, "joint_velocity_radps");
          })
      .def_readwrite("pelvis_pitch_rad", &Observation::pelvis_pitch_rad)
      .def_readwrite("pelvis_pitch_rate_radps", &Observation::pelvis_pitch_rate_radps)
      .def_property(
          "pelvis_accel_mps2",
          [](py::object self) { return view(self.cast<Observation&>().pelvis_accel_mps2, self); },
          [](Observation& o, const py::array_t<double, py::array::forcecast>& v) {
            assign(o.pelvis_accel_mps2, v, "pelvis_accel_mps2");
          })
      .def_readwrite("boom_forward_speed_mps", &Observation::boom_forward_speed_mps)
      .def_readwrite("contact_right", &Observation::contact_right)
      .def_readwrite("contact_left", &Observation::contact_left)
      .def_readwrite("bus_voltage_V", &Observation::bus_voltage_V)
      .def_readwrite("link_ok", &Observation::link_ok);

  py::class_<JointCommand>(m, "JointCommand",
                           "Per-joint set-point for the servos (joint order: right_hip, "
                           "right_knee, left_hip, left_knee).")
      .def(py::init<>())
      .def_readwrite("mode", &JointCommand::mode)
#define STRIDE_ARRAY_FIELD(field)                                                           \
  .def_property(                                                                            \
      #field, [](py::object self) { return view(self.cast<JointCommand&>().field, self); }, \
      [](JointCommand& c, const py::array_t<double, py::array::forcecast>& v) {             \
        assign(c.field, v, #field);                                                         \
      })
          STRIDE_ARRAY_FIELD(q_des_rad) STRIDE_ARRAY_FIELD(qd_des_radps)
              STRIDE_ARRAY_FIELD(kp_Nm_per_rad) STRIDE_ARRAY_FIELD(kd_Nms_per_rad)
                  STRIDE_ARRAY_FIELD(tau_ff_Nm);
#undef STRIDE_ARRAY_FIELD

  m.attr("JOINT_NAMES") = names_of(kJointNames);

  py::class_<runtime::Scenario>(m, "Scenario", "A resolved scenario (what config.yaml shows).")
      .def_readonly("name", &runtime::Scenario::name)
      .def_readonly("description", &runtime::Scenario::description)
      .def_readonly("duration_s", &runtime::Scenario::duration_s)
      .def_readonly("seed", &runtime::Scenario::seed)
      .def_readonly("controller_type", &runtime::Scenario::controller_type)
      .def_readonly("control_rate_hz", &runtime::Scenario::control_rate_hz)
      .def_property_readonly("config_yaml",
                             [](const runtime::Scenario& s) { return s.config.to_yaml(); })
      .def("__repr__", [](const runtime::Scenario& s) {
        return "<stride.Scenario " + s.name + " seed " + std::to_string(s.seed) + ">";
      });

  m.def(
      "_load_scenario",
      [](const std::string& arg, const std::vector<std::pair<std::string, std::string>>& sets) {
        return runtime::load_scenario(runtime::resolve_scenario(arg), overrides_of(sets));
      },
      py::arg("scenario"), py::arg("overrides"));
  m.def(
      "_scenario_from_yaml",
      [](const std::string& yaml, const std::string& source) {
        return runtime::scenario_from_config(config::Config::from_string(yaml, source));
      },
      py::arg("yaml"), py::arg("source"));
  m.def(
      "_run",
      [](const runtime::Scenario& s, const std::string& out) {
        runtime::RunOutput r;
        {
          py::gil_scoped_release release;
          r = builtin::run_simulation(s, out.empty() ? fs::path() : fs::path(out));
        }
        return runtime::summary_json(s, r.summary);
      },
      py::arg("scenario"), py::arg("out"),
      "Runs the scenario as `stride sim` does; returns summary.json's text.");
  m.def("controller_types", [] { return builtin::make_registry().controller_types(); });

  py::class_<Simulation>(m, "Simulation",
                         "The simulated robot of a scenario: read() an Observation, write() a "
                         "JointCommand, which advances the physics by one control period.")
      .def(py::init<const runtime::Scenario&>(), py::arg("scenario"))
      .def("read", &Simulation::read)
      .def("write", &Simulation::write, py::arg("command"))
      .def("stop", &Simulation::stop)
      .def("diagnostics", &Simulation::diagnostics,
           "Ground truth (never for a controller): a dict, or None.")
      .def("telemetry", &Simulation::telemetry)
      .def_property_readonly("control_period_s", &Simulation::control_period_s);

  py::class_<ControllerHandle>(m, "Controller",
                               "A registered C++ controller: the scenario's controller.type, or "
                               "`type`.")
      .def(py::init<const runtime::Scenario&, std::optional<std::string>>(), py::arg("scenario"),
           py::arg("type") = py::none())
      .def("reset", &ControllerHandle::reset, py::arg("first"))
      .def("update", &ControllerHandle::update, py::arg("observation"))
      .def("request_stop", &ControllerHandle::request_stop)
      .def("set_step_residual", &ControllerHandle::set_step_residual, py::arg("step_length_m"),
           py::arg("step_time_s") = 0.0,
           "H-LIP only: held from now on (control::StepResidual); zero is the paper's controller.")
      .def("state", &ControllerHandle::state)
      .def("telemetry", &ControllerHandle::telemetry)
      .def("safe_command", &ControllerHandle::safe_command)
      .def_property("velocity_desired_mps", &ControllerHandle::velocity_desired,
                    &ControllerHandle::set_velocity_desired);

  py::class_<learn::WalkEnvBatch>(m, "_WalkEnvBatch")
      .def(py::init([](const runtime::Scenario& s, const std::string& action, int ticks,
                       double episode_s, bool randomize, const std::string& benchmark,
                       const py::dict& extra, int count) {
             return std::make_unique<learn::WalkEnvBatch>(
                 s, env_options(action, ticks, episode_s, randomize, benchmark, extra), count);
           }),
           py::arg("scenario"), py::arg("action"), py::arg("ticks_per_step"), py::arg("episode_s"),
           py::arg("randomize"), py::arg("benchmark"), py::arg("options"), py::arg("count"))
      .def_property_readonly("size", &learn::WalkEnvBatch::size)
      .def_property_readonly("observation_size",
                             [](learn::WalkEnvBatch& b) { return b.env(0).observation_size(); })
      .def_property_readonly("action_size",
                             [](learn::WalkEnvBatch& b) { return b.env(0).action_size(); })
      .def_property_readonly(
          "observation_names",
          [](learn::WalkEnvBatch& b) { return names_of(b.env(0).observation_names()); })
      .def_property_readonly("observation_low",
                             [](learn::WalkEnvBatch& b) {
                               const auto v = b.env(0).observation_low();
                               return py::array_t<double>(v.size(), v.data());
                             })
      .def_property_readonly("observation_high",
                             [](learn::WalkEnvBatch& b) {
                               const auto v = b.env(0).observation_high();
                               return py::array_t<double>(v.size(), v.data());
                             })
      .def_property_readonly(
          "control_period_s",
          [](learn::WalkEnvBatch& b) { return 1.0 / b.env(0).scenario().control_rate_hz; })
      .def(
          "reset_all",
          [](learn::WalkEnvBatch& b, const std::vector<std::uint64_t>& seeds,
             py::array_t<double>& obs) {
            const auto no = static_cast<std::size_t>(b.env(0).observation_size());
            auto o = out_buffer(obs, seeds.size() * no, "observations");
            py::gil_scoped_release release;
            b.reset(seeds, o);
          },
          py::arg("seeds"), py::arg("obs"))
      .def(
          "reset_one",
          [](learn::WalkEnvBatch& b, int i, std::uint64_t seed, py::array_t<double>& obs,
             const std::vector<std::pair<std::string, std::string>>& sets) {
            auto& e = b.env(i);
            auto o = out_buffer(obs, static_cast<std::size_t>(e.observation_size()), "observation");
            std::vector<runtime::Override> overrides;
            for (const auto& [k, v] : sets)
              overrides.push_back({k, v, "stride.envs episode override"});
            py::gil_scoped_release release;
            e.reset(seed, o, overrides);
          },
          py::arg("index"), py::arg("seed"), py::arg("obs"),
          py::arg("overrides") = std::vector<std::pair<std::string, std::string>>{})
      .def(
          "step",
          [](learn::WalkEnvBatch& b,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& actions,
             py::array_t<double>& obs, py::array_t<double>& rewards,
             py::array_t<std::uint8_t>& terminated, py::array_t<std::uint8_t>& truncated) {
            const auto n = static_cast<std::size_t>(b.size());
            const auto na = static_cast<std::size_t>(b.env(0).action_size());
            if (static_cast<std::size_t>(actions.size()) != n * na) {
              throw py::value_error("stride.envs: actions hold " + std::to_string(actions.size()) +
                                    " values, expected " + std::to_string(n * na));
            }
            std::span<const double> a(actions.data(), n * na);
            auto o = out_buffer(obs, n * static_cast<std::size_t>(b.env(0).observation_size()),
                                "observations");
            auto r = out_buffer(rewards, n, "rewards");
            auto te = out_buffer_t(terminated, n, "terminated");
            auto tr = out_buffer_t(truncated, n, "truncated");
            py::gil_scoped_release release;
            b.step(a, o, r, te, tr);
          },
          py::arg("actions"), py::arg("obs"), py::arg("rewards"), py::arg("terminated"),
          py::arg("truncated"))
      .def("time_s", [](learn::WalkEnvBatch& b, int i) { return b.env(i).time_s(); })
      .def("draws", [](learn::WalkEnvBatch& b, int i) { return b.env(i).draws(); })
      .def("diagnostics",
           [](learn::WalkEnvBatch& b, int i) -> py::object {
             const Diagnostics* d = b.env(i).backend().diagnostics();
             return d ? py::object(diagnostics_dict(*d)) : py::none();
           })
      .def("controller_state",
           [](learn::WalkEnvBatch& b, int i) { return state_dict(b.env(i).controller().state()); })
      .def("scenario", [](learn::WalkEnvBatch& b, int i) { return b.env(i).scenario(); });

  m.def("_read_log", &read_log, py::arg("path"), py::arg("topics"));

  m.attr("POLICY_OBSERVATION_NAMES") = names_of(policy::kObservationNames);
  py::class_<policy::Mlp>(m, "MlpPolicy",
                          "A policy file evaluated by the C++ evaluator hlip_policy runs.")
      .def(py::init([](const std::string& path) { return policy::load_mlp(path); }),
           py::arg("path"))
      .def_property_readonly("input_size", &policy::Mlp::input_size)
      .def_property_readonly("output_size", &policy::Mlp::output_size)
      .def(
          "act",
          [](policy::Mlp& mlp,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& obs) {
            const auto ni = static_cast<py::ssize_t>(mlp.input_size());
            const auto no = static_cast<py::ssize_t>(mlp.output_size());
            if (obs.ndim() < 1 || obs.shape(obs.ndim() - 1) != ni) {
              throw py::value_error("MlpPolicy.act: observations of " + std::to_string(ni) +
                                    " values expected");
            }
            const py::ssize_t rows = obs.size() / ni;
            py::array_t<double> out(obs.ndim() == 1 ? std::vector<py::ssize_t>{no}
                                                    : std::vector<py::ssize_t>{rows, no});
            for (py::ssize_t r = 0; r < rows; ++r) {
              mlp.evaluate({obs.data() + r * ni, static_cast<std::size_t>(ni)},
                           {out.mutable_data() + r * no, static_cast<std::size_t>(no)});
            }
            return out;
          },
          py::arg("observation"));

  py::class_<EnvRenderer>(m, "_Renderer")
      .def(py::init<>())
      .def("frame", &EnvRenderer::frame, py::arg("batch"), py::arg("index"));
}
