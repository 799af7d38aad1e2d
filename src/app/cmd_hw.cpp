// `stride hw`: the same scenario, controller and run folder as `stride sim`, against the real
// robot (src/hw), plus `stride hw check` and `stride hw calibrate` (docs/hardware.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/hw_support.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "hw/hardware_robot.hpp"
#include "hw/hw_params.hpp"
#include "hw/register_backend.hpp"
#include "runtime/loop.hpp"
#include "runtime/pacer.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;

fs::path default_hw_file() { return config::find_config_file("hw/default.yaml"); }

namespace {

/// The resolved tree: `base` (a scenario, or just the robot) with an `hw` section from the hw
/// file unless it already has one (a run folder's config.yaml), then the --set overrides.
config::Config load_tree(const std::string& base_yaml, const fs::path& base_source,
                         const std::string& hw_arg, const std::vector<runtime::Override>& sets) {
  const fs::path hw_file = hw_arg.empty() ? default_hw_file() : fs::path(hw_arg);
  if (!fs::exists(hw_file)) throw config::ConfigError(hw_file.string() + ": no such file");
  std::string text = base_yaml + "hw:\n  include: " + fs::absolute(hw_file).string() + "\n";
  config::Config cfg = config::Config::from_string(text, base_source.string(), ".");
  for (const auto& o : sets) cfg.set(o.key, o.value, o.source);
  return cfg;
}

/// check / calibrate: the robot description (for the firmware Config) and hw.
struct DeviceSetup {
  config::Config cfg;
  model::RobotDescription robot;
  hw::HwParams hw;
};
DeviceSetup load_device_setup(const HwArgs& a) {
  const fs::path robot_file = config::find_config_file("robot/stride.yaml");
  DeviceSetup d{load_tree("robot:\n  include: " + fs::absolute(robot_file).string() + "\n",
                          "stride hw " + a.target, a.hw_file, a.sets),
                {},
                {}};
  d.hw = hw::parse_hw_params(d.cfg.section("hw"));
  d.robot = model::parse_robot_description(d.cfg.section("robot"));
  d.cfg.check_all_used();
  return d;
}

std::string fmt(const char* f, double v) {
  char b[96];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

int cmd_check(const HwArgs& a) {
  const DeviceSetup d = load_device_setup(a);
  int missing = 0;
  auto report = [&](const std::string& what, bool ok, const std::string& detail) {
    std::printf("%-44s %s: %s\n", what.c_str(), ok ? "found" : "MISSING", detail.c_str());
    if (!ok) ++missing;
  };
  {
    hw::SerialPort port;
    hw::ProtocolClient client(port);
    const std::string what = "motor controller (" + d.hw.serial.device + ")";
    try {
      hw::connect_firmware(d.hw, port, client);
      const long n0 = client.telemetry_count();
      const auto t0 = hw::monotonic_ns();
      while (hw::monotonic_ns() - t0 < 200000000LL) client.poll(10000);
      const double rate = (client.telemetry_count() - n0) / 0.2;
      const auto& t = client.telemetry();
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "stride firmware, protocol v%u, telemetry %.0f Hz, loop %u us, firmware "
                    "rejected %u frames; status: %s",
                    protocol::kProtocolVersion, rate, t.loop_time_us, t.rx_rejected,
                    hw::describe_status(t.status).c_str());
      report(what, true, buf);
    } catch (const std::exception& e) {
      report(what, false, e.what());
    }
  }
  const hw::Sensors s = hw::open_sensors(d.hw, hw::DeviceFactory::linux_devices());
  auto imu = [&](const char* label, const hw::ImuConfig& c, const hw::Icm20948* dev,
                 const std::string& err) {
    char addr[8];
    std::snprintf(addr, sizeof addr, "0x%02X", static_cast<unsigned>(c.address));
    const std::string what = std::string(label) + " (" + d.hw.i2c_bus + " " + addr + ")";
    if (dev == nullptr) {
      report(what, false, err);
      return;
    }
    hw::ImuSample smp;
    if (!const_cast<hw::Icm20948*>(dev)->read(smp)) {
      report(what, false, "initialised, but reading failed: " + dev->last_error());
      return;
    }
    const double an = std::hypot(smp.accel_mps2[0], smp.accel_mps2[1], smp.accel_mps2[2]);
    report(what, true,
           "ICM-20948 (WHO_AM_I 0xEA), |accel| " + fmt("%.2f m/s^2", an) + ", gyro " +
               fmt("%.3f", smp.gyro_radps[0]) + " " + fmt("%.3f", smp.gyro_radps[1]) + " " +
               fmt("%.3f rad/s (uncalibrated)", smp.gyro_radps[2]));
  };
  imu("pelvis IMU", d.hw.pelvis_imu, s.pelvis_imu.get(), s.pelvis_error);
  imu("boom IMU", d.hw.boom_imu, s.boom_imu.get(), s.boom_error);
  auto line = [&](const char* label, const hw::GpioLineOptions& o, hw::GpioInput* in,
                  const std::string& err) {
    const std::string what =
        std::string(label) + " (" + o.chip + " line " + std::to_string(o.line) + ")";
    if (in == nullptr) {
      report(what, false, err);
      return;
    }
    bool pressed = false;
    if (!in->read(pressed)) {
      report(what, false, "read failed: " + in->last_error());
      return;
    }
    report(what, true, pressed ? "pressed" : "released");
  };
  line("right foot switch", d.hw.right_foot, s.right_foot.get(), s.right_error);
  line("left foot switch", d.hw.left_foot, s.left_foot.get(), s.left_error);
  if (missing > 0) {
    std::printf("%d of 5 devices missing (docs/hardware.md, troubleshooting)\n", missing);
    return 2;
  }
  std::printf("all 5 devices found\n");
  return 0;
}

int cmd_calibrate(const HwArgs& a) {
  const DeviceSetup d = load_device_setup(a);
  hw::Calibration cal = hw::load_calibration(d.hw.calibration_file);
  int failed = 0;
  {
    hw::SerialPort port;
    hw::ProtocolClient client(port);
    try {
      hw::handshake(d.hw, d.robot, port, client);
      cal.encoder_offset_counts = hw::zero_encoders(d.hw, d.robot, client);
      cal.has_encoders = true;
      std::printf("encoders zeroed at the pose [%.3f, %.3f, %.3f, %.3f] rad: offsets %d %d %d %d\n",
                  d.hw.calibration_pose_rad[0], d.hw.calibration_pose_rad[1],
                  d.hw.calibration_pose_rad[2], d.hw.calibration_pose_rad[3],
                  cal.encoder_offset_counts[0], cal.encoder_offset_counts[1],
                  cal.encoder_offset_counts[2], cal.encoder_offset_counts[3]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stride hw calibrate: encoders: %s\n", e.what());
      ++failed;
    }
  }
  hw::Sensors s = hw::open_sensors(d.hw, hw::DeviceFactory::linux_devices());
  const double duration = std::max(1.0, d.hw.gyro_calibration_s);
  auto imu = [&](const char* label, hw::Icm20948* dev, const std::string& err, bool& has,
                 std::array<double, 3>& bias) {
    if (dev == nullptr) {
      std::fprintf(stderr, "stride hw calibrate: %s: %s\n", label, err.c_str());
      ++failed;
      return;
    }
    try {
      const auto c = dev->calibrate_gyro_bias(static_cast<int>(duration / 0.005), 0.005,
                                              d.hw.gyro_max_std_radps);
      bias = c.bias_radps;
      has = true;
      std::printf("%s gyro bias [%.5f, %.5f, %.5f] rad/s (std %.5f %.5f %.5f)\n", label, bias[0],
                  bias[1], bias[2], c.std_radps[0], c.std_radps[1], c.std_radps[2]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stride hw calibrate: %s: %s\n", label, e.what());
      ++failed;
    }
  };
  imu("pelvis IMU", s.pelvis_imu.get(), s.pelvis_error, cal.has_pelvis_gyro_bias,
      cal.pelvis_gyro_bias_radps);
  imu("boom IMU", s.boom_imu.get(), s.boom_error, cal.has_boom_gyro_bias, cal.boom_gyro_bias_radps);
  hw::save_calibration(d.hw.calibration_file, cal);
  std::printf("saved %s%s\n", d.hw.calibration_file.c_str(),
              failed ? " (incomplete: see the errors above)" : "");
  return failed ? 2 : 0;
}

}  // namespace

std::string hw_run_json(const hw::HardwareRobot& r, const PacerStats& pacing, bool dry_run,
                        bool interrupted) {
  const hw::LinkStats s = r.link_stats();
  nlohmann::json j;
  j["dry_run"] = dry_run;
  j["fault"] = r.fault();
  j["interrupted"] = interrupted;
  j["notes"] = r.notes();
  j["state"] = std::string(hw::name(r.state()));
  j["cycles"] = pacing.cycles;
  j["overruns"] = pacing.overruns;
  j["max_wake_latency_us"] = pacing.max_wake_latency_s * 1e6;
  j["stop_commands_sent"] = r.stop_commands_sent();
  j["imu_failed_reads"] = r.imu_failed_reads();
  nlohmann::json l;
  l["telemetry_ok"] = s.telemetry_ok;
  l["corrupt"] = s.corrupt;
  l["lost"] = s.lost;
  l["seq_jumps"] = s.seq_jumps;
  l["frames_sent"] = s.frames_sent;
  l["send_failures"] = s.send_failures;
  l["commands_invalid"] = s.commands_invalid;
  l["acknowledged"] = s.acked;
  l["firmware_rx_rejected"] = s.firmware_rx_rejected;
  l["reconnects"] = s.reconnects;
  j["link"] = l;
  nlohmann::json rtt;
  rtt["count"] = s.rtt.count();
  rtt["min_us"] = s.rtt.min_us();
  rtt["p50_us"] = s.rtt.quantile_us(0.5);
  rtt["p90_us"] = s.rtt.quantile_us(0.9);
  rtt["p99_us"] = s.rtt.quantile_us(0.99);
  rtt["p999_us"] = s.rtt.quantile_us(0.999);
  rtt["max_us"] = s.rtt.max_us();
  rtt["mean_us"] = s.rtt.mean_us();
  j["rtt"] = rtt;
  return j.dump(2) + "\n";
}

config::Config load_hw_run_config(const std::string& scenario_arg, const std::string& hw_file,
                                  const std::vector<runtime::Override>& sets) {
  const fs::path scenario_path = runtime::resolve_scenario(scenario_arg);
  // A run folder's config.yaml already has its hw section: rerun it as it was.
  const config::Config probe = config::Config::load_file(scenario_path);
  if (probe.has("hw")) {
    config::Config c = config::Config::load_file(scenario_path);
    for (const auto& o : sets) c.set(o.key, o.value, o.source);
    return c;
  }
  return load_tree("include: " + fs::absolute(scenario_path).string() + "\n", scenario_path,
                   hw_file, sets);
}

namespace {

// Ctrl-C / SIGTERM, as the loop polls it: the operator's request.
class InterruptStop final : public StopSource {
 public:
  bool stop_requested() const noexcept override { return hw::interrupt_requested(); }
  StopKind stop_kind() const noexcept override { return StopKind::kOperator; }
  std::string_view stop_reason() const noexcept override { return "Ctrl-C or SIGTERM"; }
};

int cmd_run(const HwArgs& a) {
  config::Config cfg = load_hw_run_config(a.target, a.hw_file, a.sets);
  const runtime::Scenario scenario = runtime::scenario_from_config(std::move(cfg));
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, scenario);
  const registry::BackendContext context = builtin::backend_context(scenario, a.dry_run);
  const hw::HwParams hwp = hw::hw_params_of(context);

  hw::install_interrupt_handler();
  for (const auto& w : hw::apply_realtime(hwp.realtime)) {
    std::fprintf(stderr, "stride hw: warning: %s\n", w.c_str());
  }
  const std::unique_ptr<hw::HardwareRobot> robot = hw::make_hardware_robot(context);
  robot->start();
  for (const auto& n : robot->notes()) std::fprintf(stderr, "stride hw: %s\n", n.c_str());
  std::printf("%s: %s on %s, %.0f Hz, %.1f s; Ctrl-C stops\n", scenario.name.c_str(),
              a.dry_run ? "DRY RUN (motors never enabled)" : "ARMING at the first command",
              hwp.serial.device.c_str(), scenario.control_rate_hz, scenario.duration_s);
  std::fflush(stdout);

  const std::string out_dir =
      a.out_dir.empty() ? (fs::path("runs") / (scenario.name + "_hw")).string() : a.out_dir;
  std::unique_ptr<runtime::RunFolder> folder;
  if (a.log) {
    folder = std::make_unique<runtime::RunFolder>(
        out_dir, scenario, runtime::RunFolderOptions{true, /*drop_when_full=*/true});
  }
  const std::unique_ptr<Controller> controller = builtin::make_controller(registry, scenario);
  runtime::RealTimePacer pacer;  // every late cycle re-bases the schedule (no bursts)
  const InterruptStop interrupt;
  const StopSource* stops[] = {&interrupt};
  runtime::RunOptions run;
  run.folder = folder.get();
  run.pacer = &pacer;
  run.stop_sources = stops;
  runtime::RunOutput out = runtime::run(scenario, *robot, *controller, run);
  runtime::attribute_backend_fault(out.summary, out.loop, robot->fault());
  const bool interrupted = out.summary.outcome == runtime::Outcome::kInterrupted;
  const PacerStats pacing{pacer.cycles(), pacer.overruns(), pacer.max_wake_latency_s()};
  if (folder) {
    folder->write_file("hw.json", hw_run_json(*robot, pacing, a.dry_run, interrupted));
    folder->write_file("rtt.csv", robot->link_stats().rtt.csv());
    folder->finish(out.summary);
  }
  const hw::LinkStats s = robot->link_stats();
  const std::string_view outcome = runtime::headline(out.summary.outcome);
  std::printf("%s: %.*s%s, %ld cycles in %.2f s, %ld overruns (max wake-up latency %.0f us)%s%s\n",
              scenario.name.c_str(), static_cast<int>(outcome.size()), outcome.data(),
              runtime::outcome_note(out.summary).c_str(), out.loop.cycles, out.loop.time_s,
              pacer.overruns(), pacer.max_wake_latency_s() * 1e6, a.log ? " -> " : "",
              a.log ? out_dir.c_str() : "");
  if (out.summary.log_records_dropped > 0) {
    std::printf(
        "log: %ld cycle records dropped (the writer fell behind; the summary counts them)\n",
        out.summary.log_records_dropped);
  }
  std::printf("link: %s\n", s.summary().c_str());
  std::printf("round trip: %s\n", s.rtt.summary().c_str());
  std::printf("stop: %ld stop commands sent%s\n", robot->stop_commands_sent(),
              a.dry_run            ? " (mode disabled)"
              : robot->was_armed() ? " (damping), then disarmed"
                                   : " (damping); the firmware was never armed");
  if (interrupted) std::printf("stopped: interrupted by the operator (Ctrl-C)\n");
  if (!robot->fault().empty()) {
    std::printf("%s: %s\n", interrupted ? "stopped" : "FAULT", robot->fault().c_str());
  }
  return out.summary.outcome == runtime::Outcome::kWalked || interrupted ? 0 : 1;
}

}  // namespace

int cmd_hw(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const HwArgs a = parse_hw_args(args);
  try {
    if (a.target == "check") return cmd_check(a);
    if (a.target == "calibrate") return cmd_calibrate(a);
    return cmd_run(a);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride hw: %s\n", e.what());
    return 2;
  } catch (const hw::DeviceError& e) {
    std::fprintf(stderr, "stride hw: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride hw: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
