#include "control/adaptive_s2s.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <tuple>

#include "control/hlip.hpp"

namespace stride::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

HlipModel paper_model() { return make_hlip_model(HlipParams{0.34, 0.3, 0.0, 9.81}); }

AdaptiveS2SParams with_gamma(double g) {
  AdaptiveS2SParams p;
  p.gamma = g * Eigen::Matrix4d::Identity();
  return p;
}

// A "true" robot S2S map: x_{k+1} = A x_k + B u_k + C.
struct TrueS2S {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
  Eigen::Vector2d C;
  Eigen::Vector2d step(const Eigen::Vector2d& x, double u) const { return A * x + B * u + C; }
};

TEST(AdaptiveS2S, StartsAtNominalAndResets) {
  const HlipModel m = paper_model();
  AdaptiveS2S est(m);
  EXPECT_EQ(est.A(), m.A);
  EXPECT_EQ(est.B(), m.B);
  EXPECT_EQ(est.C(), Eigen::Vector2d::Zero());
  EXPECT_EQ(est.Theta().topRows<2>(), m.A.transpose());
  EXPECT_TRUE(est.update(Eigen::Vector2d(0.03, 0.2), 0.06, Eigen::Vector2d(0.05, 0.3)));
  EXPECT_NE(est.C(), Eigen::Vector2d::Zero());
  EXPECT_EQ(est.accepted_updates(), 1);
  est.reset();
  EXPECT_EQ(est.A(), m.A);
  EXPECT_EQ(est.C(), Eigen::Vector2d::Zero());
  EXPECT_EQ(est.accepted_updates(), 0);
}

TEST(AdaptiveS2S, ConstructorRejectsBadParams) {
  const HlipModel m = paper_model();
  Eigen::Matrix2d a_nan = m.A;
  a_nan(0, 0) = kNaN;
  EXPECT_THROW(AdaptiveS2S(a_nan, m.B, Eigen::Vector2d::Zero(), {}), std::invalid_argument);
  AdaptiveS2SParams p;
  p.gamma(2, 2) = kInf;
  EXPECT_THROW(AdaptiveS2S(m, p), std::invalid_argument);
  p = {};
  p.max_abs_param = kNaN;
  EXPECT_THROW(AdaptiveS2S(m, p), std::invalid_argument);
  p.max_abs_param = 1.0;  // nominal A has entries ~13: out of the box from the start
  EXPECT_THROW(AdaptiveS2S(m, p), std::invalid_argument);
}

// With Gamma = I the law is an exact projection: the updated model reproduces the sample.
TEST(AdaptiveS2S, UnitGainInterpolatesTheSample) {
  AdaptiveS2S est(paper_model(), with_gamma(1.0));
  const Eigen::Vector2d x_prev(0.031, 0.25), x_now(0.027, 0.22);
  const double u_prev = 0.058;
  ASSERT_TRUE(est.update(x_prev, u_prev, x_now));
  EXPECT_NEAR((est.predict(x_prev, u_prev) - x_now).norm(), 0.0, 1e-13);
}

// Paper eq. (3) written out by hand for a non-diagonal Gamma.
TEST(AdaptiveS2S, MatchesPaperUpdateLaw) {
  const HlipModel m = paper_model();
  AdaptiveS2SParams p;
  p.gamma << 0.5, 0.1, 0.0, 0.0, 0.1, 0.4, 0.0, 0.0, 0.0, 0.0, 0.3, 0.05, 0.0, 0.0, 0.05, 0.6;
  AdaptiveS2S est(m, p);
  const Eigen::Vector2d x_prev(0.02, 0.3), x_now(0.04, 0.2);
  const double u_prev = 0.07;
  const ThetaMatrix before = est.Theta();
  est.update(x_prev, u_prev, x_now);
  const Eigen::Vector4d phi(x_prev(0), x_prev(1), u_prev, 1.0);
  const ThetaMatrix expected =
      before + p.gamma * phi * (x_now - before.transpose() * phi).transpose() / phi.dot(phi);
  EXPECT_NEAR((est.Theta() - expected).cwiseAbs().maxCoeff(), 0.0, 1e-15);
}

// (a) Identification: persistently exciting random samples (pre-impact states and steps drawn
// independently around the orbit, as after many different pushes) recover a known (A, B, C)
// that differs from the nominal start. The normalized law is slow on the A/B columns: the
// constant regressor dominates phi'phi while p ~ 0.05 m, so the information rate along p is ~1e-3
// per sample. A single closed-loop trajectory is far worse (its states hug the unstable
// eigenvector, information eigenvalue ~1e-5), which is why test (b) asserts u -> u*, not
// Theta -> Theta_true.
TEST(AdaptiveS2S, RecoversKnownModelFromExcitedData) {
  const HlipModel m = paper_model();
  TrueS2S truth;
  truth.A = m.A;
  truth.A(0, 1) *= 1.1;
  truth.A(1, 0) *= 0.9;
  truth.B = 0.85 * m.B;
  truth.C = Eigen::Vector2d(0.01, 0.05);
  const Eigen::Vector2d x_star_true = *fixed_point(truth.A, truth.B, truth.C, 0.06);

  for (const auto& [gamma, samples, tol] :
       {std::tuple{1.0, 40000, 1e-10}, std::tuple{0.4, 80000, 1e-8}}) {
    AdaptiveS2S est(m, with_gamma(gamma));
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < samples; ++k) {
      const Eigen::Vector2d x = x_star_true + Eigen::Vector2d(0.05 * unit(rng), 0.3 * unit(rng));
      const double u = 0.06 + 0.05 * unit(rng);
      ASSERT_TRUE(est.update(x, u, truth.step(x, u)));
    }
    EXPECT_NEAR((est.A() - truth.A).cwiseAbs().maxCoeff(), 0.0, tol) << "gamma " << gamma;
    EXPECT_NEAR((est.B() - truth.B).cwiseAbs().maxCoeff(), 0.0, tol) << "gamma " << gamma;
    EXPECT_NEAR((est.C() - truth.C).cwiseAbs().maxCoeff(), 0.0, tol) << "gamma " << gamma;
    EXPECT_EQ(est.rejected_updates(), 0);
  }
}

// (b) The paper's point: against a robot = nominal H-LIP + constant offset, the fixed H-LIP
// stepping controller settles on a wrong step length (speed error), the adaptive one on u*.
TEST(AdaptiveS2S, RemovesSteadyStateStepErrorThatFixedGainLeaves) {
  const HlipModel m = paper_model();
  const TrueS2S truth{m.A, m.B, Eigen::Vector2d(0.01, 0.05)};
  const P1Orbit p1 = p1_orbit(m, 0.2);
  const double u_star = p1.u_star_m;
  const Eigen::Vector2d x0 = p1.x_star + Eigen::Vector2d(0.005, -0.03);
  constexpr int kSteps = 60;

  // Fixed nominal controller.
  const Eigen::RowVector2d k_nom = analytic_deadbeat_gain(m);
  Eigen::Vector2d x = x0;
  double u_fixed = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    u_fixed = step_length(k_nom, x, p1.x_star, u_star);
    x = truth.step(x, u_fixed);
  }
  // Steady state: (I - A - BK)(x - x*) = C, u - u* = K (I - A - BK)^-1 C.
  const Eigen::Matrix2d i_cl = Eigen::Matrix2d::Identity() - m.A - m.B * k_nom;
  const double u_offset = (k_nom * i_cl.inverse() * truth.C).value();
  EXPECT_NEAR(u_fixed - u_star, u_offset, 1e-9);
  EXPECT_GT(std::abs(u_fixed - u_star), 1e-2);  // ~1.6 cm per step: a 0.05 m/s speed error

  // Adaptive controller (paper gain 0.4 I).
  AdaptiveS2S est(m, with_gamma(0.4));
  AdaptiveStepPlan plan{p1.x_star, k_nom, true, true};
  x = x0;
  double u_adaptive = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    plan = adaptive_step_plan(est, u_star, plan.x_star, plan.K);
    ASSERT_TRUE(plan.x_star_updated && plan.gain_updated);
    u_adaptive = step_length(plan.K, x, plan.x_star, u_star);
    const Eigen::Vector2d x_next = truth.step(x, u_adaptive);
    ASSERT_TRUE(est.update(x, u_adaptive, x_next));
    x = x_next;
  }
  EXPECT_LT(std::abs(u_adaptive - u_star), 1e-4);
  // And the state sits at the estimate's fixed point, which is a true periodic orbit.
  EXPECT_NEAR((truth.step(x, u_star) - x).norm(), 0.0, 1e-3);
}

// (c) Non-finite samples never enter the estimate.
TEST(AdaptiveS2S, RejectsNonFiniteData) {
  const HlipModel m = paper_model();
  AdaptiveS2S est(m);
  const ThetaMatrix before = est.Theta();
  const Eigen::Vector2d ok(0.03, 0.24);
  EXPECT_FALSE(est.update(Eigen::Vector2d(kNaN, 0.2), 0.06, ok));
  EXPECT_FALSE(est.update(ok, kNaN, ok));
  EXPECT_FALSE(est.update(ok, 0.06, Eigen::Vector2d(0.03, kInf)));
  EXPECT_FALSE(est.update(ok, 1e300, Eigen::Vector2d(1e300, 1e300)));  // overflows in the law
  EXPECT_EQ(est.Theta(), before);
  EXPECT_EQ(est.rejected_updates(), 4);
  EXPECT_EQ(est.accepted_updates(), 0);
  EXPECT_TRUE(est.update(ok, 0.06, ok));
  EXPECT_TRUE(est.Theta().allFinite());
}

TEST(AdaptiveS2S, ClipsToParameterBox) {
  const HlipModel m = paper_model();
  AdaptiveS2SParams p = with_gamma(1.0);
  p.max_abs_param = 20.0;
  AdaptiveS2S est(m, p);
  ASSERT_TRUE(est.update(Eigen::Vector2d(0.03, 0.24), 0.06, Eigen::Vector2d(5.0, -50.0)));
  EXPECT_LE(est.Theta().cwiseAbs().maxCoeff(), 20.0);
  EXPECT_EQ(est.clipped_updates(), 1);
}

TEST(FixedPoint, NominalIsP1AndSingularFails) {
  const HlipModel m = paper_model();
  const P1Orbit p1 = p1_orbit(m, 0.2);
  const auto x = fixed_point(m.A, m.B, Eigen::Vector2d::Zero(), p1.u_star_m);
  ASSERT_TRUE(x.has_value());
  EXPECT_NEAR((*x - p1.x_star).norm(), 0.0, 1e-12);
  const Eigen::Vector2d c(0.01, 0.05);
  const auto xc = fixed_point(m.A, m.B, c, p1.u_star_m);
  ASSERT_TRUE(xc.has_value());
  EXPECT_NEAR((m.A * *xc + m.B * p1.u_star_m + c - *xc).norm(), 0.0, 1e-12);

  EXPECT_FALSE(fixed_point(Eigen::Matrix2d::Identity(), m.B, c, 0.06).has_value());
  Eigen::Matrix2d a_unit_eig;  // eigenvalue exactly 1
  a_unit_eig << 1.0, 0.3, 0.0, 0.5;
  EXPECT_FALSE(fixed_point(a_unit_eig, m.B, c, 0.06).has_value());
  EXPECT_FALSE(fixed_point(m.A, m.B, c, kNaN).has_value());
}

TEST(AdaptiveStepPlan, KeepsPreviousOnDegenerateEstimate) {
  // Estimate with A = I (no fixed point) and B = 0 (uncontrollable).
  AdaptiveS2S est(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                  {});
  const Eigen::Vector2d x_prev(0.03, 0.24);
  const Eigen::RowVector2d k_prev(1.0, 0.2);
  const AdaptiveStepPlan plan = adaptive_step_plan(est, 0.06, x_prev, k_prev);
  EXPECT_FALSE(plan.x_star_updated);
  EXPECT_FALSE(plan.gain_updated);
  EXPECT_EQ(plan.x_star, x_prev);
  EXPECT_EQ(plan.K, k_prev);

  const HlipModel m = paper_model();
  const AdaptiveStepPlan nominal = adaptive_step_plan(AdaptiveS2S(m), 0.06, x_prev, k_prev);
  EXPECT_TRUE(nominal.x_star_updated && nominal.gain_updated);
  EXPECT_NEAR((nominal.K - analytic_deadbeat_gain(m)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((nominal.x_star - p1_orbit(m, 0.2).x_star).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace stride::control
