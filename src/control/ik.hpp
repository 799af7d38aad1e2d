// Newton-Raphson inverse kinematics from the walking outputs to joint angles and velocities.
//
// Outputs y = [com_x, com_z, swing_x, swing_z, pitch]: COM and swing-foot contact point relative
// to the stance-foot contact point (world x-z axes) and pelvis pitch. Unknowns theta =
// [pitch, r_hip, r_knee, l_hip, l_knee]. The boom's x, z drop out: every output is a difference
// of two points of the same floating body, so J_y has zero base columns.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "core/interfaces.hpp"
#include "model/planar_model.hpp"

namespace stride::control {

/// The walking outputs in the order of the paper's output vector (eq. 4) plus the IK's COM x.
enum OutputIndex : int { kComX = 0, kComZ = 1, kSwingX = 2, kSwingZ = 3, kPitch = 4 };
inline constexpr int kNumOutputs = 5;
inline constexpr std::array<std::string_view, kNumOutputs> kOutputNames = {
    "com_x", "com_z", "swing_x", "swing_z", "pitch"};

using Output5 = Eigen::Matrix<double, kNumOutputs, 1>;

struct IkParams {
  int max_iterations = 10;    ///< Newton iterations per solve (bounded work per tick)
  double tolerance = 1e-7;    ///< max |y(theta) - y_des| for success (m, rad)
  double max_step_rad = 0.5;  ///< per-iteration joint step clamp (keeps Newton in its basin)
  double damping = 1e-4;  ///< Levenberg-Marquardt damping mu (m): only matters near singularities
};

struct IkResult {
  bool ok = false;            ///< converged within tolerance, finite, Jacobian well conditioned
  bool within_limits = true;  ///< solution inside the joint ranges
  int iterations = 0;
  double error = 0.0;                          ///< max |y(theta) - y_des| at the returned solution
  model::Vector7 q = model::Vector7::Zero();   ///< solution (base x, z = 0)
  model::Vector7 qd = model::Vector7::Zero();  ///< J_y^-1 yd_des (base = 0)
};

/// The outputs y(q) and their Jacobian dy/dq (5x7) from computed model data.
void walking_outputs(const model::ModelData& data, Side stance, Output5& y,
                     Eigen::Matrix<double, kNumOutputs, model::kNq>& J);

/// Solves y(q) = y_des from `seed` (pitch and joints used), then qd = J^-1 yd_des.
/// `work` is scratch model data (no allocation). On failure the best iterate is returned with
/// ok = false: the caller decides what to do (never silently hidden).
IkResult solve_ik(const model::PlanarModel& model, const model::RobotDescription& robot,
                  Side stance, const Output5& y_des, const Output5& yd_des,
                  const model::Vector7& seed, const IkParams& params, model::ModelData& work);

/// Contact-point advance per unit of COM advance on the round feet, rho = r dphi/dp (hlip.hpp):
/// phi is the stance shin's absolute angle, p the COM x relative to the stance contact point,
/// the other outputs held at `y_stand` (the standing pose it is taken at). nullopt if the pose
/// has no IK solution or a singular output Jacobian.
std::optional<double> foot_roll_ratio(const model::PlanarModel& model,
                                      const model::RobotDescription& robot, Side stance,
                                      const Output5& y_stand);

}  // namespace stride::control
