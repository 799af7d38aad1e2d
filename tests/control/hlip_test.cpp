#include "control/hlip.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace stride::control {
namespace {

constexpr int kR = static_cast<int>(Side::kRight);
constexpr int kL = static_cast<int>(Side::kLeft);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Paper §V walking parameters (z0 0.34 m, T 0.3 s, no DSP).
HlipModel paper_model(double t_dsp_s = 0.0) {
  return make_hlip_model(HlipParams{0.34, 0.3, t_dsp_s, 9.81});
}

// One H-LIP step integrated phase by phase: DSP (constant v), relabel to the new foot, SSP.
Eigen::Vector2d integrate_step(const HlipModel& m, const Eigen::Vector2d& x_pre, double u) {
  Eigen::Vector2d x = x_pre;
  x(0) += x(1) * m.params.t_dsp_s;
  x(0) -= u;
  return ssp_transition(m.lambda_per_s, m.params.t_ssp_s) * x;
}

TEST(HlipModel, RejectsBadParams) {
  EXPECT_THROW(make_hlip_model({0.0, 0.3, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({kNaN, 0.3, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, -0.3, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, 0.3, -0.01}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, 0.3, kNaN}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, 0.3, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(make_hlip_model({0.34, std::numeric_limits<double>::infinity(), 0.0}),
               std::invalid_argument);
  EXPECT_NO_THROW(make_hlip_model({0.34, 0.3, 0.0}));
}

// Walking notes, "Numbers at the paper's parameters".
TEST(HlipModel, PaperNumbers) {
  const HlipModel m = paper_model();
  EXPECT_NEAR(m.lambda_per_s, 5.3715, 1e-4);
  EXPECT_NEAR(m.sigma1_per_s, 8.0505, 1e-4);
  EXPECT_NEAR(m.sigma2_per_s, m.lambda_per_s * std::tanh(m.lambda_per_s * 0.15), 1e-12);
  EXPECT_NEAR(m.sigma2_per_s, 3.5840, 1e-4);
  EXPECT_DOUBLE_EQ(m.step_period_s, 0.3);

  const Eigen::RowVector2d k = analytic_deadbeat_gain(m);
  EXPECT_DOUBLE_EQ(k(0), 1.0);
  EXPECT_NEAR(k(1), 0.2016, 1e-4);
  const auto kdb = deadbeat_gain(m.A, m.B);
  ASSERT_TRUE(kdb.has_value());
  EXPECT_NEAR((*kdb - k).cwiseAbs().maxCoeff(), 0.0, 1e-12);

  const P1Orbit p1 = p1_orbit(m, 0.2);
  EXPECT_NEAR(p1.u_star_m, 0.06, 1e-15);
  EXPECT_NEAR(p1.x_star(0), 0.03, 1e-12);
  EXPECT_NEAR(p1.x_star(1), 0.2415, 1e-4);
}

// stride-upstream.md §5.4 "(computed)" values for the upstream YAML (T_ssp 0.4 s).
TEST(HlipModel, UpstreamYamlNumbers) {
  const HlipModel m = make_hlip_model({0.34, 0.4, 0.0});
  Eigen::Matrix2d a_ref;
  a_ref << 4.3447, 0.7871, 22.711, 4.3447;
  EXPECT_NEAR((m.A - a_ref).cwiseAbs().maxCoeff(), 0.0, 1e-3);
  EXPECT_NEAR(m.B(0), -4.3447, 1e-4);
  EXPECT_NEAR(m.B(1), -22.711, 1e-3);
  EXPECT_NEAR(m.sigma1_per_s, 6.790, 1e-3);
  EXPECT_NEAR(m.sigma2_per_s, 4.249, 1e-3);
  EXPECT_NEAR(analytic_deadbeat_gain(m)(1), 0.1913, 1e-4);
  const P1Orbit p1 = p1_orbit(m, 0.2);
  EXPECT_NEAR(p1.x_star(0), 0.04, 1e-12);
  EXPECT_NEAR(p1.x_star(1), 0.2716, 1e-4);
}

TEST(HlipModel, MatrixConventionMatchesPhaseByPhaseIntegration) {
  for (double t_dsp : {0.0, 0.05, 0.1}) {
    const HlipModel m = paper_model(t_dsp);
    const Eigen::Vector2d x(0.04, 0.3);
    const double u = 0.07;
    EXPECT_NEAR((m.A * x + m.B * u - integrate_step(m, x, u)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(m.A.determinant(), 1.0, 1e-12);  // LIP and DSP flows are area-preserving
    EXPECT_DOUBLE_EQ(m.step_period_s, 0.3 + t_dsp);
  }
}

TEST(SspTransition, IsTheLipFlow) {
  const double lambda = 5.3715;
  const Eigen::Matrix2d a = ssp_transition(lambda, 0.12);
  const Eigen::Matrix2d b = ssp_transition(lambda, 0.07);
  EXPECT_NEAR((a * b - ssp_transition(lambda, 0.19)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ssp_transition(lambda, -0.12) * a - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ssp_transition(lambda, 0.0) - Eigen::Matrix2d::Identity()).norm(), 0.0, 0.0);
  // d/dt [p, v] = [v, lambda^2 p], checked by a central difference.
  const Eigen::Vector2d x0(0.02, -0.1);
  const double h = 1e-6;
  const Eigen::Vector2d xdot =
      (ssp_transition(lambda, 0.1 + h) * x0 - ssp_transition(lambda, 0.1 - h) * x0) / (2 * h);
  const Eigen::Vector2d x = ssp_transition(lambda, 0.1) * x0;
  EXPECT_NEAR(xdot(0), x(1), 1e-7);
  EXPECT_NEAR(xdot(1), lambda * lambda * x(0), 1e-6);
  // Degenerate lambda -> free flight at constant velocity, no 0/0.
  const Eigen::Matrix2d free = ssp_transition(0.0, 0.3);
  EXPECT_DOUBLE_EQ(free(0, 1), 0.3);
  EXPECT_TRUE(free.allFinite());
}

TEST(PredictPreImpact, UsesRemainingTimeClamped) {
  const HlipModel m = paper_model();
  const Eigen::Vector2d x(-0.03, 0.25);
  const Eigen::Matrix2d full = ssp_transition(m.lambda_per_s, 0.3);
  EXPECT_NEAR((predict_pre_impact(m, x, 0.0) - full * x).norm(), 0.0, 1e-15);
  EXPECT_NEAR((predict_pre_impact(m, x, 0.1) - ssp_transition(m.lambda_per_s, 0.2) * x).norm(), 0.0,
              1e-15);
  EXPECT_EQ(predict_pre_impact(m, x, 0.3), x);
  EXPECT_EQ(predict_pre_impact(m, x, 0.5), x);  // overrun: the state is already "pre-impact"
  EXPECT_EQ(predict_pre_impact(m, x, kNaN), x);
  EXPECT_NEAR((predict_pre_impact(m, x, -1.0) - full * x).norm(), 0.0, 1e-15);
  // The P1 post-impact state predicts exactly the P1 pre-impact state.
  const P1Orbit p1 = p1_orbit(m, 0.2);
  const Eigen::Vector2d x_plus(p1.x_star(0) - p1.u_star_m, p1.x_star(1));
  EXPECT_NEAR((predict_pre_impact(m, x_plus, 0.0) - p1.x_star).norm(), 0.0, 1e-12);
}

TEST(P1Orbit, FixedPointAndClosedForm) {
  for (double t_dsp : {0.0, 0.05, 0.1}) {
    const HlipModel m = paper_model(t_dsp);
    for (double v : {-0.1, 0.0, 0.2, 0.5}) {
      const P1Orbit p1 = p1_orbit(m, v);
      EXPECT_DOUBLE_EQ(p1.u_star_m, v * (0.3 + t_dsp));
      EXPECT_NEAR((m.A * p1.x_star + m.B * p1.u_star_m - p1.x_star).norm(), 0.0, 1e-12);
      const double p = p1.u_star_m / (2.0 + t_dsp * m.sigma1_per_s);
      EXPECT_NEAR(p1.x_star(0), p, 1e-12);
      EXPECT_NEAR(p1.x_star(1), m.sigma1_per_s * p, 1e-12);
    }
  }
}

TEST(P2Orbit, PaperNumbers) {
  const HlipModel m = paper_model();
  const P2Orbit p2 = p2_orbit(m, 0.2, 0.05);
  EXPECT_DOUBLE_EQ(p2.u_m[kL], 0.05);
  EXPECT_NEAR(p2.u_m[kR], 0.07, 1e-15);
  // With no DSP each pre-impact position is half of the step taken at that impact.
  EXPECT_NEAR(p2.x_star[kL](0), 0.025, 1e-12);
  EXPECT_NEAR(p2.x_star[kR](0), 0.035, 1e-12);
  // v_s = sigma1 v T / 2 + sigma2 (u_s - u_other) / 4 (derived for t_dsp = 0).
  EXPECT_NEAR(p2.x_star[kL](1), 0.2415 - 0.0179, 1e-4);
  EXPECT_NEAR(p2.x_star[kR](1), 0.2415 + 0.0179, 1e-4);
}

TEST(P2Orbit, TwoPeriodicAndConsistent) {
  for (double t_dsp : {0.0, 0.05, 0.1}) {
    const HlipModel m = paper_model(t_dsp);
    for (double v : {0.0, 0.2, 0.35}) {
      for (double u_left : {0.0, 0.04, 0.1}) {
        const P2Orbit p2 = p2_orbit(m, v, u_left);
        const double T = m.step_period_s;
        EXPECT_NEAR(p2.u_m[kL] + p2.u_m[kR], 2.0 * v * T, 1e-15);
        // Right stance ends at x_R, steps u_R; left stance ends at x_L, steps u_L.
        const Eigen::Vector2d x_l = m.A * p2.x_star[kR] + m.B * p2.u_m[kR];
        const Eigen::Vector2d x_r = m.A * x_l + m.B * p2.u_m[kL];
        EXPECT_NEAR((x_l - p2.x_star[kL]).norm(), 0.0, 1e-12);
        EXPECT_NEAR((x_r - p2.x_star[kR]).norm(), 0.0, 1e-12);
        EXPECT_NEAR((integrate_step(m, x_l, p2.u_m[kL]) - p2.x_star[kR]).norm(), 0.0, 1e-12);

        // Xiong / upstream §5.4 closed form. It holds for every t_dsp in this convention (DSP
        // after the pre-impact instant), with p using the SAME stance's step (upstream's left
        // target negated u, one of the reasons its P2 never worked).
        const double lam = m.lambda_per_s;
        const double sech = 1.0 / std::cosh(lam * m.params.t_ssp_s / 2.0);
        const double d2 =
            lam * lam * sech * sech * T * v / (lam * lam * t_dsp + 2.0 * m.sigma2_per_s);
        for (int s : {kR, kL}) {
          const Eigen::Vector2d& x = p2.x_star[s];
          EXPECT_NEAR(x(1), m.sigma2_per_s * x(0) + d2, 1e-12) << "t_dsp " << t_dsp;
          EXPECT_NEAR(x(0), (p2.u_m[s] - t_dsp * d2) / (2.0 + t_dsp * m.sigma2_per_s), 1e-12);
        }
      }
    }
  }
}

TEST(P2Orbit, SymmetricStepsAreP1) {
  for (double t_dsp : {0.0, 0.1}) {
    const HlipModel m = paper_model(t_dsp);
    const P1Orbit p1 = p1_orbit(m, 0.2);
    const P2Orbit p2 = p2_orbit(m, 0.2, p1.u_star_m);
    for (int s : {kR, kL}) {
      EXPECT_NEAR(p2.u_m[s], p1.u_star_m, 1e-15);
      EXPECT_NEAR((p2.x_star[s] - p1.x_star).norm(), 0.0, 1e-12);
    }
  }
}

TEST(DeadbeatGain, NilpotentAndAnalyticForNominal) {
  for (double t_ssp : {0.25, 0.3, 0.4}) {
    for (double t_dsp : {0.0, 0.05, 0.1}) {
      const HlipModel m = make_hlip_model({0.34, t_ssp, t_dsp});
      const auto k = deadbeat_gain(m.A, m.B);
      ASSERT_TRUE(k.has_value());
      const Eigen::Matrix2d cl = m.A + m.B * *k;
      EXPECT_NEAR((cl * cl).cwiseAbs().maxCoeff(), 0.0, 1e-10);
      EXPECT_NEAR((*k - analytic_deadbeat_gain(m)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
      EXPECT_NEAR(analytic_deadbeat_gain(m)(1),
                  t_dsp + 1.0 / (m.lambda_per_s * std::tanh(m.lambda_per_s * t_ssp)), 1e-15);
    }
  }
}

TEST(DeadbeatGain, AnyControllablePair) {
  Eigen::Matrix2d a;
  a << 0.3, -1.2, 2.5, 0.9;
  const Eigen::Vector2d b(0.4, -0.7);
  const auto k = deadbeat_gain(a, b);
  ASSERT_TRUE(k.has_value());
  const Eigen::Matrix2d cl = a + b * *k;
  EXPECT_NEAR((cl * cl).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(spectral_radius(cl), 0.0, 1e-6);  // nilpotent: eigenvalues ~ sqrt(rounding)
}

TEST(DeadbeatGain, ReportsUncontrollable) {
  const HlipModel m = paper_model();
  EXPECT_FALSE(deadbeat_gain(m.A, Eigen::Vector2d::Zero()).has_value());
  // B along an eigenvector of A: the other mode is unreachable.
  Eigen::EigenSolver<Eigen::Matrix2d> es(m.A);
  const Eigen::Vector2d eigvec = es.eigenvectors().col(0).real();
  EXPECT_FALSE(deadbeat_gain(m.A, eigvec).has_value());
  EXPECT_FALSE(deadbeat_gain(m.A, 1e6 * eigvec).has_value());  // relative test: scale-free
  EXPECT_FALSE(deadbeat_gain(Eigen::Matrix2d::Identity(), m.B).has_value());
  Eigen::Matrix2d a_nan = m.A;
  a_nan(1, 0) = kNaN;
  EXPECT_FALSE(deadbeat_gain(a_nan, m.B).has_value());
  // Tiny but well-conditioned B is still controllable.
  EXPECT_TRUE(deadbeat_gain(m.A, 1e-9 * m.B).has_value());
}

TEST(LqrGain, StabilizesAndSolvesRiccati) {
  const HlipModel m = paper_model();
  const Eigen::Matrix2d q = Eigen::Vector2d(1.0, 0.1).asDiagonal();
  const double r = 0.5;
  const LqrResult lqr = lqr_gain(m.A, m.B, q, r);
  ASSERT_EQ(lqr.status, LqrStatus::kConverged);
  EXPECT_GT(lqr.iterations, 1);
  EXPECT_LT(spectral_radius(m.A + m.B * lqr.K), 1.0);

  const Eigen::Matrix2d& p = lqr.P;
  const double s = r + m.B.dot(p * m.B);
  const Eigen::Matrix2d residual = m.A.transpose() * p * m.A - p + q -
                                   (m.A.transpose() * p * m.B) * (m.B.transpose() * p * m.A) / s;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * p.cwiseAbs().maxCoeff());
  EXPECT_NEAR((lqr.K + (m.B.transpose() * p * m.A) / s).norm(), 0.0, 1e-12);
}

// LQR is optimal: its cost x0'Px0 never exceeds the deadbeat law's cost, which is a finite sum
// because deadbeat reaches the origin in two steps. With cheap control the gap closes (deadbeat
// is the minimum-time law; with Q weighting only the velocity the cheap-control LQR IS deadbeat).
TEST(LqrGain, NoWorseThanDeadbeatAndCheapControlLimit) {
  const HlipModel m = paper_model();
  const Eigen::RowVector2d kdb = *deadbeat_gain(m.A, m.B);
  auto deadbeat_cost = [&](const Eigen::Matrix2d& q, double r, const Eigen::Vector2d& x0) {
    double cost = 0.0;
    Eigen::Vector2d x = x0;
    for (int k = 0; k < 2; ++k) {
      const double u = (kdb * x).value();
      cost += x.dot(q * x) + r * u * u;
      x = m.A * x + m.B * u;
    }
    return cost;
  };
  const Eigen::Matrix2d q = Eigen::Matrix2d::Identity();
  for (double r : {1.0, 1e-2, 1e-4}) {
    const LqrResult lqr = lqr_gain(m.A, m.B, q, r);
    ASSERT_EQ(lqr.status, LqrStatus::kConverged);
    for (const Eigen::Vector2d& x0 :
         {Eigen::Vector2d(0.01, 0.0), Eigen::Vector2d(0.0, 0.1), Eigen::Vector2d(-0.02, 0.05)}) {
      EXPECT_LE(x0.dot(lqr.P * x0), deadbeat_cost(q, r, x0) * (1.0 + 1e-9));
    }
  }
  // Weighting only v: the first step can zero v (u is free and cheap), the next zeroes p too,
  // so the cheap-control limit is exactly the deadbeat gain.
  const Eigen::Matrix2d q_v = Eigen::Vector2d(0.0, 1.0).asDiagonal();
  const LqrResult cheap = lqr_gain(m.A, m.B, q_v, 1e-10);
  ASSERT_EQ(cheap.status, LqrStatus::kConverged);
  EXPECT_NEAR((cheap.K - kdb).cwiseAbs().maxCoeff(), 0.0, 1e-4);
  EXPECT_LT(spectral_radius(m.A + m.B * cheap.K), 1e-2);
}

TEST(LqrGain, ReportsBadInput) {
  const HlipModel m = paper_model();
  const Eigen::Matrix2d q = Eigen::Matrix2d::Identity();
  EXPECT_EQ(lqr_gain(m.A, m.B, q, 0.0).status, LqrStatus::kInvalidInput);
  EXPECT_EQ(lqr_gain(m.A, m.B, q, kNaN).status, LqrStatus::kInvalidInput);
  EXPECT_EQ(lqr_gain(m.A, m.B, -q, 1.0).status, LqrStatus::kInvalidInput);
  Eigen::Matrix2d q_asym = q;
  q_asym(0, 1) = 0.5;
  EXPECT_EQ(lqr_gain(m.A, m.B, q_asym, 1.0).status, LqrStatus::kInvalidInput);
  EXPECT_EQ(lqr_gain(m.A, m.B, q, 1.0, {1e-12, 0}).status, LqrStatus::kInvalidInput);
  EXPECT_EQ(lqr_gain(m.A, m.B, q, 1.0, {1e-12, 2}).status, LqrStatus::kMaxIterations);
  // Unstabilizable: the unstable mode is not actuated, P grows without bound.
  EXPECT_NE(lqr_gain(m.A, Eigen::Vector2d::Zero(), q, 1.0).status, LqrStatus::kConverged);
}

// Upstream hard-codes K = [0.8, 0.04] (stride-upstream.md §5.4). On the nominal H-LIP of its own
// YAML (z0 0.34 m, T_ssp 0.4 s) A + BK has an eigenvalue 4.26: every step error grows 4x.
TEST(UpstreamGain, IsUnstable) {
  const HlipModel m = make_hlip_model({0.34, 0.4, 0.0});
  const Eigen::RowVector2d k_upstream(0.8, 0.04);
  Eigen::EigenSolver<Eigen::Matrix2d> es(m.A + m.B * k_upstream);
  double big = std::abs(es.eigenvalues()(0));
  double small = std::abs(es.eigenvalues()(1));
  if (big < small) std::swap(big, small);
  EXPECT_NEAR(big, 4.258, 2e-3);
  EXPECT_NEAR(small, 0.047, 1e-3);
  EXPECT_NEAR(spectral_radius(m.A + m.B * k_upstream), big, 1e-9);
  // And at the paper's T = 0.3 s it is no better.
  const HlipModel m3 = paper_model();
  EXPECT_GT(spectral_radius(m3.A + m3.B * k_upstream), 1.0);
}

TEST(SpectralRadius, MatchesEigenSolver) {
  Eigen::Matrix2d rot;
  rot << 0.0, -0.5, 0.5, 0.0;  // complex pair +-0.5i
  EXPECT_NEAR(spectral_radius(rot), 0.5, 1e-15);
  Eigen::Matrix2d d = Eigen::Vector2d(-3.0, 2.0).asDiagonal();
  EXPECT_NEAR(spectral_radius(d), 3.0, 1e-15);
}

TEST(StepLength, AffineLaw) {
  const Eigen::RowVector2d k(1.0, 0.2);
  const Eigen::Vector2d x_star(0.03, 0.24);
  EXPECT_DOUBLE_EQ(step_length(k, x_star, x_star, 0.06), 0.06);
  EXPECT_NEAR(step_length(k, Eigen::Vector2d(0.04, 0.34), x_star, 0.06), 0.06 + 0.01 + 0.02, 1e-15);
}

// The step law with a per-tick prediction (walking notes item 2) finishes a perturbed step on
// the P1 orbit under the nominal H-LIP: the deadbeat gain removes the error in two steps.
TEST(StepLaw, DeadbeatConvergesInTwoSteps) {
  const HlipModel m = paper_model();
  const P1Orbit p1 = p1_orbit(m, 0.2);
  const Eigen::RowVector2d k = analytic_deadbeat_gain(m);
  Eigen::Vector2d x = p1.x_star + Eigen::Vector2d(0.01, -0.08);
  for (int step = 0; step < 2; ++step) {
    x = m.A * x + m.B * step_length(k, x, p1.x_star, p1.u_star_m);
  }
  EXPECT_NEAR((x - p1.x_star).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace stride::control
