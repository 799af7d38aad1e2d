// Gravity compensation of paper eq. (10): the joint torques u that, together with contact forces
// at the feet in contact, best balance gravity at a configuration (q, qd, qdd = 0):
//   min_{u, F} || g(q) - B u - sum_feet J_fᵀ F_f ||²
// solved with Eigen's complete orthogonal decomposition. The torques are used as computed: no
// hand-tuned torque factors as upstream had. (Internally the force columns are scaled, which only
// picks the minimum-torque solution among the equal-residual ones when both feet are down.)
#pragma once

#include "core/types.hpp"
#include "model/planar_model.hpp"

namespace stride::control {

struct GravityCompensation {
  JointArray tau_Nm{};                     ///< joint torques (JointIndex order)
  std::array<Eigen::Vector2d, 2> force_N;  ///< contact force on each foot (zero if not in contact)
  double residual = 0.0;  ///< || g - B u - Jᵀ F || (N, N m): what no input balances
};

/// Gravity compensation at `q` with the listed feet in contact; with none, the base is taken as
/// carried and the joints hold only the legs. `work` is scratch.
GravityCompensation gravity_compensation(const model::PlanarModel& model, const model::Vector7& q,
                                         bool right_contact, bool left_contact,
                                         model::ModelData& work);

}  // namespace stride::control
