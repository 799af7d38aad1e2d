// The whole HardwareRobot cycle against the fake Arduino over a pty (the firmware's own logic:
// arming, watchdog, telemetry echoing the last sequence number) with fake IMUs and switches.
#include "hw/hardware_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "config/config.hpp"
#include "fake_arduino.hpp"
#include "fake_devices.hpp"
#include "hw/hw_params.hpp"
#include "model/robot_description.hpp"
#include "runtime/pacer.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using testing::FakeArduino;
using testing::FakeArduinoOptions;
using testing::FakeI2cBus;
using testing::FakeIcm20948;
using testing::FakeLine;

fs::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / "stride_hw_robot_test" / info->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

HwParams DefaultParams(const std::string& device) {
  const config::Config cfg =
      config::Config::load_file(fs::path(STRIDE_CONFIG_DIR) / "hw" / "default.yaml");
  HwParams p = parse_hw_params(cfg.section(""));
  cfg.check_all_used();
  p.serial.device = device;
  p.first_telemetry_timeout_s = 3.0;  // generous: the test machine is shared
  p.ack_timeout_s = 2.0;
  // The firmware's watchdog would (rightly) fire when this shared machine stalls the test for
  // 50 ms; the watchdog test measures against whatever timeout is configured.
  p.watchdog_timeout_ms = 300;
  p.gyro_calibration_s = 0.05;
  p.link_rate_hz = 1000.0;      // the fake runs its cycle at 1 kHz
  p.telemetry_timeout_s = 0.3;  // the test machine is shared: a stalled cycle is no fault here
  return p;
}

model::RobotDescription Robot() {
  return model::load_robot_description(std::string(STRIDE_CONFIG_DIR) + "/robot/stride.yaml");
}

/// Fake sensors that the robot owns; raw pointers stay valid for the test.
struct Rig {
  FakeIcm20948* pelvis_chip = new FakeIcm20948;
  FakeIcm20948* boom_chip = new FakeIcm20948;
  FakeLine* right = nullptr;
  FakeLine* left = nullptr;
  std::unique_ptr<FakeIcm20948> own_pelvis{pelvis_chip}, own_boom{boom_chip};

  Sensors Make(const HwParams& p, bool with_imus = true, bool with_switches = true) {
    DeviceFactory f;
    f.i2c = [&, with_imus](const std::string& path) -> std::unique_ptr<I2cBus> {
      auto bus = std::make_unique<FakeI2cBus>(path);
      if (with_imus) {
        bus->attach(p.pelvis_imu.address, pelvis_chip);
        bus->attach(p.boom_imu.address, boom_chip);
      }
      return bus;
    };
    f.gpio = [&, with_switches](const GpioLineOptions& o) -> std::unique_ptr<GpioInput> {
      if (!with_switches) throw DeviceError(o.chip + " line " + std::to_string(o.line) + ": none");
      auto line = std::make_unique<FakeLine>(o.label);
      (o.label == "right foot" ? right : left) = line.get();
      return line;
    };
    return open_sensors(p, f);
  }
};

/// The loop's part of a cycle that HardwareRobot leaves to it: holding each read until its
/// control period is due (runtime::RealTimePacer, as `stride hw` paces the robot).
class Paced {
 public:
  explicit Paced(HardwareRobot& hw, double period_s = 1e-3) : hw_(hw), period_s_(period_s) {}
  Observation read() {
    if (cycles_ == 0) {
      pacer_.start();
    } else {
      pacer_.wait(period_s_ * static_cast<double>(cycles_));
    }
    ++cycles_;
    return hw_.read();
  }

 private:
  HardwareRobot& hw_;
  double period_s_;
  runtime::RealTimePacer pacer_;
  long cycles_ = 0;
};

JointCommand ActiveCommand() {
  JointCommand c;
  c.mode = JointMode::kActive;
  c.kp_Nm_per_rad.fill(10.0);
  c.kd_Nms_per_rad.fill(0.2);
  c.q_des_rad = {0.1, 0.2, -0.1, 0.3};
  return c;
}

TEST(HardwareRobot, DryRunCycleBuildsObservationsAndNeverArms) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  fake.set_counts(1, 500);
  const HwParams p = DefaultParams(fake.device());
  const auto robot = Robot();
  Rig rig;
  // Pelvis pitched 0.1 rad nose-down, boom turning at 0.1 rad/s.
  const double kG = icm20948::kStandardGravity / icm20948::kStandardGravity;
  rig.pelvis_chip->set_motion({0.0, 0.0, 0.0}, {-std::sin(0.1) * kG, 0.0, std::cos(0.1) * kG});
  HardwareRobot hw(p, robot, {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start({});
  ASSERT_NE(rig.right, nullptr);
  rig.boom_chip->set_motion({0.0, 0.0, 0.1 * 180.0 / std::numbers::pi}, {0.0, 0.0, 1.0});
  Observation obs;
  for (int k = 0; k < 400; ++k) {
    // The knee turns by 317 counts (1 rad at 1993.6 counts/rev) at 3 rad/s.
    if (k < 317) fake.set_counts(1, 500 + k + 1);
    if (k == 100) rig.right->set(true);
    obs = loop.read();
    ASSERT_TRUE(obs.link_ok) << "cycle " << k << ": " << hw.fault();
    hw.write(ActiveCommand());
  }
  EXPECT_NEAR(obs.joint_position_rad[1], 317.0 / (1993.6 / (2 * std::numbers::pi)), 1e-9)
      << "angle relative to the start pose (dry-run stand-in zero)";
  EXPECT_NEAR(obs.joint_position_rad[0], 0.0, 1e-12);
  EXPECT_NEAR(obs.pelvis_pitch_rad, 0.1, 2e-3);
  EXPECT_NEAR(obs.boom_forward_speed_mps, 0.1 * robot.boom.radius_m, 2e-3);
  EXPECT_TRUE(obs.contact_right);
  EXPECT_FALSE(obs.contact_left);
  EXPECT_GT(obs.time_s, 0.25);
  EXPECT_EQ(fake.arms_received(), 0) << "dry-run never arms";
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDisabled) << "dry-run sends mode disabled";
  EXPECT_EQ(fake.status() & protocol::kStatusArmed, 0);
  EXPECT_GE(fake.commands_received(), 380) << "frames still in flight at most";
  const LinkStats s = hw.link_stats();
  EXPECT_EQ(s.corrupt, 0) << s.summary();
  EXPECT_EQ(s.lost, 0) << s.summary();
  EXPECT_GT(s.rtt.count(), 100) << s.summary();
  bool noted = false;
  for (const auto& n : hw.notes()) noted |= n.find("stand-in: encoders") != std::string::npos;
  EXPECT_TRUE(noted);
  hw.stop();
  EXPECT_GE(hw.stop_commands_sent(), 5);
}

// A link slower than the loop (the Mega's 500 Hz against 1 kHz): the joints hold the last
// telemetry frame between two (as the simulation's link model does) and follow the frames.
TEST(HardwareRobot, AnglesHoldBetweenTelemetryFramesAndFollowThem) {
  FakeArduinoOptions fo;
  fo.telemetry_every = 4;  // the firmware's 1 kHz cycle, one telemetry frame per 4 of them
  FakeArduino fake(ScratchDir() / "ttyFAKE4", fo);
  HwParams p = DefaultParams(fake.device());
  p.link_rate_hz = 250.0;
  const auto robot = Robot();
  Rig rig;
  HardwareRobot hw(p, robot, {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start({});
  std::vector<Observation> obs;
  std::int32_t counts = 0;
  for (int k = 0; k < 300; ++k) {
    if (k % 4 == 0) fake.set_counts(0, ++counts);  // the joint turns steadily: 0.79 rad/s
    obs.push_back(loop.read());
    ASSERT_TRUE(obs.back().link_ok) << "cycle " << k << ": " << hw.fault();
    hw.write(ActiveCommand());
  }
  int changed = 0;
  for (size_t k = 100; k < obs.size(); ++k) {
    changed += obs[k].joint_position_rad[0] != obs[k - 1].joint_position_rad[0];
  }
  // A new angle with each frame (~50 of 200 cycles; a loaded machine bunches frames), none
  // between.
  EXPECT_GT(changed, 25);
  EXPECT_LT(changed, 75);
  const double rad_per_count = 2.0 * std::numbers::pi / 1993.6;
  EXPECT_NEAR(obs.back().joint_position_rad[0], counts * rad_per_count, 2.5 * rad_per_count);
  // The firmware's velocity estimate of that motion (1 count per 4 host cycles, 0.79 rad/s
  // nominally), as reported. The fake keeps its own 1 ms clock, so on a loaded machine the counts
  // per firmware period wander: the check is against the run's own mean rate, loosely.
  const double mean_radps = counts * rad_per_count / (obs.back().time_s - obs.front().time_s);
  EXPECT_GT(obs.back().joint_velocity_radps[0], 0.0);
  EXPECT_NEAR(obs.back().joint_velocity_radps[0], mean_radps, 0.3);
  hw.stop();
}

TEST(HardwareRobot, ArmedRunNeedsZeroedEncodersThenArmsAndStopsToDamping) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  fake.set_counts(0, 1000);
  const HwParams p = DefaultParams(fake.device());
  const auto robot = Robot();
  {
    Rig rig;
    HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
    Paced loop(hw);
    try {
      hw.start({});
      FAIL() << "armed without an encoder zero";
    } catch (const DeviceError& e) {
      EXPECT_NE(std::string(e.what()).find("stride hw calibrate"), std::string::npos) << e.what();
    }
    EXPECT_EQ(fake.arms_received(), 0);
  }
  Calibration cal;
  {
    SerialPort port;
    ProtocolClient client(port);
    handshake(p, robot, port, client);
    cal.encoder_offset_counts = zero_encoders(p, robot, client);
    cal.has_encoders = true;
  }
  EXPECT_EQ(cal.encoder_offset_counts[0], 1000);
  EXPECT_EQ(fake.offsets(), cal.encoder_offset_counts) << "host and firmware offsets agree";
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  EXPECT_EQ(hw.state(), HwState::kIdle);
  hw.write(ActiveCommand());  // before start(): nothing is sent
  EXPECT_EQ(fake.commands_received(), 0);
  hw.start(cal);
  EXPECT_EQ(hw.state(), HwState::kStarted);
  EXPECT_THROW(hw.start(cal), std::logic_error) << "one handshake per robot";
  EXPECT_EQ(fake.arms_received(), 0) << "arming waits for the first command";
  Observation obs;
  for (int k = 0; k < 100; ++k) {
    obs = loop.read();
    ASSERT_TRUE(obs.link_ok) << hw.fault();
    hw.write(ActiveCommand());
    if (k == 0) EXPECT_EQ(hw.state(), HwState::kArmed);
  }
  EXPECT_EQ(fake.arms_received(), 1);
  EXPECT_TRUE(hw.was_armed());
  EXPECT_NEAR(obs.joint_position_rad[0], 0.0, 1e-12);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandActive);
  EXPECT_NE(fake.status() & protocol::kStatusArmed, 0);
  const long before = fake.commands_received();
  hw.stop();
  EXPECT_GE(hw.stop_commands_sent(), 5);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(fake.commands_received() - before, 5);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDamping);
  EXPECT_EQ(fake.status() & protocol::kStatusArmed, 0) << "disarmed at the end";
  EXPECT_EQ(fake.status() & protocol::kStatusFaultLatched, 0) << "a clean stop, no watchdog";
  EXPECT_EQ(hw.state(), HwState::kStopped);
  // The loop ends every run with stop(), and a command after it is not sent: stop() twice and a
  // late write() change nothing.
  const long sent = hw.stop_commands_sent(), received = fake.commands_received();
  hw.stop();
  hw.write(ActiveCommand());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(hw.stop_commands_sent(), sent);
  EXPECT_EQ(fake.commands_received(), received);
  EXPECT_EQ(fake.arms_received(), 1) << "never re-armed";
}

/// An armed robot whose encoders the fake has zeroed (through the real client).
Calibration ZeroedCalibration(const HwParams& p, const model::RobotDescription& robot) {
  SerialPort port;
  ProtocolClient client(port);
  handshake(p, robot, port, client);
  Calibration cal;
  cal.encoder_offset_counts = zero_encoders(p, robot, client);
  cal.has_encoders = true;
  return cal;
}

TEST(HardwareRobot, FirmwareWatchdogFiresWhenCommandsStopAndTheHostSeesTheFault) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  HwParams p = DefaultParams(fake.device());
  p.telemetry_timeout_s = 0.5;
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start(cal);
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(loop.read().link_ok) << hw.fault();
    hw.write(ActiveCommand());
  }
  // The host hangs: reads, but sends nothing.
  Observation obs;
  const double hang_at = loop.read().time_s;
  while (obs.link_ok && obs.time_s < hang_at + 3.0) obs = loop.read();
  EXPECT_FALSE(obs.link_ok);
  EXPECT_NE(hw.fault().find("watchdog"), std::string::npos) << hw.fault();
  const long fired = fake.watchdog_fired_ms(), last = fake.last_command_ms();
  ASSERT_GE(fired, 0);
  EXPECT_EQ(fired - last, p.watchdog_timeout_ms) << "fired exactly at the configured timeout";
  std::printf("watchdog fired %ld ms after the last command (timeout %d ms)\n", fired - last,
              p.watchdog_timeout_ms);
}

TEST(HardwareRobot, LateFirstCommandDoesNotTripTheWatchdog) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  HwParams p = DefaultParams(fake.device());
  p.watchdog_timeout_ms = 100;
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start(cal);
  // A controller node still starting: 4 watchdog timeouts of observations without a command.
  Observation obs = loop.read();
  const double t0 = obs.time_s;
  while (obs.time_s < t0 + 4 * p.watchdog_timeout_ms * 1e-3) {
    ASSERT_TRUE(obs.link_ok) << hw.fault();
    obs = loop.read();
  }
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_EQ(fake.watchdog_fired_ms(), -1);
  for (int k = 0; k < 100; ++k) {
    hw.write(ActiveCommand());
    obs = loop.read();
    ASSERT_TRUE(obs.link_ok) << "cycle " << k << ": " << hw.fault();
  }
  EXPECT_EQ(fake.arms_received(), 1);
  EXPECT_NE(fake.status() & protocol::kStatusArmed, 0);
  EXPECT_EQ(fake.status() & protocol::kStatusFaultLatched, 0) << describe_status(fake.status());
  EXPECT_EQ(fake.watchdog_fired_ms(), -1);
  EXPECT_EQ(fake.last_mode(), protocol::kCommandActive);
  hw.stop();
  EXPECT_EQ(fake.status() & protocol::kStatusArmed, 0);
  EXPECT_EQ(hw.fault(), "");
}

TEST(HardwareRobot, ControllerThatNeverSendsEndsDisarmedWithoutAFault) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  HwParams p = DefaultParams(fake.device());
  p.watchdog_timeout_ms = 100;
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start(cal);
  Observation obs = loop.read();
  const double t0 = obs.time_s;
  while (obs.time_s < t0 + 3 * p.watchdog_timeout_ms * 1e-3) obs = loop.read();
  EXPECT_TRUE(obs.link_ok) << hw.fault();
  // The node gives up on the controller: stop() sends the stop commands to a disarmed firmware,
  // and a write() after it does not arm.
  hw.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDamping);
  hw.write(ActiveCommand());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(hw.was_armed());
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_EQ(fake.status() & protocol::kStatusArmed, 0);
  EXPECT_EQ(fake.status() & protocol::kStatusFaultLatched, 0) << describe_status(fake.status());
  EXPECT_GE(hw.stop_commands_sent(), 5);
}

TEST(HardwareRobot, InvalidFirstCommandNeverArms) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  const HwParams p = DefaultParams(fake.device());
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start(cal);
  JointCommand bad = ActiveCommand();
  bad.q_des_rad[2] = std::nan("");
  loop.read();
  hw.write(bad);
  EXPECT_FALSE(loop.read().link_ok);
  EXPECT_NE(hw.fault().find("invalid command"), std::string::npos) << hw.fault();
  hw.write(ActiveCommand());
  hw.stop();
  EXPECT_EQ(fake.arms_received(), 0);
  EXPECT_FALSE(hw.was_armed());
}

TEST(HardwareRobot, SilentFirmwareIsAFaultWithinTheTelemetryTimeout) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  HwParams p = DefaultParams(fake.device());
  p.telemetry_timeout_s = 0.05;
  const auto robot = Robot();
  Rig rig;
  HardwareRobot hw(p, robot, {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start({});
  for (int k = 0; k < 20; ++k) {
    loop.read();
    hw.write(ActiveCommand());
  }
  fake.set_silent(true);
  const double silent_at = loop.read().time_s;
  Observation obs;
  do {
    obs = loop.read();
    hw.write(ActiveCommand());
  } while (obs.link_ok && obs.time_s < silent_at + 2.0);
  EXPECT_FALSE(obs.link_ok);
  EXPECT_NE(hw.fault().find("no telemetry"), std::string::npos) << hw.fault();
  EXPECT_LT(obs.time_s - silent_at, 0.05 + 0.1) << "detected telemetry_timeout_s after the last";
}

TEST(HardwareRobot, ImplausibleEncoderAngleLatchesAFaultAndSendsStopCommands) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  const HwParams p = DefaultParams(fake.device());
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  Rig rig;
  HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start(cal);
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(loop.read().link_ok);
    hw.write(ActiveCommand());
  }
  fake.set_counts(2, 5000);  // 15.8 rad: a lost zero or a broken encoder
  Observation obs;
  for (int k = 0; k < 2000 && obs.link_ok; ++k) {
    obs = loop.read();
    hw.write(ActiveCommand());
  }
  EXPECT_FALSE(obs.link_ok);
  EXPECT_NE(hw.fault().find("left_hip angle"), std::string::npos) << hw.fault();
  for (int k = 0; k < 10; ++k) {
    loop.read();
    hw.write(ActiveCommand());  // the controller's command is replaced by the stop command
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(fake.last_mode(), protocol::kCommandDamping);
  hw.stop();
}

TEST(HardwareRobot, NanCommandIsNeverSentAndFaults) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  const HwParams p = DefaultParams(fake.device());
  Rig rig;
  HardwareRobot hw(p, Robot(), {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start({});
  loop.read();
  JointCommand bad = ActiveCommand();
  bad.tau_ff_Nm[3] = std::nan("");
  hw.write(bad);
  EXPECT_FALSE(loop.read().link_ok);
  EXPECT_NE(hw.fault().find("invalid command"), std::string::npos) << hw.fault();
  EXPECT_EQ(hw.link_stats().commands_invalid, 1);
}

TEST(HardwareRobot, MissingSensorsAreAnErrorUnlessDryRun) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  const HwParams p = DefaultParams(fake.device());
  const auto robot = Robot();
  const Calibration cal = ZeroedCalibration(p, robot);
  {
    Rig rig;
    HardwareRobot hw(p, robot, {false, 1000.0}, rig.Make(p, /*with_imus=*/false));
    Paced loop(hw);
    try {
      hw.start(cal);
      FAIL();
    } catch (const DeviceError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("pelvis IMU"), std::string::npos) << m;
      EXPECT_NE(m.find("0x69"), std::string::npos) << m;
    }
    EXPECT_EQ(fake.arms_received(), 0);
  }
  Rig rig;
  HardwareRobot hw(p, robot, {true, 1000.0}, rig.Make(p, false, false));
  Paced loop(hw);
  hw.start(cal);
  EXPECT_EQ(hw.notes().size(), 4u) << "two IMUs and two switches replaced";
  const Observation obs = loop.read();
  EXPECT_TRUE(obs.link_ok) << hw.fault();
  EXPECT_DOUBLE_EQ(obs.pelvis_pitch_rad, 0.0);
  EXPECT_FALSE(obs.contact_left);
}

TEST(HardwareRobot, SilentFirmwareAtConnectIsAClearError) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  fake.set_silent(true);
  HwParams p = DefaultParams(fake.device());
  p.first_telemetry_timeout_s = 0.3;
  Rig rig;
  HardwareRobot hw(p, Robot(), {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  try {
    hw.start({});
    FAIL();
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(fake.device() + ": no telemetry within 0.3 s"), std::string::npos) << m;
    EXPECT_NE(m.find("is the motor-controller firmware flashed"), std::string::npos) << m;
  }
}

TEST(HardwareRobot, FirmwareResetMidRunIsAFault) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  HwParams p = DefaultParams(fake.device());
  Rig rig;
  HardwareRobot hw(p, Robot(), {true, 1000.0}, rig.Make(p));
  Paced loop(hw);
  hw.start({});
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(loop.read().link_ok);
  fake.reset_mcu();
  Observation obs;
  const double reset_at = loop.read().time_s;
  while (obs.link_ok && obs.time_s < reset_at + 2.0) obs = loop.read();
  EXPECT_FALSE(obs.link_ok);
  EXPECT_NE(hw.fault().find("reset"), std::string::npos) << hw.fault();
}

}  // namespace
}  // namespace stride::hw
