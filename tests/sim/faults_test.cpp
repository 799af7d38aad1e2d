// Fault injection (sim/faults.hpp): each hook breaks what it should, when it should, and records
// when the stack could first have seen it; then the simulated motor controller's watchdog and the
// simulated host's latch on a bare MujocoBackend, and the host checks' values against the
// hardware's.
#include "sim/faults.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "sim/mujoco_backend.hpp"
#include "sim/sim_params.hpp"
#include "world.hpp"

namespace stride::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";
constexpr double kInf = std::numeric_limits<double>::infinity();

FaultSpec Spec(FaultType type, double start_s, double duration_s) {
  FaultSpec f;
  f.type = type;
  f.start_s = start_s;
  f.duration_s = duration_s;
  return f;
}

TEST(FaultInjector, GlitchJumpsTheCounterOnceAndTheErrorStays) {
  FaultSpec f = Spec(FaultType::kEncoderGlitch, 0.010, 0.0);
  f.joint = kRightKnee;
  f.counts = 200;
  FaultInjector inj({f}, 1);
  ASSERT_TRUE(inj.has_encoder_faults());
  for (int k = 0; k < 30; ++k) {
    const double t = k * 1e-3;
    EXPECT_EQ(inj.encoder_error(kRightKnee, t, 1000 + k), k >= 10 ? 200 : 0) << k;
    EXPECT_EQ(inj.encoder_error(kLeftKnee, t, 1000 + k), 0) << "another joint";
  }
  EXPECT_DOUBLE_EQ(inj.detectable_s(0), 0.010);
}

TEST(FaultInjector, LostCountsLagTheCounterByAboutTheFractionOfTheEdges) {
  FaultSpec f = Spec(FaultType::kEncoderLostCounts, 0.0, 1.0);
  f.joint = kLeftHip;
  f.fraction = 0.25;
  FaultInjector inj({f}, 7);
  std::int32_t counts = 0, error = 0;
  for (int k = 0; k < 1000; ++k) {  // 4 edges per sample forward
    counts += 4;
    error = inj.encoder_error(kLeftHip, k * 1e-3, counts);
  }
  // 3996 edges after the first sample, a quarter of them missed: the counter reads fewer.
  EXPECT_NEAR(-error, 0.25 * 3996, 4 * std::sqrt(3996 * 0.25 * 0.75));
  // Backwards, a missed edge leaves it behind in the other direction.
  const std::int32_t before = error;
  for (int k = 1000; k < 1100; ++k) {
    counts -= 4;
    error = inj.encoder_error(kLeftHip, k * 1e-3, counts);
  }
  EXPECT_EQ(error, before) << "outside the window nothing is missed";
  FaultInjector again({f}, 7);
  counts = 0;
  std::int32_t repeat = 0;
  for (int k = 0; k < 1000; ++k) repeat = again.encoder_error(kLeftHip, k * 1e-3, counts += 4);
  EXPECT_EQ(repeat, before) << "the same seed misses the same edges";
}

TEST(FaultInjector, ImuDropoutNanAndBiasActOnTheirImuInTheirWindow) {
  FaultSpec drop = Spec(FaultType::kImuDropout, 1.0, 0.5);
  drop.imu = ImuSite::kBoom;
  FaultSpec nan = Spec(FaultType::kImuNan, 2.0, 0.5);
  nan.imu = ImuSite::kPelvis;
  FaultSpec bias = Spec(FaultType::kImuBias, 3.0, kInf);
  bias.imu = ImuSite::kPelvis;
  bias.gyro_bias_radps = 0.1;
  bias.accel_bias_mps2 = {0.5, 0.0, -0.5};
  FaultInjector inj({drop, nan, bias}, 1);
  double gyro = 0.2;
  std::array<double, 3> accel = {0.0, 0.0, 9.81};
  EXPECT_TRUE(inj.imu_read(ImuSite::kBoom, 0.999, gyro, nullptr));
  EXPECT_FALSE(inj.imu_read(ImuSite::kBoom, 1.0, gyro, nullptr));
  EXPECT_TRUE(inj.imu_read(ImuSite::kPelvis, 1.2, gyro, &accel)) << "the other IMU";
  EXPECT_TRUE(inj.imu_read(ImuSite::kBoom, 1.5, gyro, nullptr)) << "the window is over";
  EXPECT_DOUBLE_EQ(gyro, 0.2);
  EXPECT_TRUE(inj.imu_read(ImuSite::kPelvis, 2.1, gyro, &accel));
  EXPECT_TRUE(std::isnan(gyro));
  EXPECT_TRUE(std::isnan(accel[0]) && std::isnan(accel[1]) && std::isnan(accel[2]));
  gyro = 0.2;
  accel = {0.0, 0.0, 9.81};
  EXPECT_TRUE(inj.imu_read(ImuSite::kPelvis, 100.0, gyro, &accel));
  EXPECT_DOUBLE_EQ(gyro, 0.3);
  EXPECT_DOUBLE_EQ(accel[0], 0.5);
  EXPECT_DOUBLE_EQ(accel[2], 9.31);
  EXPECT_DOUBLE_EQ(inj.detectable_s(0), 1.0);
  EXPECT_DOUBLE_EQ(inj.detectable_s(1), 2.1);
  EXPECT_DOUBLE_EQ(inj.detectable_s(2), 100.0);
}

TEST(FaultInjector, StuckSwitchIsDetectableOnlyWhereItDiffersFromTheLine) {
  FaultSpec f = Spec(FaultType::kContactStuck, 1.0, 1.0);
  f.foot = Side::kLeft;
  f.closed = true;
  FaultInjector inj({f}, 1);
  EXPECT_FALSE(inj.contact_line(Side::kLeft, 0.5, false));
  EXPECT_TRUE(inj.contact_line(Side::kLeft, 1.2, true));  // closed anyway: nothing to see
  EXPECT_TRUE(std::isnan(inj.detectable_s(0)));
  EXPECT_FALSE(inj.contact_line(Side::kRight, 1.3, false)) << "the other foot";
  EXPECT_TRUE(inj.contact_line(Side::kLeft, 1.4, false));
  EXPECT_DOUBLE_EQ(inj.detectable_s(0), 1.4);
  EXPECT_FALSE(inj.contact_line(Side::kLeft, 2.0, false)) << "released at start + duration";
}

TEST(FaultInjector, BouncePulsesAreShortAndAsFrequentAsAsked) {
  FaultSpec f = Spec(FaultType::kContactBounce, 0.0, 20.0);
  f.foot = Side::kRight;
  f.rate_hz = 50.0;
  f.pulse_s = 0.002;
  FaultInjector inj({f}, 3);
  int pulses = 0, longest = 0, run = 0, inverted_samples = 0;
  constexpr int kSamples = 200000;  // 20 s at 10 kHz, to see every pulse
  for (int k = 0; k < kSamples; ++k) {
    const bool inverted = inj.contact_line(Side::kRight, k * 1e-4, true) == false;
    if (inverted && run == 0) ++pulses;
    run = inverted ? run + 1 : 0;
    inverted_samples += inverted;
    longest = std::max(longest, run);
  }
  // A pulse is at most 2 ms; two may touch where a gap is shorter than a sample.
  EXPECT_LE(longest, 41);
  // Each cycle is a gap of mean 1 / 50 Hz and a pulse of mean 1 ms: ~952 pulses in 20 s, and the
  // line at the wrong level 1 / 21 of the time.
  EXPECT_NEAR(pulses, 952, 4 * std::sqrt(952.0));
  EXPECT_NEAR(static_cast<double>(inverted_samples) / kSamples, 1.0 / 21.0, 0.008);
  EXPECT_TRUE(inj.contact_line(Side::kRight, 20.0, true)) << "over at start + duration";
}

TEST(FaultInjector, LinkFaultsLoseDelayOrWithholdFramesAndMarkTheirDueTime) {
  FaultSpec loss = Spec(FaultType::kLinkLoss, 0.0, 10.0);
  loss.fraction = 0.3;
  FaultInjector lossy({loss}, 5);
  int lost = 0;
  for (int k = 0; k < 5000; ++k) lost += lossy.command_frame(k * 2e-3, k * 2e-3 + 3e-3).lost;
  EXPECT_NEAR(lost, 1500, 4 * std::sqrt(5000 * 0.3 * 0.7));
  FaultSpec delay = Spec(FaultType::kLinkDelay, 1.0, 0.5);
  delay.delay_cycles = 20;
  FaultSpec stall = Spec(FaultType::kControllerStall, 2.0, 0.1);
  FaultSpec dead = Spec(FaultType::kControllerDead, 5.0, kInf);
  FaultInjector link({delay, stall, dead}, 1);
  EXPECT_EQ(link.command_frame(0.998, 1.001).extra_delay_cycles, 0);
  EXPECT_EQ(link.command_frame(1.0, 1.003).extra_delay_cycles, 20);
  EXPECT_DOUBLE_EQ(link.detectable_s(0), 1.003) << "when the frame was due at the servo";
  EXPECT_TRUE(link.command_frame(1.998, 2.001).sent);
  EXPECT_FALSE(link.command_frame(2.0, 2.003).sent);
  EXPECT_TRUE(link.command_frame(2.1, 2.103).sent);
  EXPECT_TRUE(link.command_frame(4.0, 4.003).sent);
  EXPECT_FALSE(link.command_frame(5.0, 5.003).sent);
  EXPECT_FALSE(link.command_frame(3000.0, 3000.003).sent) << "dead is for good";
  EXPECT_DOUBLE_EQ(link.detectable_s(1), 2.003);
  EXPECT_DOUBLE_EQ(link.detectable_s(2), 5.003);
}

TEST(FaultInjector, TheFirstFaultIsTheEarliestStart) {
  EXPECT_EQ(first_fault({}), -1);
  EXPECT_EQ(first_fault({Spec(FaultType::kImuNan, 5.0, 1.0), Spec(FaultType::kLinkLoss, 2.0, 1.0),
                         Spec(FaultType::kImuNan, 2.0, 1.0)}),
            1);
}

// ---- the simulated motor controller and host -------------------------------------------------

JointCommand Hold() {
  JointCommand c;
  c.mode = JointMode::kActive;
  for (int j = 0; j < kNumJoints; ++j) {
    c.kp_Nm_per_rad[j] = 10.0;
    c.kd_Nms_per_rad[j] = 0.1;
  }
  c.q_des_rad[kRightHip] = 0.3;
  return c;
}

// The firmware's watchdog (control/servo/safety.h) in the simulation: a controller that stops
// sending at 0.2 s (frames every 2 ms, 3 ms latency: the last one arrives at 0.201 s) has the
// motors braked at 0.251 s; the host latches the fault from the next telemetry frame and sends
// its stop command, which the latched firmware ignores until the next Arm.
TEST(SimulatedMotorController, WatchdogBrakesTheMotorsFiftyMillisecondsAfterTheLastCommand) {
  World w = LoadWorld(kRigidWalk);
  FaultSpec dead = Spec(FaultType::kControllerDead, 0.2, kInf);
  w.sim.faults = {dead};
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  const std::span<const double> tel = backend.telemetry();
  double braked_s = NAN, host_s = NAN;
  for (int k = 0; k < 400; ++k) {
    const Observation o = backend.read();
    if (std::isnan(host_s) && !o.link_ok) host_s = o.time_s;
    backend.write(Hold());
    if (std::isnan(braked_s) && tel[kTelMotorsSafe] == 1.0 && k > 10) {
      braked_s = backend.data()->time;
    }
    if (k > 260) {
      for (int j = 0; j < kNumJoints; ++j) ASSERT_EQ(backend.data()->ctrl[j], 0.0) << k;
    }
  }
  const FaultReport& r = *backend.fault_report();
  EXPECT_EQ(r.type, "controller_dead");
  EXPECT_NEAR(r.detectable_s, 0.203, 1e-9) << "the first frame that never came was due then";
  EXPECT_NEAR(r.firmware_detected_s, 0.251, 1e-9);
  EXPECT_EQ(r.firmware_reason, "FAULT watchdog");
  EXPECT_NEAR(r.safe_state_s, 0.251, 1e-9);
  EXPECT_NEAR(braked_s, 0.252, 1e-9) << "the cycle after the tick that braked";
  EXPECT_NEAR(host_s, 0.252, 1e-9) << "the next telemetry frame after the latch";
  EXPECT_EQ(backend.host_fault(), "firmware fault latched: FAULT watchdog");
  EXPECT_EQ(tel[kTelFirmwareFault], 1.0);
  EXPECT_EQ(tel[kTelHostFault], 1.0);
}

TEST(SimulatedMotorController, CommandsEvery40MillisecondsKeepItArmed) {
  World w = LoadWorld(kRigidWalk, {{"sim.motors.link_rate_hz", "25"}});
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  for (int k = 0; k < 600; ++k) {
    ASSERT_TRUE(backend.read().link_ok) << k;
    backend.write(Hold());
  }
  EXPECT_TRUE(std::isnan(backend.fault_report()->firmware_detected_s));
  EXPECT_GT(std::abs(backend.data()->ctrl[kRightHip]), 0.0) << "still driven";
}

// HardwareRobot never sends a command it cannot encode: it latches a fault and sends the stop
// command instead. So does the simulated host.
TEST(SimulatedHost, InvalidCommandLatchesAFaultAndTheStopCommandGoesInstead) {
  const World w = LoadWorld(kRigidWalk);
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  for (int k = 0; k < 100; ++k) {
    (void)backend.read();
    backend.write(Hold());
  }
  JointCommand bad = Hold();
  bad.q_des_rad[kLeftKnee] = NAN;
  ASSERT_TRUE(backend.read().link_ok);
  backend.write(bad);
  EXPECT_EQ(backend.host_fault(),
            "the controller produced an invalid command (NaN/inf or negative gain); sent the "
            "stop command instead");
  for (int k = 0; k < 10; ++k) {
    EXPECT_FALSE(backend.read().link_ok);
    backend.write(Hold());  // the controller's commands no longer go out
  }
  EXPECT_EQ(backend.telemetry()[kTelMotorsSafe], 1.0) << "the stop command is damping";
  EXPECT_TRUE(std::isnan(backend.fault_report()->firmware_detected_s)) << "never reached it";
  EXPECT_EQ(backend.fault_report()->scheduled, 0);
}

// A fault the host catches before the first command has driven anything: the motors were never
// out of the safe state, and the report says so at once (not "never").
TEST(SimulatedHost, AFaultCaughtBeforeTheFirstCommandIsTheSafeStateAtOnce) {
  World w = LoadWorld(kRigidWalk);
  FaultSpec nan = Spec(FaultType::kImuNan, 0.0, 0.1);
  w.sim.faults = {nan};
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  for (int k = 0; k < 20; ++k) {
    EXPECT_FALSE(backend.read().link_ok) << k;
    backend.write(Hold());
  }
  const FaultReport& r = *backend.fault_report();
  EXPECT_EQ(r.host_reason, "implausible sensor: IMU value is NaN");
  EXPECT_DOUBLE_EQ(r.host_detected_s, 0.0);
  EXPECT_DOUBLE_EQ(r.safe_state_s, 0.0);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(backend.data()->ctrl[j], 0.0) << "never armed";
}

// The simulated host uses the hardware's thresholds: config/sim/default.yaml's host checks,
// gyro ranges, watchdog and stop damping equal config/hw/default.yaml's.
TEST(SimulatedHost, ChecksUseTheHardwaresValues) {
  const World w = LoadWorld(kRigidWalk);
  const config::Config hw = config::Config::load_file(config::find_config_file("hw/default.yaml"));
  const config::Section safety = hw.section("safety"), i2c = hw.section("i2c");
  EXPECT_EQ(w.sim.host_checks.max_joint_speed_radps,
            safety.number("max_joint_speed_radps", 0, 1e9));
  EXPECT_EQ(w.sim.host_checks.joint_range_margin_rad,
            safety.number("joint_range_margin_rad", 0, 1e9));
  EXPECT_EQ(w.sim.safe_damping_kd_Nms_per_rad,
            safety.number("stop_damping_kd_Nms_per_rad", 0, 1e9));
  EXPECT_EQ(w.sim.host_checks.imu_max_failed_reads, i2c.integer("imu_max_failed_reads", 0, 1000));
  EXPECT_EQ(w.sim.watchdog_timeout_ms,
            hw.section("firmware").integer("watchdog_timeout_ms", 0, 100000));
  const double dps = 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(w.sim.pelvis_gyro_range_radps,
              i2c.child("pelvis_imu").number("gyro_range_dps", 0, 1e9) * dps, 1e-12);
  EXPECT_NEAR(w.sim.boom_gyro_range_radps,
              i2c.child("boom_imu").number("gyro_range_dps", 0, 1e9) * dps, 1e-12);
  EXPECT_TRUE(w.sim.faults.empty()) << "no faults by default";
}

}  // namespace
}  // namespace stride::sim
