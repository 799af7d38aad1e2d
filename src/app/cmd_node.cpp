// stride node sim|controller|hardware: the two halves of a lockstep run as separate processes on
// DDS. The hardware node serves hw::HardwareRobot with the sim node's loop (serve_backend).
//
// The sim node owns physics and the run folder: it publishes each observation (reliable), waits
// for the controller's command and walking state stamped with that observation's time, logs the
// cycle exactly as the in-process loop does (runtime::run_lockstep) and steps. The controller node
// runs the unchanged loop against a BusBackend. Both stop on the same cycle because both evaluate
// the same duration and fall rules on the same (bit-identical) data.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <span>
#include <thread>

#include "app/commands.hpp"
#include "app/hw_support.hpp"
#include "app/node_support.hpp"
#include "bus/bus_backend.hpp"
#include "bus/topics.hpp"
#include "config/config.hpp"
#include "hw/hardware_robot.hpp"
#include "log/mcap_log.hpp"
#include "msg/ros_messages.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;
using msg::TopicId;

namespace {

// Exit code of a node whose peer went silent (after the motors went to damping).
constexpr int kExitLinkLost = 3;

// Standard topics the sim node publishes every cycle (the observation itself goes first, alone).
constexpr std::array kSimTopics = {TopicId::kJointStates, TopicId::kJointTargets,
                                   TopicId::kImu,         TopicId::kContacts,
                                   TopicId::kSimTruth,    TopicId::kPushForce};

enum class WaitResult { kOk, kTimeout, kCancelled };

// Takes messages until one stamped `stamp` decodes; older ones (answers to a previous cycle, e.g.
// a late damping command) are dropped.
template <typename Decode>
WaitResult wait_stamped(bus::TopicReader& r, msg::Stamp stamp, double timeout_s, Decode decode) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    while (r.take()) {
      msg::HeaderData h;
      if (decode(r.bytes(), &h) && h.stamp.sec == stamp.sec && h.stamp.nanosec == stamp.nanosec) {
        return WaitResult::kOk;
      }
    }
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (stop_requested().load()) return WaitResult::kCancelled;
    if (left <= 0.0) return WaitResult::kTimeout;
    r.reader().wait(left, &stop_requested());
  }
}

// What a robot node (sim or hardware) serves on the bus.
struct ServeSetup {
  const char* node;                       // "sim" / "hardware", for messages
  const char* participant;                // DDS participant name
  std::span<const TopicId> topics;        // standard topics published each cycle
  std::function<void()> start;            // after the controller matched (e.g. arm the robot)
  std::function<double()> first_start_s;  // disturbance start for the summary (-1: none)
};

struct ServeResult {
  bool matched = true;
  bool link_lost = false, cancelled = false;
  long cycles = 0;
  runtime::Summary summary;
};

// The robot node's loop, for any Backend: it owns the run folder, publishes each observation
// (reliable), waits for the controller's command and walking state stamped with that
// observation's time, logs the cycle exactly as the in-process loop does (runtime::run_lockstep)
// and writes the command. No answer within bus.command_timeout_s -> backend.stop().
ServeResult serve_backend(Backend& backend, const runtime::Scenario& scenario, const NodeArgs& a,
                          const bus::BusConfig& bc, const fs::path& out_dir,
                          const ServeSetup& setup) {
  ServeResult res;
  runtime::MetricsAccumulator metrics(
      scenario.robot.total_mass_kg(), scenario.robot.motor.voltage_limit_V,
      1.0 / scenario.controller.rate_hz, scenario.sim.mjcf.gravity_mps2);
  // The same run folder as `stride sim` writes (runtime::run_simulation).
  std::unique_ptr<runtime::CsvLog> csv;
  std::unique_ptr<log::McapLog> mcap;
  if (!out_dir.empty()) {
    fs::create_directories(out_dir);
    std::ofstream(out_dir / "config.yaml") << scenario.config.to_yaml();
    csv = std::make_unique<runtime::CsvLog>((out_dir / "cycles.csv").string());
    mcap = std::make_unique<log::McapLog>((out_dir / "log.mcap").string(), scenario.mcap);
  }

  bus::Participant participant(bc, setup.participant);
  bus::TopicWriter obs_writer(participant, TopicId::kObservation);
  bus::TopicReader cmd_reader(participant, TopicId::kJointCommand);
  bus::TopicReader state_reader(participant, TopicId::kWalkingState);
  bus::BusCycleLog standard(participant, setup.topics);
  std::fprintf(stderr, "stride node %s: %s on domain %d (%s), waiting for a controller\n",
               setup.node, scenario.name.c_str(), bc.domain_id,
               std::string(name(bc.transport)).c_str());
  const double dt = bc.discovery_timeout_s;
  const std::atomic<bool>* stop = &stop_requested();
  if (!obs_writer.writer().wait_for_match(dt, 1, stop) ||
      !cmd_reader.reader().wait_for_match(dt, 1, stop) ||
      !state_reader.reader().wait_for_match(dt, 1, stop)) {
    backend.stop();
    res.matched = false;
    res.cancelled = stop->load();
    if (!res.cancelled) {
      std::fprintf(stderr,
                   "stride node %s: no controller matched within %.1f s (bus.discovery_timeout_s; "
                   "start `stride node controller %s` on domain %d)\n",
                   setup.node, dt, a.scenario.c_str(), bc.domain_id);
    }
    return res;
  }
  if (setup.start) setup.start();

  const auto t0 = std::chrono::steady_clock::now();
  // --real-time: cycle k is due at pace_origin + t_k. After a stall longer than kMaxLag the
  // origin moves instead of the cycles catching up at full speed, so watchers never see bursts.
  auto pace_origin = t0;
  constexpr auto kMaxLag = std::chrono::milliseconds(20);
  long cycles = 0;
  double fell_at_s = -1.0;
  JointCommand cmd;
  ControllerState st;
  // As runtime::run_lockstep: any exception puts the motors into their safe state first.
  try {
    Observation obs = backend.read();
    obs_writer.publish(obs, cmd, st, nullptr);
    while (obs.time_s < scenario.duration_s - 1e-9) {
      const msg::Stamp stamp = msg::to_stamp(obs.time_s);
      const double timeout = cycles == 0 ? dt : bc.command_timeout_s;
      WaitResult w = wait_stamped(cmd_reader, stamp, timeout, [&](auto bytes, auto* h) {
        return msg::decode_joint_command(bytes, cmd, h);
      });
      if (w == WaitResult::kOk) {
        w = wait_stamped(state_reader, stamp, timeout, [&](auto bytes, auto* h) {
          return msg::decode_walking_state(bytes, st, h);
        });
      }
      if (w != WaitResult::kOk) {
        backend.stop();
        res.cancelled = w == WaitResult::kCancelled;
        res.link_lost = !res.cancelled;
        if (res.link_lost) {
          std::fprintf(stderr,
                       "stride node %s: no %sjoint command and walking state for t = %.4f s "
                       "within %.2f s (%s): motors to damping, run ends\n",
                       setup.node, cycles == 0 ? "first " : "", obs.time_s, timeout,
                       cycles == 0 ? "bus.discovery_timeout_s" : "bus.command_timeout_s");
        }
        break;
      }
      const Diagnostics* diag = backend.diagnostics();
      metrics.add(obs, st, diag);
      if (csv) csv->write(obs, cmd, st, diag);
      if (mcap) mcap->write(obs, cmd, st, diag);
      standard.write(obs, cmd, st, diag);
      backend.write(cmd);
      ++cycles;
      if (st.walk_state == WalkState::kFallen && fell_at_s < 0.0) fell_at_s = obs.time_s;
      if (fell_at_s >= 0.0 && obs.time_s - fell_at_s >= runtime::LoopOptions{}.after_fall_s) break;
      obs = backend.read();
      // Lockstep runs as fast as the two processes allow; --real-time holds each observation until
      // its time on the wall clock (for people and tools watching the topics live).
      if (a.real_time) {
        const auto due =
            pace_origin + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(obs.time_s));
        const auto now = std::chrono::steady_clock::now();
        if (now > due + kMaxLag) {
          pace_origin += now - due;  // fell behind (CPU stall): carry on from now, no burst
        } else {
          std::this_thread::sleep_until(due);
        }
      }
      obs_writer.publish(obs, cmd, st, nullptr);
    }
  } catch (...) {
    backend.stop();
    throw;
  }
  // The last observation tells the controller the run is over: make sure it arrived.
  obs_writer.writer().wait_for_acknowledgments(1.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.cycles = cycles;
  res.summary = metrics.finish(static_cast<double>(cycles) / scenario.controller.rate_hz, wall,
                               setup.first_start_s ? setup.first_start_s() : -1.0);
  if (!out_dir.empty()) {
    csv.reset();
    mcap->close();  // summary + footer
    std::ofstream(out_dir / "summary.json") << runtime::summary_json(scenario, res.summary);
    std::ofstream(out_dir / "report.md") << runtime::summary_markdown(scenario, res.summary);
  }
  return res;
}

void print_result(const char* node, const runtime::Scenario& scenario, const ServeResult& r,
                  const fs::path& out_dir) {
  const runtime::Summary& s = r.summary;
  std::printf(
      "%s (node %s): %s after %.1f s, %d steps, v = %.3f m/s (desired %.3f), RTF %.1fx%s%s\n",
      scenario.name.c_str(), node,
      r.link_lost   ? "LINK LOST"
      : r.cancelled ? "stopped"
      : s.fell      ? "FELL"
                    : "walked",
      s.duration_s, s.steps, s.mean_velocity_mps, s.velocity_desired_mps, s.real_time_factor,
      out_dir.empty() ? "" : " -> ", out_dir.string().c_str());
}

int run_sim_node(const NodeArgs& a) {
  const runtime::Scenario scenario =
      runtime::load_scenario(runtime::resolve_scenario(a.scenario), a.sets);
  const bus::BusConfig bc = node_bus_config(a);
  const fs::path out_dir =
      !a.log ? fs::path()
             : (a.out_dir.empty() ? fs::path("runs") / scenario.name : fs::path(a.out_dir));
  sim::MujocoBackend backend(scenario.robot, scenario.sim, scenario.seed);
  ServeSetup setup{"sim", "stride_sim", kSimTopics, {}, [&] {
                     return backend.disturbance_rig().active()
                                ? backend.disturbance_rig().first_start_s()
                                : -1.0;
                   }};
  const ServeResult r = serve_backend(backend, scenario, a, bc, out_dir, setup);
  if (!r.matched) return r.cancelled ? 0 : kExitLinkLost;
  print_result("sim", scenario, r, out_dir);
  if (r.link_lost) return kExitLinkLost;
  return r.summary.fell ? 1 : 0;
}

// The hardware node: hw::HardwareRobot served exactly as the sim node serves MuJoCo. Sim truth
// does not exist here and the push force belongs to the propeller node.
constexpr std::array kHardwareTopics = {TopicId::kJointStates, TopicId::kJointTargets,
                                        TopicId::kImu, TopicId::kContacts};

int run_hardware_node(const NodeArgs& a, const std::string& hw_file, bool dry_run) {
  if (a.real_time) {
    throw config::ConfigError("--real-time: the hardware node always runs on the wall clock");
  }
  config::Config cfg = load_hw_run_config(a.scenario, hw_file, a.sets);
  const hw::HwParams hwp = hw::parse_hw_params(cfg.section("hw"));
  const runtime::Scenario scenario = runtime::scenario_from_config(cfg);
  const bus::BusConfig bc = node_bus_config(a);
  const fs::path out_dir = !a.log ? fs::path()
                                  : (a.out_dir.empty() ? fs::path("runs") / (scenario.name + "_hw")
                                                       : fs::path(a.out_dir));
  for (const auto& w : hw::apply_realtime(hwp.realtime)) {
    std::fprintf(stderr, "stride node hardware: warning: %s\n", w.c_str());
  }
  hw::HardwareRobot robot(hwp, scenario.robot, {dry_run, scenario.controller.rate_hz},
                          hw::open_sensors(hwp, hw::DeviceFactory::linux_devices()));
  // The handshake waits for the controller; arming waits for its first command (the robot's
  // first write()): an armed firmware without commands would trip its 50 ms watchdog.
  ServeSetup setup{"hardware",
                   "stride_hardware",
                   kHardwareTopics,
                   [&] {
                     robot.start(hw::load_calibration(hwp.calibration_file));
                     for (const auto& n : robot.notes()) {
                       std::fprintf(stderr, "stride node hardware: %s\n", n.c_str());
                     }
                     std::fprintf(stderr, "stride node hardware: %s on %s, %.0f Hz; Ctrl-C stops\n",
                                  dry_run ? "DRY RUN (motors never enabled)"
                                          : "READY (arms at the controller's first command)",
                                  hwp.serial.device.c_str(), scenario.controller.rate_hz);
                   },
                   {}};
  ServeResult r;
  try {
    r = serve_backend(robot, scenario, a, bc, out_dir, setup);
  } catch (...) {
    robot.stop();
    throw;
  }
  robot.stop();
  if (!r.matched) return r.cancelled ? 0 : kExitLinkLost;
  if (!out_dir.empty()) {
    std::ofstream(out_dir / "hw.json") << hw_run_json(robot, dry_run, r.cancelled);
    std::ofstream(out_dir / "rtt.csv") << robot.link_stats().rtt.csv();
  }
  print_result("hardware", scenario, r, out_dir);
  const hw::LinkStats s = robot.link_stats();
  std::printf("link: %s\n", s.summary().c_str());
  std::printf("round trip: %s\n", s.rtt.summary().c_str());
  std::printf("stop: %ld stop commands sent%s\n", robot.stop_commands_sent(),
              dry_run             ? " (mode disabled)"
              : robot.was_armed() ? " (damping), then disarmed"
                                  : " (damping); the firmware was never armed (it arms at the "
                                    "controller's first command)");
  if (!robot.fault().empty()) std::printf("FAULT: %s\n", robot.fault().c_str());
  if (r.link_lost) return kExitLinkLost;
  if (!robot.fault().empty() && !r.cancelled) return 1;
  return r.summary.fell ? 1 : 0;
}

int run_controller_node(const NodeArgs& a) {
  if (!a.out_dir.empty() || a.real_time || !a.log) {
    throw config::ConfigError(
        "--out, --no-log and --real-time belong to the sim node (it writes the run folder and "
        "sets the pace)");
  }
  const runtime::Scenario scenario =
      runtime::load_scenario(runtime::resolve_scenario(a.scenario), a.sets);
  const bus::BusConfig bc = node_bus_config(a);
  const std::unique_ptr<Controller> controller_ptr = runtime::make_controller(scenario);
  Controller& controller = *controller_ptr;
  bus::Participant participant(bc, "stride_controller");
  bus::BusBackend backend(participant, scenario.controller.damping_kd_Nms_per_rad,
                          &stop_requested());
  constexpr std::array kTopics = {TopicId::kWalkingState};
  bus::BusCycleLog state_log(participant, kTopics);
  std::fprintf(stderr, "stride node controller: %s on domain %d (%s), waiting for a robot\n",
               scenario.name.c_str(), bc.domain_id, std::string(name(bc.transport)).c_str());
  std::array<bus::Writer*, 1> extra = {&state_log.writers()[0].writer()};
  try {
    backend.connect(extra);
    runtime::MetricsAccumulator unused(1.0, 1.0, 1.0, 9.81);  // the sim node keeps the metrics
    runtime::LoopOptions opt;
    opt.duration_s = scenario.duration_s;
    opt.stop_at_s = scenario.stop_at_s;
    std::array<CycleLog*, 1> logs = {&state_log};
    const runtime::LoopResult r = runtime::run_lockstep(backend, controller, opt, unused, logs);
    state_log.writers()[0].writer().wait_for_acknowledgments(1.0);
    std::printf("%s (node controller): %s, %ld cycles, %d steps\n", scenario.name.c_str(),
                r.fell ? "FELL" : "done", r.cycles, controller.state().steps);
    return r.fell ? 1 : 0;
  } catch (const bus::BusCancelled&) {
    std::printf("%s (node controller): stopped after %ld observations\n", scenario.name.c_str(),
                backend.observations());
    return 0;
  } catch (const bus::BusTimeout& e) {
    std::fprintf(stderr, "stride node controller: %s; sent damping\n", e.what());
    return kExitLinkLost;
  }
}

}  // namespace

int cmd_node(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const NodeArgs a = parse_node_args(args);
  const std::string prog = "stride node " + a.kind;
  try {
    install_stop_signals();
    if (a.kind == "propellers") return run_propellers_node(a, a.hw_file);
    if (a.kind == "hardware") return run_hardware_node(a, a.hw_file, a.dry_run);
    return a.kind == "sim" ? run_sim_node(a) : run_controller_node(a);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return 2;
  } catch (const hw::DeviceError& e) {
    std::fprintf(stderr, "%s: %s\n", prog.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), e.what());
    return 2;
  }
}

}  // namespace stride::app
