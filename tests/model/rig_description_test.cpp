// The rig description (model/rig_description): the thrust curve's interpolation and inverse, and
// parse_rig_description on the shipped file and on bad ones (each error names file and key).
#include "model/rig_description.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config/config.hpp"

namespace stride::model {
namespace {

using ::testing::HasSubstr;

constexpr double kGramForceN = 9.80665e-3;

const std::filesystem::path kRigDefault =
    std::filesystem::path(STRIDE_CONFIG_DIR) / "rig" / "default.yaml";

/// A `rig:` tree in a file named my_rig.yaml: `curve` is the thrust_curve list's body.
std::string RigYaml(const std::string& curve,
                    const std::string& horizontal = "direction: 1, time_constant_s: 0.05") {
  return "rig:\n"
         "  thrust_curve: " +
         curve +
         "\n"
         "  horizontal: {" +
         horizontal +
         "}\n"
         "  vertical: {direction: -1, time_constant_s: 0.02}\n";
}

/// Parses a `rig:` tree from my_rig.yaml and rejects unread keys, as a run does; returns the
/// ConfigError's message (empty if none).
std::string ParseError(const std::string& yaml) {
  try {
    config::Config c = config::Config::from_string(yaml, "my_rig.yaml");
    (void)parse_rig_description(c.section("rig"));
    c.check_all_used();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// --- ThrustCurve -------------------------------------------------------------------------------

ThrustCurve ThreePointCurve() { return {{48.0, 1000.0, 2047.0}, {0.0, 4.0, 12.0}}; }

TEST(ThrustCurve, InterpolatesPiecewiseLinear) {
  const ThrustCurve c = ThreePointCurve();
  EXPECT_DOUBLE_EQ(c.thrust(48.0), 0.0);
  EXPECT_DOUBLE_EQ(c.thrust(1000.0), 4.0);
  EXPECT_DOUBLE_EQ(c.thrust(524.0), 2.0);
  EXPECT_DOUBLE_EQ(c.thrust(1523.5), 8.0);
  EXPECT_DOUBLE_EQ(c.thrust(2047.0), 12.0);
  EXPECT_DOUBLE_EQ(c.max_thrust_N(), 12.0);
}

TEST(ThrustCurve, ThrottleForInvertsThrust) {
  const ThrustCurve c = ThreePointCurve();
  for (double f = 0.0; f <= 12.0; f += 0.25) {
    EXPECT_NEAR(c.thrust(c.throttle_for(f)), f, 1e-9) << "thrust " << f;
  }
  for (double u = 48.0; u <= 2047.0; u += 37.0) {
    EXPECT_NEAR(c.throttle_for(c.thrust(u)), u, 1e-9) << "throttle " << u;
  }
}

TEST(ThrustCurve, ClampsOutsideItsRange) {
  const ThrustCurve c = ThreePointCurve();
  EXPECT_DOUBLE_EQ(c.throttle_for(-1.0), 48.0);
  EXPECT_DOUBLE_EQ(c.throttle_for(0.0), 48.0);
  EXPECT_DOUBLE_EQ(c.throttle_for(12.0), 2047.0);
  EXPECT_DOUBLE_EQ(c.throttle_for(100.0), 2047.0);
  EXPECT_DOUBLE_EQ(c.thrust(5000.0), 12.0);
  // 0..47 are DShot commands, not throttle: no thrust.
  EXPECT_DOUBLE_EQ(c.thrust(0.0), 0.0);
  EXPECT_DOUBLE_EQ(c.thrust(kDshotThrottleMin - 1), 0.0);
  const ThrustCurve offset{{48.0, 2047.0}, {0.5, 10.0}};
  EXPECT_DOUBLE_EQ(offset.throttle_for(0.2), 48.0);
  EXPECT_DOUBLE_EQ(offset.thrust(47.0), 0.0);
}

TEST(ThrustCurve, FlatSegmentGivesTheSmallestThrottle) {
  const ThrustCurve c{{48.0, 500.0, 1000.0, 2047.0}, {0.0, 2.0, 2.0, 5.0}};
  EXPECT_DOUBLE_EQ(c.throttle_for(2.0), 500.0);
  EXPECT_NEAR(c.throttle_for(2.5), 1000.0 + 1047.0 / 6.0, 1e-9);
  EXPECT_NEAR(c.thrust(c.throttle_for(3.5)), 3.5, 1e-9);
}

// --- parse_rig_description ---------------------------------------------------------------------

TEST(ParseRigDescription, ShippedFileIsTheLinearUpstreamCurve) {
  config::Config c = config::Config::load_file(kRigDefault);
  const RigDescription r = parse_rig_description(c.section(""));
  EXPECT_NO_THROW(c.check_all_used());
  ASSERT_EQ(r.thrust_curve.throttle.size(), 2u);
  EXPECT_DOUBLE_EQ(r.thrust_curve.throttle[0], kDshotThrottleMin);
  EXPECT_DOUBLE_EQ(r.thrust_curve.throttle[1], kDshotThrottleMax);
  EXPECT_DOUBLE_EQ(r.thrust_curve.thrust_N[0], 0.0);
  EXPECT_NEAR(r.thrust_curve.max_thrust_N(), 1271.51 * kGramForceN, 1e-12);
  for (const PropellerAxis a : {PropellerAxis::kHorizontal, PropellerAxis::kVertical}) {
    EXPECT_DOUBLE_EQ(r.propeller(a).direction, 1.0);
    EXPECT_DOUBLE_EQ(r.propeller(a).time_constant_s, 0.05);
  }
}

TEST(ParseRigDescription, ReadsAMeasuredCurveAndEachPropeller) {
  config::Config c = config::Config::from_string(
      RigYaml("[{throttle: 48, thrust_gf: 10}, {throttle: 600, thrust_gf: 250}, "
              "{throttle: 2047, thrust_gf: 1100}]",
              "direction: -1, time_constant_s: 0.08"),
      "my_rig.yaml");
  const RigDescription r = parse_rig_description(c.section("rig"));
  EXPECT_NO_THROW(c.check_all_used());
  EXPECT_EQ(r.thrust_curve.throttle, (std::vector<double>{48.0, 600.0, 2047.0}));
  ASSERT_EQ(r.thrust_curve.thrust_N.size(), 3u);
  EXPECT_DOUBLE_EQ(r.thrust_curve.thrust_N[0], 10.0 * kGramForceN);
  EXPECT_DOUBLE_EQ(r.thrust_curve.thrust_N[1], 250.0 * kGramForceN);
  EXPECT_DOUBLE_EQ(r.thrust_curve.thrust_N[2], 1100.0 * kGramForceN);
  EXPECT_DOUBLE_EQ(r.propeller(PropellerAxis::kHorizontal).direction, -1.0);
  EXPECT_DOUBLE_EQ(r.propeller(PropellerAxis::kHorizontal).time_constant_s, 0.08);
  EXPECT_DOUBLE_EQ(r.propeller(PropellerAxis::kVertical).direction, -1.0);
  EXPECT_DOUBLE_EQ(r.propeller(PropellerAxis::kVertical).time_constant_s, 0.02);
}

TEST(ParseRigDescription, OutOfRangeValueNamesFileAndKey) {
  const std::string throttle =
      ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 3000, thrust_gf: 1000}]"));
  EXPECT_THAT(throttle, HasSubstr("my_rig.yaml"));
  EXPECT_THAT(throttle, HasSubstr("rig.thrust_curve.1.throttle"));
  EXPECT_THAT(throttle, HasSubstr("[48, 2047]"));
  // DShot commands are not throttle.
  EXPECT_THAT(ParseError(RigYaml("[{throttle: 47, thrust_gf: 0}, {throttle: 2047, thrust_gf: 1}]")),
              HasSubstr("rig.thrust_curve.0.throttle"));
  EXPECT_THAT(
      ParseError(RigYaml("[{throttle: 48, thrust_gf: -1}, {throttle: 2047, thrust_gf: 1000}]")),
      HasSubstr("rig.thrust_curve.0.thrust_gf"));
  const std::string lag =
      ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 2047, "
                         "thrust_gf: 1000}]",
                         "direction: 1, time_constant_s: 5"));
  EXPECT_THAT(lag, HasSubstr("my_rig.yaml"));
  EXPECT_THAT(lag, HasSubstr("rig.horizontal.time_constant_s"));
}

TEST(ParseRigDescription, NonIncreasingThrottleIsRejected) {
  const std::string equal =
      ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 48, thrust_gf: 1000}]"));
  EXPECT_THAT(equal, HasSubstr("my_rig.yaml"));
  EXPECT_THAT(equal, HasSubstr("rig.thrust_curve.1.throttle"));
  EXPECT_THAT(equal, HasSubstr("must increase"));
  EXPECT_THAT(ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 1000, thrust_gf: 5}, "
                                 "{throttle: 900, thrust_gf: 10}]")),
              HasSubstr("rig.thrust_curve.2.throttle"));
}

TEST(ParseRigDescription, ThrottleMustBeAWholeDshotValue) {
  EXPECT_THAT(
      ParseError(RigYaml("[{throttle: 48.5, thrust_gf: 0}, {throttle: 2047, thrust_gf: 1000}]")),
      HasSubstr("rig.thrust_curve.0.throttle"));
}

TEST(ParseRigDescription, DecreasingThrustIsRejected) {
  const std::string e =
      ParseError(RigYaml("[{throttle: 48, thrust_gf: 100}, {throttle: 2047, thrust_gf: 50}]"));
  EXPECT_THAT(e, HasSubstr("rig.thrust_curve.1.thrust_gf"));
  EXPECT_THAT(e, HasSubstr("must not decrease"));
  // Flat is allowed (throttle_for then gives the smallest throttle).
  EXPECT_EQ(ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 1000, thrust_gf: 0}, "
                               "{throttle: 2047, thrust_gf: 1000}]")),
            "");
}

TEST(ParseRigDescription, ACurveNeedsTwoPoints) {
  EXPECT_THAT(ParseError(RigYaml("[{throttle: 48, thrust_gf: 0}]")),
              HasSubstr("rig.thrust_curve: needs at least 2 points"));
  EXPECT_THAT(ParseError(RigYaml("[]")), HasSubstr("rig.thrust_curve"));
}

TEST(ParseRigDescription, DirectionMustBeOneOrMinusOne) {
  const std::string curve = "[{throttle: 48, thrust_gf: 0}, {throttle: 2047, thrust_gf: 1000}]";
  const std::string e = ParseError(RigYaml(curve, "direction: 0.5, time_constant_s: 0.05"));
  EXPECT_THAT(e, HasSubstr("my_rig.yaml"));
  EXPECT_THAT(e, HasSubstr("rig.horizontal.direction"));
  EXPECT_THAT(e, HasSubstr("1 or -1"));
  EXPECT_THAT(ParseError(RigYaml(curve, "direction: 2, time_constant_s: 0.05")),
              HasSubstr("rig.horizontal.direction"));
  EXPECT_EQ(ParseError(RigYaml(curve, "direction: -1, time_constant_s: 0.05")), "");
}

TEST(ParseRigDescription, MisspelledKeyIsUnknown) {
  const std::string e = ParseError(
      RigYaml("[{throttle: 48, thrust_gf: 0}, {throttle: 2047, thrust_gf: 1000, thrust_g: 1}]"));
  EXPECT_THAT(e, HasSubstr("rig.thrust_curve.1.thrust_g"));
  EXPECT_THAT(e, HasSubstr("unknown key"));
}

}  // namespace
}  // namespace stride::model
