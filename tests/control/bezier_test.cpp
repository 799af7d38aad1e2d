#include "control/bezier.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace stride::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Bezier, LinearConstantAndClamping) {
  constexpr Bezier<1> line{{2.0, 4.0}};
  EXPECT_DOUBLE_EQ(line.value(0.25), 2.5);
  EXPECT_DOUBLE_EQ(line.ds(0.7), 2.0);
  EXPECT_DOUBLE_EQ(line.value(-1.0), 2.0);
  EXPECT_DOUBLE_EQ(line.value(3.0), 4.0);
  EXPECT_DOUBLE_EQ(line.value(kNaN), 2.0);
  constexpr Bezier<6> flat{{0.7, 0.7, 0.7, 0.7, 0.7, 0.7, 0.7}};
  for (double s : {0.0, 0.3, 0.5, 1.0}) {
    EXPECT_NEAR(flat.value(s), 0.7, 1e-15);
    EXPECT_NEAR(flat.ds(s), 0.0, 1e-14);
  }
  static_assert(Bezier<2>{{0.0, 1.0, 0.0}}.value(0.5) == 0.5);  // usable at compile time
}

TEST(Bezier, MatchesBernsteinAndFiniteDifference) {
  const Bezier<4> b{{0.1, -0.3, 0.8, 0.2, 0.5}};
  for (double s : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const double t = 1.0 - s;
    const double bern = 0.1 * t * t * t * t + -0.3 * 4 * s * t * t * t + 0.8 * 6 * s * s * t * t +
                        0.2 * 4 * s * s * s * t + 0.5 * s * s * s * s;
    EXPECT_NEAR(b.value(s), bern, 1e-15);
  }
  const double h = 1e-6;
  for (double s : {0.1, 0.42, 0.9}) {
    EXPECT_NEAR(b.ds(s), (b.value(s + h) - b.value(s - h)) / (2 * h), 1e-8);
  }
  EXPECT_NEAR(b.ds(0.0), 4 * (-0.3 - 0.1), 1e-15);
  EXPECT_NEAR(b.ds(1.0), 4 * (0.5 - 0.2), 1e-15);
}

// Upstream's blend (stride-upstream.md §5.5): b(0.25) 0.262, b(0.5) 0.6875, b(0.75) 0.949.
TEST(HorizontalBlend, ZeroToOneWithFlatEnds) {
  constexpr Bezier<4> b = horizontal_blend();
  EXPECT_DOUBLE_EQ(b.value(0.0), 0.0);
  EXPECT_DOUBLE_EQ(b.value(1.0), 1.0);
  EXPECT_DOUBLE_EQ(b.ds(0.0), 0.0);
  EXPECT_DOUBLE_EQ(b.ds(1.0), 0.0);
  EXPECT_DOUBLE_EQ(b.value(0.5), 0.6875);
  EXPECT_NEAR(b.value(0.25), 0.262, 5e-4);
  EXPECT_NEAR(b.value(0.75), 0.949, 5e-4);
  for (double s = 0.0; s < 1.0; s += 0.01) EXPECT_GE(b.ds(s), 0.0);  // monotone
}

TEST(SwingZ, PeaksExactlyAtMidStep) {
  for (double z_start : {0.0, 0.004, -0.002}) {
    for (double z_max : {0.03, 0.06, 0.1}) {
      for (double z_end : {-0.01, -0.005, 0.0}) {
        const Bezier<5> bv = swing_z_bezier(z_start, z_max, z_end);
        EXPECT_NEAR(bv.value(0.0), z_start, 1e-15);
        EXPECT_NEAR(bv.value(1.0), z_end, 1e-15);
        EXPECT_NEAR(bv.value(0.5), z_max, 1e-15);
        EXPECT_NEAR(bv.ds(0.5), 0.0, 1e-14);
        EXPECT_LT(bv.ds(1.0), 0.0);  // still descending at s = 1: strikes the ground
        for (double s = 0.0; s <= 1.0; s += 0.001) {
          EXPECT_LE(bv.value(s), z_max + 1e-15) << z_start << " " << z_max << " " << z_end;
        }
      }
    }
  }
  // Upstream's fixed control points for h = 0.06 only reach 0.0436 m (what this fixes).
  const Bezier<5> upstream{{0.0, 0.02, 0.06, 0.06, 0.02, -0.005}};
  EXPECT_NEAR(upstream.value(0.5), 0.0436, 1e-4);
  EXPECT_NEAR(upstream.ds(1.0), -0.125, 1e-12);
}

TEST(GaitOutputs, Endpoints) {
  const GaitParams g{0.3, 0.34, 0.06, -0.005};
  const double x_plus = -0.05, z_sw_plus = 0.002, z_com_plus = 0.33, u = 0.07, pitch = 0.1;
  const OutputTargets start = gait_outputs(g, 0.0, x_plus, z_sw_plus, z_com_plus, u, pitch);
  EXPECT_DOUBLE_EQ(start.phase, 0.0);
  EXPECT_DOUBLE_EQ(start.swing_x_m, x_plus);
  EXPECT_DOUBLE_EQ(start.com_z_m, z_com_plus);
  EXPECT_DOUBLE_EQ(start.swing_z_m, z_sw_plus);
  EXPECT_DOUBLE_EQ(start.swing_x_dot_mps, 0.0);
  EXPECT_DOUBLE_EQ(start.com_z_dot_mps, 0.0);
  EXPECT_GT(start.swing_z_dot_mps, 0.0);  // lifting off

  const OutputTargets mid = gait_outputs(g, 0.15, x_plus, z_sw_plus, z_com_plus, u, pitch);
  EXPECT_NEAR(mid.swing_z_m, 0.06, 1e-15);
  EXPECT_NEAR(mid.swing_z_dot_mps, 0.0, 1e-13);
  EXPECT_NEAR(mid.swing_x_m, x_plus + 0.6875 * (u - x_plus), 1e-15);

  const OutputTargets end = gait_outputs(g, 0.3, x_plus, z_sw_plus, z_com_plus, u, pitch);
  EXPECT_DOUBLE_EQ(end.phase, 1.0);
  EXPECT_DOUBLE_EQ(end.swing_x_m, u);
  EXPECT_DOUBLE_EQ(end.com_z_m, 0.34);
  EXPECT_NEAR(end.swing_z_m, -0.005, 1e-15);
  EXPECT_DOUBLE_EQ(end.swing_x_dot_mps, 0.0);
  EXPECT_LT(end.swing_z_dot_mps, 0.0);

  for (const OutputTargets& o : {start, mid, end}) {
    EXPECT_DOUBLE_EQ(o.pitch_rad, pitch);
    EXPECT_DOUBLE_EQ(o.pitch_dot_radps, 0.0);
  }
}

// Time derivatives are d/dt (per second), not d/ds: compare with a central difference in t.
TEST(GaitOutputs, TimeDerivativesMatchFiniteDifferences) {
  for (double t_ssp : {0.3, 0.4}) {
    const GaitParams g{t_ssp, 0.34, 0.06, -0.005};
    const double h = 1e-7;
    for (double frac : {0.05, 0.3, 0.5, 0.71, 0.95}) {
      const double t = frac * t_ssp;
      auto at = [&](double tt) { return gait_outputs(g, tt, -0.06, 0.0, 0.325, 0.065, 0.0); };
      const OutputTargets o = at(t), lo = at(t - h), hi = at(t + h);
      EXPECT_NEAR(o.swing_x_dot_mps, (hi.swing_x_m - lo.swing_x_m) / (2 * h), 1e-6);
      EXPECT_NEAR(o.swing_z_dot_mps, (hi.swing_z_m - lo.swing_z_m) / (2 * h), 1e-6);
      EXPECT_NEAR(o.com_z_dot_mps, (hi.com_z_m - lo.com_z_m) / (2 * h), 1e-6);
      EXPECT_DOUBLE_EQ(o.pitch_dot_radps, 0.0);
    }
  }
}

TEST(GaitOutputs, ClampsOutsideTheStep) {
  const GaitParams g{0.3, 0.34, 0.06, -0.005};
  auto at = [&](double t) { return gait_outputs(g, t, -0.05, 0.0, 0.33, 0.07, 0.0); };
  const OutputTargets start = at(0.0), before = at(-0.1), end = at(0.3), after = at(0.45);
  EXPECT_DOUBLE_EQ(before.swing_x_m, start.swing_x_m);
  EXPECT_DOUBLE_EQ(before.swing_z_m, start.swing_z_m);
  EXPECT_DOUBLE_EQ(before.com_z_m, start.com_z_m);
  EXPECT_DOUBLE_EQ(after.swing_x_m, end.swing_x_m);
  EXPECT_DOUBLE_EQ(after.swing_z_m, end.swing_z_m);
  EXPECT_DOUBLE_EQ(after.com_z_m, end.com_z_m);
  for (const OutputTargets& o : {before, after}) {
    EXPECT_DOUBLE_EQ(o.swing_x_dot_mps, 0.0);
    EXPECT_DOUBLE_EQ(o.swing_z_dot_mps, 0.0);
    EXPECT_DOUBLE_EQ(o.com_z_dot_mps, 0.0);
  }
  EXPECT_DOUBLE_EQ(after.phase, 1.0);
  EXPECT_DOUBLE_EQ(before.phase, 0.0);
}

TEST(GaitOutputs, NeverProducesNaNFromBadTiming) {
  GaitParams g;
  g.t_ssp_s = 0.0;
  const OutputTargets o = gait_outputs(g, 0.1, -0.05, 0.0, 0.33, 0.07, 0.0);
  EXPECT_DOUBLE_EQ(o.phase, 1.0);
  EXPECT_TRUE(std::isfinite(o.swing_z_m) && std::isfinite(o.swing_z_dot_mps));
  const OutputTargets n = gait_outputs(GaitParams{}, kNaN, -0.05, 0.0, 0.33, 0.07, 0.0);
  EXPECT_DOUBLE_EQ(n.phase, 0.0);
  EXPECT_DOUBLE_EQ(n.swing_z_dot_mps, 0.0);
  EXPECT_DOUBLE_EQ(gait_phase(0.15, 0.3), 0.5);
  EXPECT_DOUBLE_EQ(gait_phase(1.0, kNaN), 1.0);
}

TEST(GaitParams, Validation) {
  EXPECT_NO_THROW(validate_gait_params(GaitParams{}));
  EXPECT_THROW(validate_gait_params({0.0, 0.34, 0.06, -0.005}), std::invalid_argument);
  EXPECT_THROW(validate_gait_params({0.3, kNaN, 0.06, -0.005}), std::invalid_argument);
  EXPECT_THROW(validate_gait_params({0.3, 0.34, -0.06, -0.005}), std::invalid_argument);
  EXPECT_THROW(validate_gait_params({0.3, 0.34, 0.06, 0.01}), std::invalid_argument);
}

}  // namespace
}  // namespace stride::control
