// stride node sim|controller|hardware: the two halves of a lockstep run as separate processes on
// DDS, each running the one loop (runtime::run_lockstep).
//
// The robot node (sim or hardware) owns the back-end and the run folder; its controller is a
// bus::RemoteController, which publishes each observation (reliable) and waits for the command,
// walking state and telemetry stamped with that observation's time. The controller node runs the
// scenario's controller against a bus::BusBackend. Both stop on the same cycle because both
// evaluate the same duration and fall rules on the same (bit-identical) data; a peer gone silent
// is a stop request the loop polls (motors to damping).
#include <cstdio>
#include <functional>
#include <memory>
#include <span>

#include "app/commands.hpp"
#include "app/hw_support.hpp"
#include "app/node_support.hpp"
#include "builtin/builtin.hpp"
#include "bus/bus_backend.hpp"
#include "bus/topics.hpp"
#include "config/config.hpp"
#include "hw/hardware_robot.hpp"
#include "hw/register_backend.hpp"
#include "runtime/pacer.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"
#include "sim/register_backend.hpp"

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
// The hardware node: sim truth does not exist there and the push force is the propeller node's.
constexpr std::array kHardwareTopics = {TopicId::kJointStates, TopicId::kJointTargets,
                                        TopicId::kImu, TopicId::kContacts};

// The Ctrl-C / SIGTERM flag of the DDS commands, as the loop polls it: the operator's request.
class SignalStop final : public StopSource {
 public:
  bool stop_requested() const noexcept override { return app::stop_requested().load(); }
  StopKind stop_kind() const noexcept override { return StopKind::kOperator; }
  std::string_view stop_reason() const noexcept override { return "Ctrl-C or SIGTERM"; }
};

struct ServeResult {
  bool matched = true;
  bool link_lost = false, cancelled = false;
  runtime::RunOutput out;
  PacerStats pacing;  // the real-time pacer's counts (zero when the run was not paced)
};

// What differs between the sim and the hardware node.
struct RobotNode {
  const char* node;         // "sim" / "hardware", for messages
  const char* participant;  // DDS participant name
  std::span<const TopicId> topics;
  bool real_time;            // pace to the wall clock (the sim node's --real-time; hardware always)
  bool drop_logs_when_full;  // hardware: logging never delays a cycle
};

// The robot node: the loop with a remote controller. It owns the run folder (the same one
// `stride sim` writes); `on_matched` runs once the controller node is there (e.g. the hardware
// handshake), before the first cycle.
ServeResult serve(Backend& backend, const JointCommand& safe, const runtime::Scenario& scenario,
                  const registry::Registry& registry, const NodeArgs& a, const bus::BusConfig& bc,
                  const fs::path& out_dir, const RobotNode& node,
                  const std::function<void()>& on_matched,
                  std::unique_ptr<runtime::RunFolder>& folder) {
  ServeResult res;
  // The controller node's controller, built only to learn its telemetry names; never run here.
  const std::unique_ptr<Controller> shape = builtin::make_controller(registry, scenario);
  bus::Participant participant(bc, node.participant);
  bus::RemoteController remote(participant, shape->telemetry_names(), bc.discovery_timeout_s,
                               bc.command_timeout_s, safe, &stop_requested());
  bus::BusPublisher standard(participant, node.topics);
  std::fprintf(stderr, "stride node %s: %s on domain %d (%s), waiting for a controller\n",
               node.node, scenario.name.c_str(), bc.domain_id,
               std::string(name(bc.transport)).c_str());
  if (remote.connect(bc.discovery_timeout_s) != bus::BusWait::kOk) {
    backend.stop();
    res.matched = false;
    res.cancelled = remote.status() == bus::BusWait::kCancelled;
    if (!res.cancelled) {
      std::fprintf(stderr,
                   "stride node %s: no controller matched within %.1f s (bus.discovery_timeout_s; "
                   "start `stride node controller %s` on domain %d)\n",
                   node.node, bc.discovery_timeout_s, a.scenario.c_str(), bc.domain_id);
    }
    return res;
  }
  if (on_matched) on_matched();
  if (!out_dir.empty()) {
    folder = std::make_unique<runtime::RunFolder>(
        out_dir, scenario, runtime::RunFolderOptions{true, node.drop_logs_when_full});
  }
  // Lockstep runs as fast as the two processes allow; --real-time holds each cycle until its
  // time on the wall clock (for people and tools watching the topics live). After a stall longer
  // than 20 ms the schedule moves instead of the cycles catching up in a burst.
  runtime::RealTimePacer pacer({1.0, node.drop_logs_when_full ? 0.0 : 0.02});
  const SignalStop signals;
  const StopSource* stops[] = {&remote, &signals};
  CycleSink* sinks[] = {&standard};
  runtime::RunOptions run;
  run.folder = folder.get();
  run.pacer = node.real_time ? &pacer : nullptr;
  run.stop_sources = stops;
  run.sinks = sinks;
  res.out = runtime::run(scenario, backend, remote, run);
  if (node.real_time) res.pacing = {pacer.cycles(), pacer.overruns(), pacer.max_wake_latency_s()};
  res.link_lost = remote.status() == bus::BusWait::kTimeout;
  res.cancelled = !res.link_lost && res.out.loop.end == runtime::LoopEnd::kStopRequested;
  if (res.link_lost)
    std::fprintf(stderr, "stride node %s: %s\n", node.node, remote.message().c_str());
  // The last observation tells the controller node the run is over.
  if (res.out.loop.end != runtime::LoopEnd::kStopRequested) remote.finish(res.out.loop.last, 1.0);
  return res;
}

void print_result(const char* node, const runtime::Scenario& scenario, const ServeResult& r,
                  const fs::path& out_dir) {
  const runtime::Summary& s = r.out.summary;
  const std::string label = scenario.name + " (node " + node + ")";
  std::printf("%s, RTF %.1fx%s%s\n", runtime::result_line(label, s).c_str(), s.real_time_factor,
              out_dir.empty() ? "" : " -> ", out_dir.string().c_str());
}

JointCommand damping(double kd) {
  JointCommand c;
  c.mode = JointMode::kDamping;
  c.kd_Nms_per_rad.fill(kd);
  return c;
}

fs::path node_out_dir(const NodeArgs& a, const std::string& default_name) {
  if (!a.log) return {};
  return a.out_dir.empty() ? fs::path("runs") / default_name : fs::path(a.out_dir);
}

int run_sim_node(const NodeArgs& a) {
  const runtime::Scenario scenario =
      runtime::load_scenario(runtime::resolve_scenario(a.scenario), a.sets);
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, scenario);
  const bus::BusConfig bc = node_bus_config(a);
  const fs::path out_dir = node_out_dir(a, scenario.name);
  const std::unique_ptr<sim::MujocoBackend> backend =
      sim::make_mujoco_backend(builtin::backend_context(scenario));
  std::unique_ptr<runtime::RunFolder> folder;
  const ServeResult r =
      serve(*backend, damping(backend->safe_damping_kd()), scenario, registry, a, bc, out_dir,
            {"sim", "stride_sim", kSimTopics, a.real_time, false}, {}, folder);
  if (!r.matched) return r.cancelled ? 0 : kExitLinkLost;
  if (folder) folder->finish(r.out.summary);
  print_result("sim", scenario, r, out_dir);
  if (r.link_lost) return kExitLinkLost;
  const runtime::Outcome outcome = r.out.summary.outcome;
  return outcome == runtime::Outcome::kWalked || outcome == runtime::Outcome::kInterrupted ? 0 : 1;
}

int run_hardware_node(const NodeArgs& a, const std::string& hw_file, bool dry_run) {
  const runtime::Scenario scenario =
      runtime::scenario_from_config(load_hw_run_config(a.scenario, hw_file, a.sets));
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, scenario);
  const registry::BackendContext context = builtin::backend_context(scenario, dry_run);
  const hw::HwParams hwp = hw::hw_params_of(context);
  const bus::BusConfig bc = node_bus_config(a);
  const fs::path out_dir = node_out_dir(a, scenario.name + "_hw");
  for (const auto& w : hw::apply_realtime(hwp.realtime)) {
    std::fprintf(stderr, "stride node hardware: warning: %s\n", w.c_str());
  }
  const std::unique_ptr<hw::HardwareRobot> robot = hw::make_hardware_robot(context);
  // The handshake waits for the controller; arming waits for its first command (the robot's
  // first write()): an armed firmware without commands would trip its 50 ms watchdog.
  const auto start = [&] {
    robot->start();
    for (const auto& n : robot->notes())
      std::fprintf(stderr, "stride node hardware: %s\n", n.c_str());
    std::fprintf(stderr, "stride node hardware: %s on %s, %.0f Hz; Ctrl-C stops\n",
                 dry_run ? "DRY RUN (motors never enabled)"
                         : "READY (arms at the controller's first command)",
                 hwp.serial.device.c_str(), scenario.control_rate_hz);
  };
  std::unique_ptr<runtime::RunFolder> folder;
  ServeResult r =
      serve(*robot, damping(hwp.stop_damping_kd_Nms_per_rad), scenario, registry, a, bc, out_dir,
            {"hardware", "stride_hardware", kHardwareTopics, true, true}, start, folder);
  robot->stop();
  if (!r.matched) return r.cancelled ? 0 : kExitLinkLost;
  runtime::attribute_backend_fault(r.out.summary, r.out.loop, robot->fault());
  if (folder) {
    folder->write_file("hw.json", hw_run_json(*robot, r.pacing, dry_run, r.cancelled));
    folder->write_file("rtt.csv", robot->link_stats().rtt.csv());
    folder->finish(r.out.summary);
  }
  print_result("hardware", scenario, r, out_dir);
  const hw::LinkStats s = robot->link_stats();
  std::printf("link: %s\n", s.summary().c_str());
  std::printf("round trip: %s\n", s.rtt.summary().c_str());
  std::printf("stop: %ld stop commands sent%s\n", robot->stop_commands_sent(),
              dry_run              ? " (mode disabled)"
              : robot->was_armed() ? " (damping), then disarmed"
                                   : " (damping); the firmware was never armed (it arms at the "
                                     "controller's first command)");
  if (!robot->fault().empty()) std::printf("FAULT: %s\n", robot->fault().c_str());
  if (r.link_lost) return kExitLinkLost;
  const runtime::Outcome outcome = r.out.summary.outcome;
  return outcome == runtime::Outcome::kWalked || outcome == runtime::Outcome::kInterrupted ? 0 : 1;
}

int run_controller_node(const NodeArgs& a) {
  const runtime::Scenario scenario =
      runtime::load_scenario(runtime::resolve_scenario(a.scenario), a.sets);
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, scenario);
  const bus::BusConfig bc = node_bus_config(a);
  const std::unique_ptr<Controller> controller = builtin::make_controller(registry, scenario);
  bus::Participant participant(bc, "stride_controller");
  bus::BusBackend backend(participant, controller->safe_command(), &stop_requested());
  constexpr std::array kTopics = {TopicId::kWalkingState, TopicId::kControllerTelemetry};
  bus::BusPublisher answers(participant, kTopics);
  std::fprintf(stderr, "stride node controller: %s on domain %d (%s), waiting for a robot\n",
               scenario.name.c_str(), bc.domain_id, std::string(name(bc.transport)).c_str());
  std::vector<bus::Writer*> extra = {&answers.writers()[0].writer()};
  if (!controller->telemetry_names().empty()) extra.push_back(&answers.writers()[1].writer());
  if (backend.connect(extra) == bus::BusWait::kOk) {
    const StopSource* stops[] = {&backend};
    CycleSink* sinks[] = {&answers};
    // The robot node keeps the run folder; the metrics here give this end's outcome.
    runtime::RunOptions run;
    run.stop_sources = stops;
    run.sinks = sinks;
    const runtime::RunOutput r = runtime::run(scenario, backend, *controller, run);
    for (bus::Writer* w : extra) w->wait_for_acknowledgments(1.0);
    if (backend.status() == bus::BusWait::kOk) {
      const std::string_view outcome = runtime::headline(r.summary.outcome);
      std::printf("%s (node controller): %.*s%s, %ld cycles, %d steps\n", scenario.name.c_str(),
                  static_cast<int>(outcome.size()), outcome.data(),
                  runtime::outcome_note(r.summary).c_str(), r.loop.cycles,
                  controller->state().steps);
      return r.summary.outcome == runtime::Outcome::kWalked ? 0 : 1;
    }
  }
  if (backend.status() == bus::BusWait::kCancelled) {
    std::printf("%s (node controller): stopped after %ld observations\n", scenario.name.c_str(),
                backend.observations());
    return 0;
  }
  std::fprintf(stderr, "stride node controller: %s; sent damping\n", backend.message().c_str());
  return kExitLinkLost;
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
