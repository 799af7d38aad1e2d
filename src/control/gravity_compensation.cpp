#include "control/gravity_compensation.hpp"

#include <Eigen/QR>  // CompleteOrthogonalDecomposition

namespace stride::control {
namespace {

template <int Cols>
GravityCompensation solve(const model::PlanarModel& model, const model::ModelData& d,
                          const std::array<int, 2>& feet, int n_feet) {
  using A = Eigen::Matrix<double, model::kNq, Cols>;
  A a = A::Zero();
  a.template leftCols<kNumJoints>() = model.input_map;
  // Force columns are scaled so that, with two feet (a null space of internal forces), the
  // minimum-norm solution minimises joint torque rather than contact force. With one foot the
  // problem is overdetermined and the scaling does not change the least-squares solution.
  constexpr double kForceScale = 100.0;
  for (int k = 0; k < n_feet; ++k) {
    a.template middleCols<2>(kNumJoints + 2 * k) =
        kForceScale * d.foot_jacobian[feet[k]].transpose();
  }
  // g(q) = m g dz_com/dq: the gravity term of the dynamics (MuJoCo sign) without computing M.
  const model::Vector7 g =
      model.total_mass_kg * model.gravity_mps2 * d.com_jacobian.row(1).transpose();
  // COD gives the least-squares solution (one foot, 7x6) and the minimum-norm one (two feet).
  const Eigen::CompleteOrthogonalDecomposition<A> qr(a);
  const Eigen::Matrix<double, Cols, 1> x = qr.solve(g);
  GravityCompensation out;
  for (int j = 0; j < kNumJoints; ++j) out.tau_Nm[j] = x[j];
  out.force_N = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  for (int k = 0; k < n_feet; ++k) {
    out.force_N[feet[k]] = kForceScale * x.template segment<2>(kNumJoints + 2 * k);
  }
  out.residual = (g - a * x).norm();
  return out;
}

}  // namespace

GravityCompensation gravity_compensation(const model::PlanarModel& model, const model::Vector7& q,
                                         bool right_contact, bool left_contact,
                                         model::ModelData& work) {
  model::compute_jacobians(model, q, model::Vector7::Zero(), work);
  std::array<int, 2> feet{};
  int n = 0;
  if (right_contact) feet[n++] = static_cast<int>(Side::kRight);
  if (left_contact) feet[n++] = static_cast<int>(Side::kLeft);
  if (n == 2) return solve<kNumJoints + 4>(model, work, feet, 2);
  if (n == 1) return solve<kNumJoints + 2>(model, work, feet, 1);
  // No foot down: the base is carried (boom hand, operator), so the joints carry only the legs.
  GravityCompensation out;
  const model::Vector7 g =
      model.total_mass_kg * model.gravity_mps2 * work.com_jacobian.row(1).transpose();
  for (int j = 0; j < kNumJoints; ++j) out.tau_Nm[j] = g[model::dof_of_joint(j)];
  out.force_N = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  return out;
}

}  // namespace stride::control
