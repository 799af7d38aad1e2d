// `stride hw check`, `stride hw calibrate` and `stride hw <scenario> --dry-run` as a user runs
// them, against the fake Arduino on a pty (this process) with no I2C bus and no GPIO chip (as on
// any CI machine): per-device reports, exit codes, the run folder, link statistics, Ctrl-C.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../app/cli_support.hpp"
#include "fake_arduino.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using stride::testing_support::CountLines;
using stride::testing_support::FreshTestDir;
using stride::testing_support::ReadFile;
using stride::testing_support::RunStride;
using testing::FakeArduino;

/// Device overrides: the fake's pty, and a bus and chip that do not exist.
std::string Devices(const FakeArduino& fake) {
  return "--set hw.serial.device=" + fake.device() +
         " --set hw.i2c.bus=/dev/i2c-97 --set hw.gpio.chip=gpiochip97"
         " --set hw.serial.first_telemetry_timeout_s=3 --set hw.serial.ack_timeout_s=2"
         " --set hw.calibration.file=calibration.yaml"
         " --set hw.serial.link_rate_hz=1000"  // the fake's cycle is 1 kHz
         // The CI machine is shared: a stalled cycle must not end the run (real-time behaviour
         // is measured on the robot, not here).
         " --set hw.serial.telemetry_timeout_s=3";
}

TEST(HwCli, CheckReportsEveryDeviceAndFailsWhenOneIsMissing) {
  const fs::path dir = FreshTestDir("hw_cli");
  FakeArduino fake(dir / "ttyFAKE");
  const auto r = RunStride(dir, "hw check " + Devices(fake));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("found: stride firmware, protocol v1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pelvis IMU (/dev/i2c-97 0x69)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("MISSING: /dev/i2c-97: cannot open I2C bus"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("boom IMU (/dev/i2c-97 0x68)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("right foot switch (gpiochip97 line 16)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("4 of 5 devices missing"), std::string::npos) << r.out;
  EXPECT_EQ(fake.frames_received(), 0) << "check only listens";

  const auto none = RunStride(dir, "hw check --set hw.serial.device=" + (dir / "ttyNONE").string());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.out.find("MISSING: " + (dir / "ttyNONE").string() + ": cannot open: No such file"),
            std::string::npos)
      << none.out;
}

TEST(HwCli, DryRunWritesTheRunFolderAndPrintsTheLinkStatistics) {
  const fs::path dir = FreshTestDir("hw_cli");
  FakeArduino fake(dir / "ttyFAKE");
  const auto r = RunStride(dir, "hw rigid_walk --dry-run --duration 2 --out run " + Devices(fake) +
                                    " --set hw.gyro_calibration.duration_s=0");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("DRY RUN (motors never enabled)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("round trip: n "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 lost"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("stand-in: pelvis IMU absent (/dev/i2c-97"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stand-in: encoders not zeroed"), std::string::npos) << r.err;
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDisabled);
  // Cycles actually run: fewer than 2000 when the shared CI machine stalls the loop (overruns
  // re-base the schedule instead of bursting late cycles).
  const auto at = r.out.find(" cycles in ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const long cycles = std::stol(r.out.substr(r.out.rfind(' ', at - 1) + 1));
  EXPECT_GT(cycles, 400);
  EXPECT_GE(fake.commands_received(), cycles);
  for (const char* f : {"summary.json", "config.yaml", "cycles.csv", "hw.json", "rtt.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
  EXPECT_EQ(CountLines(ReadFile(dir / "run" / "cycles.csv")), cycles + 1);
  const auto hwj = nlohmann::json::parse(ReadFile(dir / "run" / "hw.json"));
  EXPECT_TRUE(hwj["dry_run"].get<bool>());
  EXPECT_EQ(hwj["link"]["lost"].get<long>(), 0);
  EXPECT_EQ(hwj["link"]["corrupt"].get<long>(), 0);
  EXPECT_GT(hwj["rtt"]["count"].get<long>(), cycles / 4);
  EXPECT_GE(hwj["stop_commands_sent"].get<long>(), 5);
  EXPECT_EQ(hwj["fault"].get<std::string>(), "");
  const auto summary = nlohmann::json::parse(ReadFile(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["scenario"], "rigid_walk");
  EXPECT_EQ(summary["outcome"], "walked") << summary["outcome_reason"];
  EXPECT_FALSE(summary["fell"].get<bool>());
  EXPECT_NE(r.out.find("rigid_walk: walked, "), std::string::npos) << r.out;
  // What the hardware does not measure is null (no current or torque sensor, no COM, feet or
  // push ground truth); power and torque are estimated from the motor model and say so.
  for (const char* key :
       {"energy_window_J", "power_mean_W", "cot", "cot_mechanical", "peak_torque_Nm",
        "com_velocity_mean_mps", "com_velocity_std_mps", "stance_slip_rms_mps"}) {
    EXPECT_TRUE(summary.contains(key) && summary[key].is_null()) << key << ": " << summary[key];
  }
  // Dry run: every command goes out disabled, so the firmware applies no voltage: nothing drawn.
  EXPECT_EQ(summary["power_mean_W_estimated"].get<double>(), 0.0) << summary.dump(2);
  EXPECT_FALSE(summary.contains("push"));
  // The logs kept up: on hardware a full log ring drops records (never delays a cycle) and the
  // summary counts them; here none was dropped.
  EXPECT_EQ(summary["log_records_dropped"].get<long>(), 0) << summary.dump();
  EXPECT_EQ(hwj["state"], "stopped");
  // The run folder's config.yaml holds the hw section: it reruns as it was.
  const auto again = RunStride(dir, "hw run/config.yaml --dry-run --duration 0.3 --out run2");
  EXPECT_EQ(again.exit_code, 0) << again.out << again.err;
}

TEST(HwCli, ArmedRunRefusesWithoutZeroAndWithMissingSensorsAndNeverArms) {
  const fs::path dir = FreshTestDir("hw_cli");
  FakeArduino fake(dir / "ttyFAKE");
  fake.set_counts(3, -250);
  const auto unzeroed = RunStride(dir, "hw rigid_walk --duration 1 " + Devices(fake));
  EXPECT_EQ(unzeroed.exit_code, 2);
  EXPECT_NE(unzeroed.err.find("encoders not zeroed since the firmware's last reset"),
            std::string::npos)
      << unzeroed.err;
  // Calibrate: the encoders are zeroed and saved; the IMUs are missing (exit 2, named).
  const auto cal = RunStride(dir, "hw calibrate " + Devices(fake));
  EXPECT_EQ(cal.exit_code, 2) << cal.out << cal.err;
  EXPECT_NE(cal.out.find("offsets 0 0 0 -250"), std::string::npos) << cal.out;
  EXPECT_NE(cal.err.find("pelvis IMU: /dev/i2c-97"), std::string::npos) << cal.err;
  EXPECT_NE(ReadFile(dir / "calibration.yaml").find("encoder_offset_counts: [0, 0, 0, -250]"),
            std::string::npos);
  EXPECT_NE(fake.status() & protocol::kStatusZeroed, 0);
  const auto missing = RunStride(dir, "hw rigid_walk --duration 1 " + Devices(fake));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("pelvis IMU: /dev/i2c-97"), std::string::npos) << missing.err;
  EXPECT_EQ(fake.arms_received(), 0) << "never armed with a sensor missing";
  // Dry-run now uses the saved zero: no encoder stand-in.
  const auto dry = RunStride(dir, "hw rigid_walk --dry-run --duration 0.3 --no-log " +
                                      Devices(fake) + " --set hw.gyro_calibration.duration_s=0");
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_EQ(dry.err.find("stand-in: encoders"), std::string::npos) << dry.err;
}

TEST(HwCli, CtrlCSendsStopCommandsAndExitsCleanly) {
  const fs::path dir = FreshTestDir("hw_cli");
  FakeArduino fake(dir / "ttyFAKE");
  // SIGINT half a second after the loop has started (it prints "Ctrl-C stops" then).
  const std::string cmd = "cd '" + dir.string() + "' && ('" + STRIDE_EXE +
                          "' hw rigid_walk --dry-run --duration 30 --no-log " + Devices(fake) +
                          " --set hw.gyro_calibration.duration_s=0 > stdout.txt 2> stderr.txt &"
                          " pid=$!; for i in $(seq 200); do grep -q 'Ctrl-C stops' stdout.txt &&"
                          " break; sleep 0.05; done; sleep 0.5; kill -INT $pid; wait $pid)";
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string out = ReadFile(dir / "stdout.txt");
  EXPECT_EQ(code, 0) << out << ReadFile(dir / "stderr.txt");
  EXPECT_NE(out.find("stopped: interrupted by the operator (Ctrl-C)"), std::string::npos) << out;
  EXPECT_NE(out.find("rigid_walk: interrupted (Ctrl-C or SIGTERM, at t = "), std::string::npos)
      << out;
  EXPECT_NE(out.find("10 stop commands sent"), std::string::npos) << out;
  EXPECT_LT(fake.commands_received(), 10000) << "stopped long before 30 s";
}

TEST(HwCli, BadConfigurationNamesFileAndKey) {
  const fs::path dir = FreshTestDir("hw_cli");
  const auto typo = RunStride(dir, "hw check --set hw.serial.devise=/dev/ttyACM1");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("hw.serial.devise"), std::string::npos) << typo.err;
  std::string hw = ReadFile(fs::path(STRIDE_CONFIG_DIR) / "hw" / "default.yaml");
  hw.replace(hw.find("  baud: 1000000"), 15, "  baud: 1000000\n  buad: 9600");
  std::ofstream(dir / "mine.yaml") << hw;
  const auto bad = RunStride(dir, "hw check --hw mine.yaml");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("mine.yaml"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("hw.serial.buad"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace stride::hw
