// hw::propeller_config: the PropellerConfig message the propeller node sends, from the rig
// description (the same one the simulated rig pushes with) and the link's ramp and failsafe.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config/config.hpp"
#include "hw/hw_params.hpp"
#include "model/rig_description.hpp"

namespace stride::hw {
namespace {

using ::testing::HasSubstr;

model::RigDescription ShippedRig() {
  const config::Config c =
      config::Config::load_file(std::filesystem::path(STRIDE_CONFIG_DIR) / "rig" / "default.yaml");
  return model::parse_rig_description(c.section(""));
}

std::string DeviceErrorOf(const model::RigDescription& rig) {
  try {
    (void)propeller_config(rig, PropellerLinkParams{});
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "";
}

TEST(PropellerConfig, CarriesTheRigsCurveAndTheLinksLimits) {
  PropellerLinkParams link;
  link.ramp_N_per_s = 25.0;
  link.failsafe_ms = 80;
  const model::RigDescription rig = ShippedRig();
  const protocol::PropellerConfigMsg m = propeller_config(rig, link);
  ASSERT_EQ(m.points, 2);
  EXPECT_EQ(m.throttle[0], model::kDshotThrottleMin);
  EXPECT_EQ(m.throttle[1], model::kDshotThrottleMax);
  EXPECT_FLOAT_EQ(m.thrust_N[0], 0.0f);
  EXPECT_FLOAT_EQ(m.thrust_N[1], static_cast<float>(rig.thrust_curve.max_thrust_N()));
  EXPECT_FLOAT_EQ(m.thrust_N[1], static_cast<float>(1271.51 * 9.80665e-3));
  EXPECT_FLOAT_EQ(m.ramp_N_per_s, 25.0f);
  EXPECT_EQ(m.failsafe_ms, 80);
}

TEST(PropellerConfig, ACurveTheFirmwareCannotTakeIsNamed) {
  model::RigDescription rig = ShippedRig();
  // Nine points: one more than PropellerConfig holds.
  rig.thrust_curve = {{48, 300, 550, 800, 1050, 1300, 1550, 1800, 2047},
                      {0, 1, 2, 3, 4, 5, 6, 7, 8}};
  const std::string e = DeviceErrorOf(rig);
  EXPECT_THAT(e, HasSubstr("rig.thrust_curve"));
  EXPECT_THAT(e, HasSubstr("2 .. 8"));
  // Throttles that are one DShot value once rounded (a curve not from parse_rig_description).
  rig.thrust_curve = {{48.0, 48.2, 2047.0}, {0.0, 0.1, 12.0}};
  EXPECT_THAT(DeviceErrorOf(rig), HasSubstr("rig.thrust_curve: point 1"));
}

}  // namespace
}  // namespace stride::hw
