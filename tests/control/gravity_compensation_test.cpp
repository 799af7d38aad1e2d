// Gravity compensation (paper eq. 10): at a static pose the joint torques and contact forces
// must balance gravity as the dynamics (model::compute_dynamics, itself checked against MuJoCo
// in model_test) define it: g(q) = B tau + sum_f J_f^T F_f.
#include "control/gravity_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "control/ik.hpp"
#include "model/planar_model.hpp"
#include "model/robot_description.hpp"

namespace stride::control {
namespace {

using model::Vector7;

class GravityCompensationTest : public ::testing::Test {
 protected:
  /// q = [x, z, pitch, r_hip, r_knee, l_hip, l_knee] at the boom-axis height that puts the
  /// lower foot's contact point on the ground (z = 0); the other foot may be off the ground.
  Vector7 Pose(double pitch, double r_hip, double r_knee, double l_hip, double l_knee) {
    Vector7 q;
    q << 0.3, 0.0, pitch, r_hip, r_knee, l_hip, l_knee;
    model::forward_kinematics(planar, q, data);
    q[model::kDofZ] = -std::min(data.foot_contact_m[0].y(), data.foot_contact_m[1].y());
    return q;
  }

  /// The standing pose of the walking controller, solved with the IK: right foot the stance
  /// foot, left foot `spacing` ahead of it on the ground, COM midway between them at 0.34 m.
  Vector7 DoubleStancePose(double spacing = 0.1) {
    Output5 y;
    y << 0.5 * spacing, 0.34, spacing, 0.0, 0.05;
    Vector7 seed;
    seed << 0.0, 0.0, 0.05, -0.4, 0.8, -0.4, 0.8;
    IkParams ik;
    ik.max_iterations = 50;
    ik.tolerance = 1e-12;
    const IkResult r = solve_ik(planar, robot, Side::kRight, y, Output5::Zero(), seed, ik, work);
    EXPECT_TRUE(r.ok) << "IK error " << r.error;
    Vector7 q = r.q;
    model::forward_kinematics(planar, q, data);
    q[model::kDofX] = 0.3;
    q[model::kDofZ] = -data.foot_contact_m[0].y();
    return q;
  }

  /// g(q) from the full dynamics (independent of the solver's own g computation).
  Vector7 Gravity(const Vector7& q) {
    model::compute_dynamics(planar, q, Vector7::Zero(), dyn);
    return dyn.gravity;
  }

  /// g - B tau - sum_f J_f^T F_f for a solution, with the Jacobians at q.
  Vector7 Imbalance(const Vector7& q, const GravityCompensation& gc) {
    model::compute_jacobians(planar, q, Vector7::Zero(), data);
    Vector7 r = Gravity(q);
    for (int j = 0; j < kNumJoints; ++j) r[model::dof_of_joint(j)] -= gc.tau_Nm[j];
    for (int s = 0; s < 2; ++s) r -= data.foot_jacobian[s].transpose() * gc.force_N[s];
    return r;
  }

  double Weight() const { return planar.total_mass_kg * planar.gravity_mps2; }

  model::RobotDescription robot =
      model::load_robot_description(STRIDE_CONFIG_DIR "/robot/stride.yaml");
  model::PlanarModel planar = model::make_planar_model(robot, 9.81);
  model::ModelData data, dyn, work;
};

// Double stance, feet apart: 4 torques + 4 force components for 7 equations, so gravity is
// balanced exactly and the ground carries the whole weight.
TEST_F(GravityCompensationTest, DoubleStanceBalancesGravityExactly) {
  const Vector7 q = DoubleStancePose();
  model::forward_kinematics(planar, q, data);
  ASSERT_NEAR(data.foot_contact_m[0].y(), 0.0, 1e-9);
  ASSERT_NEAR(data.foot_contact_m[1].y(), 0.0, 1e-9);
  ASSERT_GT(data.foot_contact_m[1].x() - data.foot_contact_m[0].x(), 0.05) << "feet apart";
  ASSERT_NEAR(data.com_m.x(), 0.5 * (data.foot_contact_m[0].x() + data.foot_contact_m[1].x()),
              1e-6);

  const GravityCompensation gc = gravity_compensation(planar, q, true, true, work);
  EXPECT_LT(gc.residual, 1e-9);
  const Vector7 r = Imbalance(q, gc);
  EXPECT_LT(r.norm(), 1e-9) << r.transpose();
  EXPECT_NEAR(gc.force_N[0].y() + gc.force_N[1].y(), Weight(), 1e-9);
  EXPECT_NEAR(gc.force_N[0].x() + gc.force_N[1].x(), 0.0, 1e-9);
  for (double tau : gc.tau_Nm) EXPECT_TRUE(std::isfinite(tau));
  // Torques a 0.8 kg leg could plausibly need, not a degenerate huge-internal-force solution.
  for (double tau : gc.tau_Nm) EXPECT_LT(std::abs(tau), 3.0);
  // COM midway between level feet: moment balance about the COM splits the weight evenly (the
  // horizontal forces are equal and opposite at the same height), and the internal force the
  // minimum-torque solution uses stays inside the friction cone: a physically feasible stance.
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(gc.force_N[f].y(), 0.5 * Weight(), 1e-6) << "foot " << f;
    EXPECT_LT(std::abs(gc.force_N[f].x()), robot.foot_friction * gc.force_N[f].y()) << f;
  }
}

// Single stance: 6 unknowns for 7 equations. The joints can always be balanced (B spans the joint
// rows), so whatever is left over lies only in the unactuated base rows (x, z, pitch).
TEST_F(GravityCompensationTest, SingleStanceResidualOnlyInUnactuatedRows) {
  const Vector7 q = Pose(0.1, -0.6, 0.6, 0.3, 1.2);
  for (const Side stance : {Side::kRight, Side::kLeft}) {
    SCOPED_TRACE(std::string(name(stance)));
    const bool right = stance == Side::kRight;
    const GravityCompensation gc = gravity_compensation(planar, q, right, !right, work);
    const Vector7 r = Imbalance(q, gc);
    EXPECT_LT(r.tail<kNumJoints>().norm(), 1e-9) << r.transpose();
    EXPECT_NEAR(gc.residual, r.head<3>().norm(), 1e-9);
    EXPECT_TRUE(gc.force_N[static_cast<int>(other(stance))].isZero());
    // This pose has the COM well off the stance foot: some moment is unbalanced.
    model::forward_kinematics(planar, q, data);
    const double offset = data.com_m.x() - data.foot_contact_m[static_cast<int>(stance)].x();
    ASSERT_GT(std::abs(offset), 0.01);
    EXPECT_GT(gc.residual, 1e-3);
  }
}

// Single stance with the COM exactly over the stance contact point is a static equilibrium:
// the residual vanishes and the stance foot carries the weight vertically.
TEST_F(GravityCompensationTest, SingleStanceWithComOverFootBalancesExactly) {
  // Bisect the stance hip angle until COM x equals the right contact point's x.
  auto com_offset = [&](double hip) {
    const Vector7 q = Pose(0.0, hip, 0.8, -0.4, 1.2);
    model::forward_kinematics(planar, q, data);
    return data.com_m.x() - data.foot_contact_m[0].x();
  };
  double lo = -1.0, hi = 0.6;
  ASSERT_LT(com_offset(lo) * com_offset(hi), 0.0) << "bracket does not contain a balance point";
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (com_offset(mid) * com_offset(lo) > 0.0 ? lo : hi) = mid;
  }
  const Vector7 q = Pose(0.0, 0.5 * (lo + hi), 0.8, -0.4, 1.2);
  const GravityCompensation gc = gravity_compensation(planar, q, true, false, work);
  EXPECT_LT(gc.residual, 1e-8);
  EXPECT_NEAR(gc.force_N[0].y(), Weight(), 1e-8);
  EXPECT_NEAR(gc.force_N[0].x(), 0.0, 1e-8);
  EXPECT_LT(Imbalance(q, gc).norm(), 1e-8);
}

// No foot down: the base is carried, and each joint holds exactly its own row of g(q).
TEST_F(GravityCompensationTest, NoContactTorquesEqualJointRowsOfGravity) {
  const Vector7 q = Pose(-0.2, 0.4, 0.3, -0.7, 1.4);
  const GravityCompensation gc = gravity_compensation(planar, q, false, false, work);
  const Vector7 g = Gravity(q);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(gc.tau_Nm[j], g[model::dof_of_joint(j)], 1e-12) << kJointNames[j];
  }
  EXPECT_TRUE(gc.force_N[0].isZero());
  EXPECT_TRUE(gc.force_N[1].isZero());
  // Straight hanging legs are a gravity equilibrium of the joints only if the COMs line up: at a
  // bent pose the hip torques are non-zero, so this test cannot pass with tau = 0.
  EXPECT_GT(std::abs(gc.tau_Nm[kRightHip]) + std::abs(gc.tau_Nm[kLeftHip]), 0.05);
}

// The result does not depend on where the boom axis is along the track (x drops out of g).
TEST_F(GravityCompensationTest, IndependentOfBasePosition) {
  Vector7 q = DoubleStancePose();
  const GravityCompensation a = gravity_compensation(planar, q, true, true, work);
  q[model::kDofX] += 1.7;
  const GravityCompensation b = gravity_compensation(planar, q, true, true, work);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(a.tau_Nm[j], b.tau_Nm[j], 1e-9);
}

}  // namespace
}  // namespace stride::control
