#include "control/ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace stride::control {

using Jy = Eigen::Matrix<double, kNumOutputs, model::kNq>;
using Square5 = Eigen::Matrix<double, kNumOutputs, kNumOutputs>;

void walking_outputs(const model::ModelData& d, Side stance, Output5& y, Jy& J) {
  const int st = static_cast<int>(stance);
  const int sw = 1 - st;
  const Eigen::Vector2d com = d.com_m - d.foot_contact_m[st];
  const Eigen::Vector2d swing = d.foot_contact_m[sw] - d.foot_contact_m[st];
  y << com[0], com[1], swing[0], swing[1], d.pelvis_angle_rad;  // (x, z) pairs
  J.topRows<2>() = d.com_jacobian - d.foot_jacobian[st];
  J.middleRows<2>(2) = d.foot_jacobian[sw] - d.foot_jacobian[st];
  J.row(4) = d.pitch_jacobian;
}

IkResult solve_ik(const model::PlanarModel& model, const model::RobotDescription& robot,
                  Side stance, const Output5& y_des, const Output5& yd_des,
                  const model::Vector7& seed, const IkParams& params, model::ModelData& work) {
  IkResult r;
  model::Vector7 q = seed;
  q[model::kDofX] = 0.0;
  q[model::kDofZ] = 0.0;
  const model::Vector7 zero = model::Vector7::Zero();
  Output5 y;
  Jy J;
  Square5 Js;
  Eigen::PartialPivLU<Square5> lu;
  double err = 0.0;
  // Damped steps near a singularity or a bad seed can climb; the best iterate is what we return.
  model::Vector7 q_best = q;
  double err_best = std::numeric_limits<double>::infinity();
  bool best_is_last = true;
  for (int it = 0;; ++it) {
    model::compute_jacobians(model, q, zero, work);
    walking_outputs(work, stance, y, J);
    const Output5 e = y - y_des;
    err = e.cwiseAbs().maxCoeff();
    best_is_last = std::isfinite(err) && err < err_best;
    if (best_is_last) {
      err_best = err;
      q_best = q;
    }
    Js = J.rightCols<kNumOutputs>();
    r.iterations = it;
    if (!std::isfinite(err) || err <= params.tolerance || it >= params.max_iterations) break;
    // Damped (Levenberg-Marquardt) Newton step: Jᵀ (J Jᵀ + mu² I)⁻¹ e. With mu small this is
    // the Newton-Raphson step wherever J_y is well conditioned.
    const Square5 JJt = Js * Js.transpose() + params.damping * params.damping * Square5::Identity();
    Output5 step = Js.transpose() * JJt.ldlt().solve(e);
    const double max_step = step.cwiseAbs().maxCoeff();
    if (max_step > params.max_step_rad) step *= params.max_step_rad / max_step;
    q.tail<kNumOutputs>() -= step;
  }
  if (!best_is_last && std::isfinite(err_best)) {
    q = q_best;
    err = err_best;
    model::compute_jacobians(model, q, zero, work);
    walking_outputs(work, stance, y, J);
    Js = J.rightCols<kNumOutputs>();
  }
  lu.compute(Js);
  // Straight legs make J_y singular; the velocity map then is meaningless (flagged), but the
  // position solve still moves off the singularity through the damped step.
  const bool conditioned = std::abs(lu.determinant()) > 1e-10;
  r.error = err;
  r.ok = std::isfinite(err) && err <= params.tolerance && conditioned;
  r.q = q;
  if (conditioned) r.qd.tail<kNumOutputs>() = lu.solve(yd_des);
  if (!r.qd.allFinite()) r.qd.setZero();
  for (int j = 0; j < kNumJoints; ++j) {
    const auto range = robot.joint_range(j);
    const double qj = q[model::dof_of_joint(j)];
    if (qj < range.min || qj > range.max) r.within_limits = false;
  }
  return r;
}

std::optional<double> foot_roll_ratio(const model::PlanarModel& model,
                                      const model::RobotDescription& robot, Side stance,
                                      const Output5& y_stand) {
  model::ModelData work;
  model::Vector7 seed = model::Vector7::Zero();
  seed << 0, 0, 0, -0.3, 0.6, -0.3, 0.6;  // bent knees, away from the straight-leg singularity
  IkParams params;
  params.max_iterations = 50;
  const IkResult r = solve_ik(model, robot, stance, y_stand, Output5::Zero(), seed, params, work);
  if (!r.ok) return std::nullopt;
  model::compute_jacobians(model, r.q, model::Vector7::Zero(), work);
  Output5 y;
  Jy J;
  walking_outputs(work, stance, y, J);
  const Square5 Js = J.rightCols<kNumOutputs>();
  Eigen::PartialPivLU<Square5> lu(Js);
  if (!(std::abs(lu.determinant()) > 1e-10)) return std::nullopt;
  // Joint rates per unit p' with the other outputs held; the shin turns with pitch, hip and knee.
  const Output5 dq_dp = lu.solve(Output5::Unit(kComX));
  const int hip = 1 + hip_index(stance);  // column of the stance hip (pitch is column 0)
  const double dphi_dp = dq_dp[0] + dq_dp[hip] + dq_dp[hip + 1];
  return model.foot_radius_m * dphi_dp;
}

}  // namespace stride::control
