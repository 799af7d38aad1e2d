// `stride node propellers` against the real propeller firmware ELF in simavr (stride_simavr_host,
// UART0 on a pty at 250 kbaud, real time): a force requested on /stride/propeller_command arrives
// as the DShot throttle the rig description's thrust curve gives (firmware telemetry) and comes
// back as the applied force on /stride/push_force; Ctrl-C leaves the firmware disarmed at throttle
// 0. Runs inside tests/bus/isolated.sh (own network namespace, private /dev/shm).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include "../app/cli_support.hpp"
#include "bus/bus_config.hpp"
#include "bus/participant.hpp"
#include "bus/topics.hpp"
#include "fake_arduino.hpp"
#include "hw/propeller_client.hpp"
#include "log/mcap_reader.hpp"
#include "msg/ros_messages.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using stride::testing_support::FreshTestDir;
using stride::testing_support::ReadFile;

pid_t Spawn(const fs::path& dir, const std::vector<std::string>& argv, const char* out,
            const char* err) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    if (std::freopen(out, "w", stdout) == nullptr || std::freopen(err, "w", stderr) == nullptr) {
      _exit(126);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

bool WaitFor(const fs::path& file, const std::string& text, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (ReadFile(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Upstream's linear curve of config/rig/default.yaml, written out independently of both the
// firmware's and the sim's interpolation: throttle 48..2047 -> 0..1271.51 gf, rounded up.
int ExpectedThrottle(double thrust_N) {
  const double max_N = 1271.51e-3 * 9.80665;
  return static_cast<int>(std::ceil(48.0 + (2047.0 - 48.0) * thrust_N / max_N - 1e-6));
}

TEST(HwPropellerNode, RequestedForceBecomesThrottleAndCtrlCDisarms) {
  const fs::path dir = FreshTestDir("hw_propeller_node");
  const fs::path tty = dir / "ttyUNO";
  const pid_t avr = Spawn(dir,
                          {STRIDE_SIMAVR_HOST, STRIDE_DIST_ELF, "--mcu", "atmega328p", "--baud",
                           "250000", "--realtime", "--link", tty.string()},
                          "avr.out", "avr.err");
  ASSERT_TRUE(WaitFor(dir / "avr.out", "ready", 10.0)) << ReadFile(dir / "avr.err");
  const pid_t node = Spawn(
      dir,
      {STRIDE_EXE, "node", "propellers", "--set", "hw.propellers.device=" + tty.string(), "--set",
       "hw.propellers.first_telemetry_timeout_s=5", "--set", "hw.propellers.ack_timeout_s=1",
       // simavr keeps real time only roughly on a shared CI machine
       "--set", "hw.propellers.telemetry_timeout_s=1", "--set",
       "hw.propellers.request_timeout_s=0.2", "--out", "log"},
      "node.out", "node.err");
  const bool armed = WaitFor(dir / "node.err", "ARMED on", 10.0);

  bus::Participant p(bus::load_bus_config(bus::default_bus_config_path(), {}), "test_requester");
  bus::Writer& req =
      p.writer("/stride/propeller_command", "geometry_msgs::msg::dds_::WrenchStamped_",
               bus::Qos::kReliable, msg::kMaxMessageBytes);
  bus::TopicReader applied(p, msg::TopicId::kPushForce);
  const double fx = 1.5, fz = 3.0;
  Diagnostics want{};
  want.push_force_N = {fx, fz};
  bus::CdrSample s(msg::kMaxMessageBytes);
  msg::WrenchData got;
  bool reached = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; armed && i < 800 && !reached; ++i) {  // 8 s at most
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.size = static_cast<std::uint32_t>(msg::encode_push_force(want, t, s.bytes));
    req.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    while (applied.take()) {
      if (msg::decode_wrench_stamped(applied.bytes(), got) && std::abs(got.force[0] - fx) < 0.01 &&
          std::abs(got.force[2] - fz) < 0.01) {
        reached = true;
      }
    }
  }
  // Requests stop: after request_timeout_s (0.2 s here) the rig goes back to zero thrust.
  bool zeroed = false;
  for (int i = 0; armed && i < 300 && !zeroed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    while (applied.take()) {
      if (msg::decode_wrench_stamped(applied.bytes(), got) && got.force[0] == 0.0 &&
          got.force[2] == 0.0) {
        zeroed = true;
      }
    }
  }
  const double zeroed_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(zeroed) << "thrust stayed on without requests";
  // Request again for a little while (steady state), then Ctrl-C.
  for (int i = 0; i < 40; ++i) {
    s.size = static_cast<std::uint32_t>(msg::encode_push_force(want, zeroed_after_s, s.bytes));
    req.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(node, SIGINT);
  const int code = Wait(node);
  const std::string out = ReadFile(dir / "node.out"), err = ReadFile(dir / "node.err");
  EXPECT_TRUE(armed) << err;
  EXPECT_TRUE(reached) << "last applied force " << got.force[0] << " " << got.force[2] << "\n"
                       << out << err;
  EXPECT_EQ(code, 0) << out << err;
  char line[96];
  std::snprintf(line, sizeof line, "last telemetry: throttle %d %d, thrust 1.500 3.000 N",
                ExpectedThrottle(fx), ExpectedThrottle(fz));
  EXPECT_NE(out.find(line), std::string::npos) << "want: " << line << "\n" << out;
  EXPECT_NE(out.find("after stop: throttle 0 0, status configured"), std::string::npos) << out;

  // --out log: every request as received and every applied force as published, log time =
  // header.stamp; the counts are the node's own.
  long requests = -1, applied_msgs = -1;
  if (const auto at = out.find("propellers: stopped; "); at != std::string::npos) {
    std::sscanf(out.c_str() + at, "propellers: stopped; %ld requests, %ld applied-force", &requests,
                &applied_msgs);
  }
  std::map<std::string, long> count;
  long bad = 0, pushed = 0;
  const log::McapScan scan = log::scan_mcap(
      (dir / "log" / "log.mcap").string(),
      [&](const log::McapChannelInfo& ch, const log::McapMessageView& m) {
        ++count[ch.topic];
        msg::WrenchData w;
        if (!msg::decode_wrench_stamped(m.data, w) ||
            m.log_time_ns !=
                static_cast<std::uint64_t>(std::llround(msg::to_seconds(w.header.stamp) * 1e9))) {
          ++bad;
        } else if (ch.topic == "/stride/propeller_command" &&
                   (w.force[0] != fx || w.force[1] != 0.0 || w.force[2] != fz)) {
          ++bad;
        } else if (ch.topic == "/stride/push_force" && std::abs(w.force[0] - fx) < 0.01 &&
                   std::abs(w.force[2] - fz) < 0.01) {
          ++pushed;
        }
      });
  EXPECT_TRUE(scan.complete);
  EXPECT_TRUE(scan.problems.empty());
  EXPECT_EQ(scan.channels.size(), 2u);
  EXPECT_GT(requests, 40);
  EXPECT_EQ(count["/stride/propeller_command"], requests) << out;
  EXPECT_EQ(count["/stride/push_force"], applied_msgs) << out;
  EXPECT_EQ(bad, 0);
  EXPECT_GT(pushed, 0) << "the applied force reached the request in the log too";

  // The firmware itself, read after the node exited: disarmed, both ESCs at DShot 0.
  {
    SerialPort port;
    PropellerClient client(port);
    port.open({tty.string(), 250000, true});
    ASSERT_TRUE(client.wait_telemetry(2000000));
    ASSERT_TRUE(client.wait_telemetry(2000000));
    EXPECT_EQ(client.telemetry().throttle[0], 0);
    EXPECT_EQ(client.telemetry().throttle[1], 0);
    EXPECT_EQ(client.telemetry().status & protocol::kPropArmed, 0);
  }
  kill(avr, SIGTERM);
  Wait(avr);
}

// A request the rig cannot meet (beyond the thrust curve, against a mounting) is met as far as
// it can be and said: once per propeller on stderr, naming the rig's limit as a config error
// would, and counted when the node stops.
TEST(HwPropellerNode, RequestsTheRigCannotMeetAreSaid) {
  const fs::path dir = FreshTestDir("hw_propeller_node");
  const fs::path tty = dir / "ttyUNO";
  const pid_t avr = Spawn(dir,
                          {STRIDE_SIMAVR_HOST, STRIDE_DIST_ELF, "--mcu", "atmega328p", "--baud",
                           "250000", "--realtime", "--link", tty.string()},
                          "avr.out", "avr.err");
  ASSERT_TRUE(WaitFor(dir / "avr.out", "ready", 10.0)) << ReadFile(dir / "avr.err");
  const pid_t node =
      Spawn(dir,
            {STRIDE_EXE, "node", "propellers", "--set", "hw.propellers.device=" + tty.string(),
             "--set", "hw.propellers.first_telemetry_timeout_s=5", "--set",
             "hw.propellers.ack_timeout_s=1", "--set", "hw.propellers.telemetry_timeout_s=1"},
            "node.out", "node.err");
  const bool armed = WaitFor(dir / "node.err", "ARMED on", 10.0);
  bus::Participant p(bus::load_bus_config(bus::default_bus_config_path(), {}), "test_requester");
  bus::Writer& req =
      p.writer("/stride/propeller_command", "geometry_msgs::msg::dds_::WrenchStamped_",
               bus::Qos::kReliable, msg::kMaxMessageBytes);
  Diagnostics want{};
  want.push_force_N = {40.0, -2.0};  // both propellers are mounted +1 (config/rig/default.yaml)
  bus::CdrSample s(msg::kMaxMessageBytes);
  bool said = false;
  for (int i = 0; armed && i < 500 && !said; ++i) {  // 5 s at most
    s.size = static_cast<std::uint32_t>(msg::encode_push_force(want, 0.01 * i, s.bytes));
    req.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const std::string err = ReadFile(dir / "node.err");
    said = err.find("force.x:") != std::string::npos && err.find("force.z:") != std::string::npos;
  }
  for (int i = 0; i < 20; ++i) {  // more of the same: said once only
    s.size = static_cast<std::uint32_t>(msg::encode_push_force(want, 5.0 + 0.01 * i, s.bytes));
    req.publish(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(node, SIGINT);
  const int code = Wait(node);
  const std::string out = ReadFile(dir / "node.out"), err = ReadFile(dir / "node.err");
  EXPECT_TRUE(armed) << err;
  EXPECT_EQ(code, 0) << out << err;
  const std::string x_line =
      "stride node propellers: /stride/propeller_command force.x: 40 N is beyond the horizontal "
      "propeller's thrust (12.47 N at full throttle, rig.thrust_curve); sending 12.469 N (said "
      "once per propeller)\n";
  const std::string z_line =
      "stride node propellers: /stride/propeller_command force.z: -2 N pushes against the "
      "vertical propeller's mounting (rig.vertical.direction 1 thrusts +z only); mount it the "
      "other way round (rig.vertical.direction: -1) to push -z; sending 0.000 N (said once per "
      "propeller)\n";
  EXPECT_NE(err.find(x_line), std::string::npos) << err;
  EXPECT_NE(err.find(z_line), std::string::npos) << err;
  EXPECT_EQ(err.find("force.x:"), err.rfind("force.x:")) << err;
  long requests = -1, unmet_x = -1, unmet_z = -1;
  if (const auto at = out.find("propellers: stopped; "); at != std::string::npos) {
    std::sscanf(out.c_str() + at, "propellers: stopped; %ld requests", &requests);
  }
  if (const auto at = out.find("not met: "); at != std::string::npos) {
    std::sscanf(out.c_str() + at, "not met: %ld horizontal, %ld vertical", &unmet_x, &unmet_z);
  }
  EXPECT_GT(requests, 20) << out;
  EXPECT_EQ(unmet_x, requests) << out;
  EXPECT_EQ(unmet_z, requests) << out;
  kill(avr, SIGTERM);
  Wait(avr);
}

TEST(HwPropellerNode, KilledNodeTripsTheFirmwareFailsafe) {
  const fs::path dir = FreshTestDir("hw_propeller_node");
  const fs::path tty = dir / "ttyUNO";
  const pid_t avr = Spawn(dir,
                          {STRIDE_SIMAVR_HOST, STRIDE_DIST_ELF, "--mcu", "atmega328p", "--baud",
                           "250000", "--realtime", "--link", tty.string()},
                          "avr.out", "avr.err");
  ASSERT_TRUE(WaitFor(dir / "avr.out", "ready", 10.0)) << ReadFile(dir / "avr.err");
  const pid_t node =
      Spawn(dir,
            {STRIDE_EXE, "node", "propellers", "--set", "hw.propellers.device=" + tty.string(),
             "--set", "hw.propellers.first_telemetry_timeout_s=5", "--set",
             "hw.propellers.ack_timeout_s=1", "--set", "hw.propellers.telemetry_timeout_s=1"},
            "node.out", "node.err");
  ASSERT_TRUE(WaitFor(dir / "node.err", "ARMED on", 10.0)) << ReadFile(dir / "node.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // No chance to clean up: only the firmware's failsafe (failsafe_ms) can stop the propellers.
  kill(node, SIGKILL);
  Wait(node);
  SerialPort port;
  PropellerClient client(port);
  port.open({tty.string(), 250000, true});
  const auto t0 = std::chrono::steady_clock::now();
  bool failsafe = false;
  while (!failsafe && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3)) {
    if (client.wait_telemetry(500000)) {
      failsafe = (client.telemetry().status & protocol::kPropFailsafe) != 0;
    }
  }
  EXPECT_TRUE(failsafe) << describe_propeller_status(client.telemetry().status);
  EXPECT_EQ(client.telemetry().status & protocol::kPropArmed, 0);
  EXPECT_EQ(client.telemetry().throttle[0], 0);
  EXPECT_EQ(client.telemetry().throttle[1], 0);
  kill(avr, SIGTERM);
  Wait(avr);
}

// YAML flow list of double-quoted strings, for --set launch.nodes.N.extra_args=[...].
std::string YamlList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (const auto& i : items) out += (out.size() > 1 ? ", \"" : "\"") + i + "\"";
  return out + "]";
}

// The shipped dry-run launch file (hardware --dry-run + propellers + controller) against the fake
// Arduino and the propeller firmware in simavr: the run ends after its duration, the launch then
// stops the propeller node (required hardware node), everything exits 0, nothing was armed on the
// robot and the rig ends disarmed at throttle 0.
TEST(HwLaunch, DryRunLaunchFileRunsHardwarePropellersAndController) {
  const fs::path dir = FreshTestDir("hw_launch");
  const fs::path tty = dir / "ttyUNO";
  const pid_t avr = Spawn(dir,
                          {STRIDE_SIMAVR_HOST, STRIDE_DIST_ELF, "--mcu", "atmega328p", "--baud",
                           "250000", "--realtime", "--link", tty.string()},
                          "avr.out", "avr.err");
  ASSERT_TRUE(WaitFor(dir / "avr.out", "ready", 10.0)) << ReadFile(dir / "avr.err");
  testing::FakeArduino mega(dir / "ttyFAKE");
  const std::string hw_args = YamlList({"--duration", "1.5",
                                        "--out",      "run",
                                        "--set",      "hw.serial.device=" + mega.device(),
                                        "--set",      "hw.i2c.bus=/dev/i2c-97",
                                        "--set",      "hw.gpio.chip=gpiochip97",
                                        "--set",      "hw.serial.first_telemetry_timeout_s=3",
                                        "--set",      "hw.serial.ack_timeout_s=2",
                                        "--set",      "hw.calibration.file=calibration.yaml",
                                        "--set",      "hw.serial.link_rate_hz=1000",
                                        "--set",      "hw.serial.telemetry_timeout_s=3",
                                        "--set",      "hw.gyro_calibration.duration_s=0"});
  const std::string prop_args =
      YamlList({"--set", "hw.propellers.device=" + tty.string(), "--set",
                "hw.propellers.first_telemetry_timeout_s=5", "--set",
                "hw.propellers.ack_timeout_s=1", "--set", "hw.propellers.telemetry_timeout_s=1",
                // The firmware's failsafe at its 100 ms maximum: simavr in real time shares this
                // machine, and a stalled node is not what this test is about (1 run in ~6 failed
                // at 50 ms while CI built in parallel).
                "--set", "hw.propellers.failsafe_ms=100"});
  const pid_t launch =
      Spawn(dir,
            {STRIDE_EXE, "launch", std::string(STRIDE_CONFIG_DIR) + "/launch/hardware_dry_run.yaml",
             "--set", "launch.nodes.0.extra_args=" + hw_args, "--set",
             "launch.nodes.1.extra_args=" + prop_args, "--set",
             "launch.nodes.2.extra_args=[--duration, \"1.5\"]"},
            "launch.out", "launch.err");
  const int code = Wait(launch);
  const std::string out = ReadFile(dir / "launch.out"), err = ReadFile(dir / "launch.err");
  kill(avr, SIGTERM);
  Wait(avr);
  ASSERT_EQ(code, 0) << out << err;
  EXPECT_NE(err.find("DRY RUN (motors never enabled)"), std::string::npos) << err;
  EXPECT_NE(err.find("stride node propellers: ARMED on"), std::string::npos) << err;
  EXPECT_NE(err.find("hardware finished (required): stopping all nodes"), std::string::npos) << err;
  for (const char* n : {"hardware", "propellers", "controller"}) {
    EXPECT_NE(err.find(std::string("[launch] ") + n + ": exited with 0"), std::string::npos)
        << n << "\n"
        << err;
  }
  EXPECT_NE(err.find("all nodes finished cleanly"), std::string::npos) << err;
  EXPECT_EQ(err.find("killing"), std::string::npos) << "every node stopped by itself\n" << err;
  EXPECT_NE(out.find("rigid_walk (node hardware): walked"), std::string::npos) << out;
  EXPECT_NE(out.find("rigid_walk (node controller): walked"), std::string::npos) << out;
  EXPECT_NE(out.find("after stop: throttle 0 0"), std::string::npos) << out;
  EXPECT_EQ(mega.arms_received(), 0);
  EXPECT_EQ(mega.last_mode(), protocol::kCommandDisabled);
  for (const char* f : {"summary.json", "cycles.csv", "log.mcap", "hw.json"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
}

TEST(HwPropellerNode, BadConfigurationIsNamed) {
  const fs::path dir = FreshTestDir("hw_propeller_node");
  // Each bad setting: exit 2 and its name (or the device) in the error.
  const auto expect_named = [&](const std::string& name, const std::string& set,
                                const std::string& named) {
    const std::string out = name + ".out", err = name + ".err";
    const pid_t pid =
        Spawn(dir, {STRIDE_EXE, "node", "propellers", "--set", set}, out.c_str(), err.c_str());
    EXPECT_EQ(Wait(pid), 2) << set;
    EXPECT_NE(ReadFile(dir / (name + ".err")).find(named), std::string::npos)
        << ReadFile(dir / (name + ".err"));
  };
  expect_named("typo", "hw.propellers.bad=1", "hw.propellers.bad");
  expect_named("slow", "hw.propellers.command_period_s=0.04", "hw.propellers.command_period_s");
  expect_named("none", "hw.propellers.device=/dev/ttyNONE97", "/dev/ttyNONE97");
  // The rig description (config/rig/default.yaml) is checked as a simulated run checks it.
  expect_named("direction", "rig.horizontal.direction=0.5", "rig.horizontal.direction");
  expect_named("curve", "rig.thrust_curve.1.throttle=48", "rig.thrust_curve.1.throttle");
  expect_named("moved", "sim.propellers.thrust_curve.throttle=[48, 2047]", "sim.propellers");
}

}  // namespace
}  // namespace stride::hw
