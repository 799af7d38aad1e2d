#include "model/robot_description.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace stride::model {
namespace {

const std::string kRobotYaml = STRIDE_CONFIG_DIR "/robot/stride.yaml";

TEST(RobotDescription, LoadsTheShippedRobot) {
  const auto r = load_robot_description(kRobotYaml);
  EXPECT_EQ(r.name, "stride");
  // Upstream MJCF total: 3.151 kg (stride-upstream.md §4.1).
  EXPECT_NEAR(r.total_mass_kg(), 3.151, 5e-4);
  EXPECT_DOUBLE_EQ(r.foot_radius_m, 0.03);
  EXPECT_NEAR((r.leg(Side::kRight).knee_position_m).norm(), 0.1687, 1e-4);
  EXPECT_NEAR(
      std::hypot(r.leg(Side::kLeft).foot_center_m.x(), r.leg(Side::kLeft).foot_center_m.z()),
      0.2471, 1e-4);
}

TEST(RobotDescription, MotorConstantsFromDatasheet) {
  const auto r = load_robot_description(kRobotYaml);
  const auto& m = r.motor;
  EXPECT_NEAR(m.resistance_ohm, 12.0 / 9.2, 1e-12);
  EXPECT_NEAR(m.torque_constant_Nm_per_A * m.gear_ratio, 93.6 * 0.0980665 / 9.2, 1e-12);
  EXPECT_NEAR(m.back_emf_constant_Vs_per_rad * m.gear_ratio, 1.3271, 1e-4);
  // Stall: the full 12 V at zero speed reproduces the datasheet stall torque.
  EXPECT_NEAR(m.torque_max_Nm(), 93.6 * 0.0980665, 1e-9);
  EXPECT_NEAR(m.back_emf_damping_Nms_per_rad(), 1.0152, 1e-3);
  // Upstream firmware used R = 1.3043 ohm, k_t = 0.014 N m/A (stride-upstream.md §5.8).
  EXPECT_NEAR(m.resistance_ohm, 1.3043, 1e-4);
  EXPECT_NEAR(m.torque_constant_Nm_per_A, 0.014, 1e-4);
}

TEST(RobotDescription, BadValuesNameTheKey) {
  auto cfg = config::Config::load_file(kRobotYaml);
  cfg.set("motor.no_load_current_A", "20");
  try {
    parse_robot_description(cfg.section(""));
    FAIL() << "expected an error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("motor.no_load_current_A"));
  }
  auto cfg2 = config::Config::load_file(kRobotYaml);
  cfg2.set("joints.hip.range_rad", "[1.0, -1.0]");
  EXPECT_THROW(parse_robot_description(cfg2.section("")), config::ConfigError);
  auto cfg3 = config::Config::load_file(kRobotYaml);
  cfg3.set("pelvis.mass_kg", "-1");
  EXPECT_THROW(parse_robot_description(cfg3.section("")), config::ConfigError);
}

// The spreads of the per-seed sensor errors and the switch bounce (docs/simulation.md, Fidelity).
TEST(RobotDescription, SensorErrorSpreadsAndBounce) {
  const auto r = load_robot_description(kRobotYaml);
  EXPECT_DOUBLE_EQ(r.sensors.encoder_zero_offset_std_rad, 0.006);
  EXPECT_DOUBLE_EQ(r.sensors.pelvis_imu.gyro_bias_std_radps, 3.5e-4);
  EXPECT_EQ(r.sensors.pelvis_imu.accel_bias_std_mps2, (std::array<double, 3>{0.049, 0.049, 0.078}));
  EXPECT_DOUBLE_EQ(r.sensors.boom_imu.gyro_bias_std_radps, 3.5e-4);
  EXPECT_DOUBLE_EQ(r.sensors.contact_bounce_s, 0.002);
  const std::pair<const char*, const char*> bad[] = {
      {"sensors.encoder_zero_offset_std_rad", "-0.001"},
      {"sensors.encoder_zero_offset_std_rad", "0.5"},
      {"sensors.pelvis_imu.gyro_bias_std_radps", "-1"},
      {"sensors.pelvis_imu.accel_bias_std_mps2", "[0.1, 0.1]"},
      {"sensors.pelvis_imu.accel_bias_std_mps2", "[0.1, 0.1, 9]"},
      {"sensors.boom_imu.gyro_bias_std_radps", "1"},
      {"sensors.contact_switch.bounce_s", "-0.001"},
      {"sensors.contact_switch.bounce_s", "0.2"},
  };
  for (const auto& [key, value] : bad) {
    auto cfg = config::Config::load_file(kRobotYaml);
    try {
      cfg.set(key, value);  // a key the file lacks is refused here, with its name
      parse_robot_description(cfg.section(""));
      ADD_FAILURE() << key << " = " << value << ": no error";
    } catch (const config::ConfigError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(key)) << value;
    }
  }
  // The fixed gyro bias of a file written before is drawn per seed now: the error says so.
  std::ifstream in(kRobotYaml);
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string at = "  pelvis_imu:\n";
  const auto pos = yaml.find(at);
  ASSERT_NE(pos, std::string::npos);
  yaml.insert(pos + at.size(), "    gyro_bias_radps: 0.01\n");
  const auto old = config::Config::from_string(yaml, "old.yaml");
  try {
    parse_robot_description(old.section(""));
    ADD_FAILURE() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("sensors.pelvis_imu.gyro_bias_radps"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("gyro_bias_std_radps"));
  }
}

}  // namespace
}  // namespace stride::model
