// `stride node hardware --dry-run` against the fake Arduino (this process, on a pty) driven by an
// unchanged `stride node controller` over DDS: the split hardware run of issue 4 part 2. The
// whole executable runs inside tests/bus/isolated.sh (own network namespace, private /dev/shm).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../app/cli_support.hpp"
#include "bus/bus_config.hpp"
#include "bus/participant.hpp"
#include "bus/topics.hpp"
#include "fake_arduino.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using stride::testing_support::CountLines;
using stride::testing_support::FreshTestDir;
using stride::testing_support::ReadFile;
using testing::FakeArduino;

std::string Devices(const FakeArduino& fake) {
  return "--set hw.serial.device=" + fake.device() +
         " --set hw.i2c.bus=/dev/i2c-97 --set hw.gpio.chip=gpiochip97"
         " --set hw.serial.first_telemetry_timeout_s=3 --set hw.serial.ack_timeout_s=2"
         " --set hw.calibration.file=calibration.yaml"
         " --set hw.serial.link_rate_hz=1000 --set hw.serial.telemetry_timeout_s=3"
         " --set hw.gyro_calibration.duration_s=0";
}

int RunShell(const fs::path& dir, const std::string& cmd) {
  const int status = std::system(("cd '" + dir.string() + "' && " + cmd).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(HwNode, ControllerNodeDrivesTheHardwareNodeInDryRun) {
  const fs::path dir = FreshTestDir("hw_node");
  FakeArduino fake(dir / "ttyFAKE");
  const std::string exe = std::string("'") + STRIDE_EXE + "'";
  const int code =
      RunShell(dir, "(" + exe + " node hardware rigid_walk --dry-run --duration 1.5 --out run " +
                        Devices(fake) + " > hw.out 2> hw.err & hw=$!; " + exe +
                        " node controller rigid_walk --duration 1.5 > ctl.out 2> ctl.err; c=$?;"
                        " wait $hw; h=$?; exit $((h * 16 + c)))");
  const std::string out = ReadFile(dir / "hw.out"), err = ReadFile(dir / "hw.err");
  ASSERT_EQ(code, 0) << "hardware exit " << code / 16 << ", controller exit " << code % 16 << "\n"
                     << out << err << ReadFile(dir / "ctl.out") << ReadFile(dir / "ctl.err");
  EXPECT_NE(err.find("DRY RUN (motors never enabled)"), std::string::npos) << err;
  EXPECT_NE(out.find("rigid_walk (node hardware): walked"), std::string::npos) << out;
  EXPECT_NE(out.find(" 0 lost"), std::string::npos) << out;
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDisabled);
  for (const char* f : {"summary.json", "config.yaml", "cycles.csv", "log.mcap", "hw.json"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
  // Every cycle the hardware node logged carried the controller's command to the firmware.
  const int cycles = CountLines(ReadFile(dir / "run" / "cycles.csv")) - 1;
  EXPECT_GT(cycles, 300);
  EXPECT_GE(fake.commands_received(), cycles);
  const auto hwj = nlohmann::json::parse(ReadFile(dir / "run" / "hw.json"));
  EXPECT_GE(hwj["cycles"].get<long>(), cycles);
  EXPECT_EQ(hwj["link"]["lost"].get<long>(), 0);
  EXPECT_EQ(hwj["fault"].get<std::string>(), "");
  const auto ctl = ReadFile(dir / "ctl.out");
  EXPECT_NE(ctl.find("rigid_walk (node controller): walked, " + std::to_string(cycles) + " cycles"),
            std::string::npos)
      << ctl;
  const auto summary = nlohmann::json::parse(ReadFile(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["outcome"], "walked") << summary["outcome_reason"];
  // The hardware measures no current, torque, COM or foot velocity: null, not a zero that looks
  // measured; power and COT are estimated from the motor model (voltage, joint speed).
  for (const char* key :
       {"energy_window_J", "power_mean_W", "cot", "cot_mechanical", "peak_torque_Nm",
        "com_velocity_mean_mps", "com_velocity_std_mps", "stance_slip_rms_mps"}) {
    EXPECT_TRUE(summary.contains(key) && summary[key].is_null()) << key << ": " << summary[key];
  }
  EXPECT_TRUE(summary["power_mean_W_estimated"].is_number()) << summary.dump(2);
  EXPECT_TRUE(summary["peak_torque_Nm_estimated"].is_number()) << summary.dump(2);
}

TEST(HwNode, ControllerLossStopsTheRobot) {
  const fs::path dir = FreshTestDir("hw_node");
  FakeArduino fake(dir / "ttyFAKE");
  const std::string exe = std::string("'") + STRIDE_EXE + "'";
  // The controller is killed mid-run: the hardware node sends the stop command and ends (exit 3).
  const int code = RunShell(
      dir, "(" + exe + " node hardware rigid_walk --dry-run --duration 30 --no-log " +
               Devices(fake) + " --set bus.command_timeout_s=0.3 > hw.out 2> hw.err & hw=$!; " +
               exe +
               " node controller rigid_walk --duration 30 > ctl.out 2> ctl.err & c=$!;"
               " for i in $(seq 300); do grep -q 'Ctrl-C stops' hw.err && break; sleep 0.05;"
               " done; sleep 0.5; kill -KILL $c; wait $hw)");
  const std::string out = ReadFile(dir / "hw.out"), err = ReadFile(dir / "hw.err");
  EXPECT_EQ(code, 3) << out << err;
  EXPECT_NE(err.find("(bus.command_timeout_s): motors to damping"), std::string::npos) << err;
  EXPECT_NE(out.find("rigid_walk (node hardware): FAULT after"), std::string::npos) << out;
  EXPECT_NE(out.find("(link lost: no joint command"), std::string::npos) << out;
  EXPECT_NE(out.find("stop commands sent (mode disabled)"), std::string::npos) << out;
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDisabled);
  EXPECT_LT(fake.commands_received(), 20000) << "stopped long before 30 s";
}

TEST(HwNode, ControllerThatNeverSendsEndsInASafeStop) {
  const fs::path dir = FreshTestDir("hw_node");
  FakeArduino fake(dir / "ttyFAKE");
  // A "controller" that matches every lockstep topic but never answers an observation.
  bus::Participant p(bus::load_bus_config(bus::default_bus_config_path(), {}), "silent_ctl");
  bus::TopicReader obs(p, msg::TopicId::kObservation);
  bus::TopicWriter cmd(p, msg::TopicId::kJointCommand);
  bus::TopicWriter state(p, msg::TopicId::kWalkingState);
  bus::TopicWriter telemetry(p, msg::TopicId::kControllerTelemetry);
  const std::string exe = std::string("'") + STRIDE_EXE + "'";
  const int code =
      RunShell(dir, exe + " node hardware rigid_walk --dry-run --duration 30 --no-log " +
                        Devices(fake) + " --set bus.discovery_timeout_s=1.5 > hw.out 2> hw.err");
  const std::string out = ReadFile(dir / "hw.out"), err = ReadFile(dir / "hw.err");
  EXPECT_EQ(code, 3) << out << err;
  EXPECT_NE(err.find("no first joint command, walking state and telemetry for t = 0.0000 s within "
                     "1.50 s (bus.discovery_timeout_s): motors to damping, run ends"),
            std::string::npos)
      << err;
  EXPECT_NE(out.find("rigid_walk (node hardware): FAULT after"), std::string::npos) << out;
  EXPECT_NE(out.find("(link lost: no first joint command"), std::string::npos) << out;
  EXPECT_NE(out.find("stop commands sent (mode disabled)"), std::string::npos) << out;
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_EQ(fake.status() & protocol::kStatusFaultLatched, 0);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDisabled);
}

}  // namespace
}  // namespace stride::hw
