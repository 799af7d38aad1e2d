#include "control/ik.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "model/robot_description.hpp"

namespace stride::control {
namespace {

class IkTest : public ::testing::Test {
 protected:
  model::RobotDescription robot =
      model::load_robot_description(STRIDE_CONFIG_DIR "/robot/stride.yaml");
  model::PlanarModel planar = model::make_planar_model(robot);
  model::ModelData data, work;
};

// IK(FK(q)) = q: outputs computed from random bent-knee configurations are solved back exactly,
// from a seed that is off by up to 0.15 rad per joint.
TEST_F(IkTest, RoundTripFromFk) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> hip(-0.8, 0.8), knee(0.3, 1.5), off(-0.15, 0.15),
      pitch(-0.3, 0.3);
  IkParams params;
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    model::Vector7 q = model::Vector7::Zero();
    q << 0.0, 0.0, pitch(rng), hip(rng), knee(rng), hip(rng), knee(rng);
    model::compute_jacobians(planar, q, model::Vector7::Zero(), data);
    const Side stance = trial % 2 ? Side::kLeft : Side::kRight;
    Output5 y;
    Eigen::Matrix<double, kNumOutputs, model::kNq> J;
    walking_outputs(data, stance, y, J);
    model::Vector7 seed = q;
    for (int i = 2; i < 7; ++i) seed[i] += off(rng);
    const Output5 yd = Output5::Constant(0.1);
    params.tolerance = 1e-11;
    const IkResult r = solve_ik(planar, robot, stance, y, yd, seed, params, work);
    ASSERT_TRUE(r.ok) << "trial " << trial << " error " << r.error;
    EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 1e-9);
    // Velocities: J_y qd = yd.
    model::compute_jacobians(planar, r.q, model::Vector7::Zero(), data);
    walking_outputs(data, stance, y, J);
    EXPECT_LT((J * r.qd - yd).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LE(r.iterations, params.max_iterations);
    ++solved;
  }
  EXPECT_EQ(solved, 200);
}

// From straight legs (a singular J_y), the damped step still reaches a bent-knee standing pose.
TEST_F(IkTest, LeavesTheStraightLegSingularity) {
  Output5 y_des;
  y_des << 0.0, 0.34, 0.0, 0.0, 0.0;
  IkParams params;
  params.max_iterations = 30;
  const IkResult r = solve_ik(planar, robot, Side::kRight, y_des, Output5::Zero(),
                              model::Vector7::Zero(), params, work);
  EXPECT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.within_limits);
}

// An unreachable target (COM 1 m above the foot) is reported as a failure, not hidden.
TEST_F(IkTest, UnreachableTargetIsReported) {
  Output5 y_des;
  y_des << 0.0, 1.0, 0.0, 0.0, 0.0;
  model::Vector7 seed = model::Vector7::Zero();
  seed << 0, 0, 0, -0.3, 0.6, -0.3, 0.6;
  const IkResult r = solve_ik(planar, robot, Side::kRight, y_des, Output5::Zero(), seed, {}, work);
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.error, 0.1);
}

// The solver returns its best iterate, not its last: with a budget of n iterations the reported
// error never exceeds the one reported with fewer, and it is the error at the returned q.
// Unreachable targets make the damped, step-limited iteration overshoot and climb, so a
// last-iterate solver fails this for some n.
TEST_F(IkTest, ReturnsTheBestIterate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-0.4, 0.4), z(0.1, 0.7), pitch(-0.6, 0.6);
  for (int trial = 0; trial < 40; ++trial) {
    Output5 y_des;
    y_des << x(rng), z(rng), x(rng), z(rng) - 0.3, pitch(rng);
    model::Vector7 seed = model::Vector7::Zero();
    seed << 0, 0, 0, -0.3, 0.6, -0.3, 0.6;
    IkParams params;
    params.tolerance = 1e-12;
    double previous = std::numeric_limits<double>::infinity();
    for (int n = 0; n <= 25; ++n) {
      params.max_iterations = n;
      const IkResult r =
          solve_ik(planar, robot, Side::kRight, y_des, Output5::Zero(), seed, params, work);
      ASSERT_LE(r.error, previous + 1e-15) << "trial " << trial << " budget " << n;
      model::compute_jacobians(planar, r.q, model::Vector7::Zero(), data);
      Output5 y;
      Eigen::Matrix<double, kNumOutputs, model::kNq> J;
      walking_outputs(data, Side::kRight, y, J);
      EXPECT_NEAR((y - y_des).cwiseAbs().maxCoeff(), r.error, 1e-12);
      previous = r.error;
    }
  }
}

}  // namespace
}  // namespace stride::control
