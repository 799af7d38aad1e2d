// The simulated motor controller's link and servo, as the Mega runs them: the link takes a command
// and reports the joints once per link period, the servo runs at its own rate in between.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "sim/mujoco_backend.hpp"
#include "world.hpp"

namespace stride::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";

JointCommand Hold(double q0_rad) {
  JointCommand c;
  c.mode = JointMode::kActive;
  for (int j = 0; j < kNumJoints; ++j) {
    c.q_des_rad[j] = 0.0;
    c.kp_Nm_per_rad[j] = 10.0;
    c.kd_Nms_per_rad[j] = 0.1;
  }
  c.q_des_rad[0] = q0_rad;
  return c;
}

TEST(ServoLink, JointsAreReportedOncePerLinkPeriod) {
  const World w = LoadWorld(kRigidWalk, {{"sim.motors.link_rate_hz", "250"}});
  ASSERT_EQ(w.sim.link_period_cycles, 4);  // 1 kHz controller, 250 Hz link
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  std::vector<Observation> obs;
  for (int i = 0; i < 200; ++i) {  // held in the air: the hip swings towards 0.4 rad
    obs.push_back(backend.read());
    backend.write(Hold(0.4));
  }
  int reports = 0;
  for (int i = 1; i < static_cast<int>(obs.size()); ++i) {
    const auto& a = obs[i].joint_position_rad;
    const auto& b = obs[i - 1].joint_position_rad;
    if (i % 4 != 0) {  // between two reports the joints hold the last one, as HardwareRobot does
      ASSERT_EQ(a[0], b[0]) << "read " << i;
      ASSERT_EQ(obs[i].joint_velocity_radps[0], obs[i - 1].joint_velocity_radps[0]) << i;
    } else {
      reports += a[0] != b[0];
    }
  }
  EXPECT_GT(reports, 20);
  EXPECT_GT(obs.back().joint_position_rad[0], 0.2);
}

TEST(ServoLink, CommandsBetweenLinkSlotsNeverReachTheServo) {
  const World w = LoadWorld(kRigidWalk, {{"sim.motors.link_rate_hz", "250"}});
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  // The link takes writes 0, 4, 8, ...: those ask for +0.4 rad, the others for -0.4 rad.
  for (int i = 0; i < 300; ++i) {
    (void)backend.read();
    backend.write(Hold(i % 4 == 0 ? 0.4 : -0.4));
  }
  EXPECT_GT(backend.read().joint_position_rad[0], 0.3);
  // At the full rate every command counts: three of four ask for -0.4 rad, so the joint settles
  // on the negative side.
  const World fast = LoadWorld(kRigidWalk, {{"sim.motors.link_rate_hz", "1000"}});
  ASSERT_EQ(fast.sim.link_period_cycles, 1);
  MujocoBackend every(fast.robot, fast.rig, fast.sim, fast.seed);
  for (int i = 0; i < 300; ++i) {
    (void)every.read();
    every.write(Hold(i % 4 == 3 ? 0.4 : -0.4));
  }
  EXPECT_LT(every.read().joint_position_rad[0], -0.1);
}

// The motors get the duty the firmware's 20 kHz timer can produce: whole 1/800 periods.
TEST(ServoLink, MotorVoltagesAreWholePwmSteps) {
  const double step_V = 12.0 / 800.0;
  auto off_grid = [&](const Sets& sets) {
    const World w = LoadWorld(kRigidWalk, sets);
    MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
    int off = 0, driven = 0;
    for (int i = 0; i < 300; ++i) {  // held in the air, the hip swinging towards 0.4 rad
      (void)backend.read();
      backend.write(Hold(0.4));
      for (double v : backend.diagnostics()->voltage_V) {
        const double steps = v / step_V;
        driven += v != 0.0;
        off += std::abs(steps - std::round(steps)) > 1e-6;
      }
    }
    EXPECT_GT(driven, 300);
    return off;
  };
  EXPECT_EQ(off_grid({}), 0);
  EXPECT_GT(off_grid({{"sim.motors.pwm_duty_quantization", "false"}}), 100);
}

// A command reaches the servo link_latency_s after the controller computed it: two identical
// robots, one of which is sent a new set-point at write 100, drive their motors alike until the
// latency has passed.
TEST(ServoLink, CommandsReachTheServoAfterTheLinkLatency) {
  for (const int latency_cycles : {0, 1, 3}) {
    const World w = LoadWorld(
        kRigidWalk, {{"sim.motors.link_latency_s", std::to_string(latency_cycles * 1e-3)}});
    ASSERT_EQ(w.sim.link_latency_cycles, latency_cycles);
    MujocoBackend same(w.robot, w.rig, w.sim, w.seed), stepped(w.robot, w.rig, w.sim, w.seed);
    int first_difference = -1;
    for (int i = 0; i < 120 && first_difference < 0; ++i) {
      (void)same.read();
      (void)stepped.read();
      same.write(Hold(0.0));
      stepped.write(Hold(i >= 100 ? 0.4 : 0.0));  // write 100 is a link slot (every 2nd)
      if (same.diagnostics()->voltage_V[0] != stepped.diagnostics()->voltage_V[0]) {
        first_difference = i;
      }
    }
    EXPECT_EQ(first_difference, 100 + latency_cycles) << latency_cycles << " cycles";
  }
}

TEST(ServoLink, LinkLatencyMustBeWholeControlPeriods) {
  try {
    LoadWorld(kRigidWalk, {{"sim.motors.link_latency_s", "0.0025"}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("link_latency_s"), std::string::npos) << e.what();
  }
}

TEST(ServoLink, LinkRateMustDivideTheControlRate) {
  try {
    LoadWorld(kRigidWalk, {{"sim.motors.link_rate_hz", "300"}});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("link_rate_hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stride::sim
