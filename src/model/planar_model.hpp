// The 7-DOF planar rigid-body model of STRIDE, in a Pinocchio-like split: PlanarModel holds the
// constants (built once from a RobotDescription), ModelData holds every computed quantity, and free
// functions fill a ModelData from (q, qd). Nothing allocates after make_planar_model(): ModelData
// is all fixed-size Eigen, so the functions are safe inside the 1 kHz control loop.
//
// Generalized coordinates q = [x, z, pitch, r_hip, r_knee, l_hip, l_knee] (nq = nv = 7), the same
// order as the generated MJCF's qpos/qvel. x, z are the world position of the boom pitch axis,
// which is the pelvis frame origin; pitch is a +y rotation about it; hips sit on the pelvis, knees
// on the thighs; all axes are +y and joint zero is straight legs. Points are 2-vectors (x, z) in
// the world frame. Rotation by an angle t about +y maps (a_x, a_z) to
// (cos t a_x + sin t a_z, -sin t a_x + cos t a_z).
//
// Why only x, z and Iyy: every joint rotates about y or slides in the x-z plane, so each point
// keeps its y coordinate forever and every body's angular velocity is w = theta_dot * y_hat. The
// kinetic energy is then sum m |v_xz|^2 / 2 + (y^T I y) theta_dot^2 / 2 = Iyy theta_dot^2 / 2,
// and gravity does work only along z, so the Lagrangian (hence M, c, g) involves only the x, z
// parts of COMs and the Iyy entry of each inertia tensor. The y offsets of COMs and the other
// tensor entries (Ixy, Iyz, ...) produce only roll and yaw moments (e.g. the gyroscopic
// w x I w = theta_dot^2 (Iyz, 0, -Ixy)), which the boom's slides and hinge absorb as constraint
// forces and which no generalized force sees.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/types.hpp"
#include "model/robot_description.hpp"

namespace stride::model {

inline constexpr int kNq = 7;  ///< generalized coordinates (= nv)
/// Indices into q: the boom's three planar DOFs, then the leg joints in kJointNames order.
enum DofIndex : int { kDofX = 0, kDofZ = 1, kDofPitch = 2, kDofFirstJoint = 3 };
/// Index into q of leg joint j (JointIndex order).
constexpr int dof_of_joint(int j) { return kDofFirstJoint + j; }

using Vector2 = Eigen::Vector2d;
using Vector7 = Eigen::Matrix<double, kNq, 1>;
using Matrix7 = Eigen::Matrix<double, kNq, kNq>;
using Jacobian2 = Eigen::Matrix<double, 2, kNq>;  ///< d(x, z)/dq of a point, world frame
using RowJacobian = Eigen::Matrix<double, 1, kNq>;
using InputMap = Eigen::Matrix<double, kNq, kNumJoints>;

/// Planar mass properties of one link: mass, COM (x, z) in the link frame, Iyy about the COM.
struct PlanarBody {
  double mass_kg = 0.0;
  Vector2 com_m = Vector2::Zero();
  double iyy_kgm2 = 0.0;
};

/// Planar geometry and mass of one leg; offsets are (x, z) in the parent link frame.
struct PlanarLeg {
  Vector2 hip_m = Vector2::Zero();  ///< hip joint in the pelvis frame
  PlanarBody thigh;
  Vector2 knee_m = Vector2::Zero();  ///< knee joint in the thigh frame
  PlanarBody shin;
  Vector2 foot_center_m = Vector2::Zero();  ///< foot disc centre in the shin frame
};

/// The constant part of the model (what Pinocchio calls Model). Build with make_planar_model().
struct PlanarModel {
  PlanarBody pelvis;              ///< in the pelvis frame, whose origin is the boom pitch axis
  std::array<PlanarLeg, 2> legs;  ///< indexed by Side (0 right, 1 left)
  double foot_radius_m = 0.0;     ///< foot disc radius; contact point = centre - r z_hat
  double total_mass_kg = 0.0;
  double gravity_mps2 = 9.81;  ///< magnitude of gravity along -z (MuJoCo's default 9.81)
  /// Viscous damping per DOF: boom x, z (N s/m), pitch and joints (N m s/rad, back-EMF included).
  Vector7 damping = Vector7::Zero();
  /// Reflected inertia added to M's diagonal: boom slides (kg), joints rotor x N^2 (kg m^2).
  Vector7 armature = Vector7::Zero();
  /// B: generalized force = B * joint torques (JointIndex order); identity on dofs 3..6.
  InputMap input_map = InputMap::Zero();

  const PlanarLeg& leg(Side s) const { return legs[static_cast<int>(s)]; }
};

/// Builds the planar model from the description (x/z parts and Iyy; see the file comment).
PlanarModel make_planar_model(const RobotDescription& robot, double gravity_mps2 = 9.81);

/// Every computed quantity (what Pinocchio calls Data). Fixed-size: no heap, copyable.
/// Positions are world (x, z); Jacobians d(x, z)/dq; "bias" terms are Jdot * qd (m/s^2).
struct ModelData {
  Vector7 q = Vector7::Zero();   ///< configuration of the last update (m, rad)
  Vector7 qd = Vector7::Zero();  ///< velocity of the last compute_jacobians/dynamics (m/s, rad/s)

  // --- forward_kinematics ---
  /// Absolute link angles about +y: pelvis = pitch, thigh = pitch + hip, shin = + knee (rad).
  double pelvis_angle_rad = 0.0;
  std::array<double, 2> thigh_angle_rad{};
  std::array<double, 2> shin_angle_rad{};
  Vector2 pelvis_origin_m = Vector2::Zero();  ///< boom pitch axis (= (q[0], q[1]))
  std::array<Vector2, 2> hip_m{};             ///< hip joint points, by Side
  std::array<Vector2, 2> knee_m{};            ///< knee joint points
  std::array<Vector2, 2> foot_center_m{};     ///< foot disc centres
  std::array<Vector2, 2> foot_contact_m{};    ///< lowest disc point = centre - r z_hat
  Vector2 pelvis_com_m = Vector2::Zero();     ///< pelvis link COM
  std::array<Vector2, 2> thigh_com_m{};
  std::array<Vector2, 2> shin_com_m{};
  Vector2 com_m = Vector2::Zero();  ///< whole-robot COM

  // --- compute_jacobians (the contact point shares the centre's Jacobian and bias) ---
  std::array<Jacobian2, 2> hip_jacobian{};
  std::array<Jacobian2, 2> knee_jacobian{};
  std::array<Jacobian2, 2> foot_jacobian{};  ///< of foot centre and contact point
  Jacobian2 pelvis_com_jacobian = Jacobian2::Zero();
  std::array<Jacobian2, 2> thigh_com_jacobian{};
  std::array<Jacobian2, 2> shin_com_jacobian{};
  Jacobian2 com_jacobian = Jacobian2::Zero();
  std::array<Vector2, 2> hip_bias_mps2{};
  std::array<Vector2, 2> knee_bias_mps2{};
  std::array<Vector2, 2> foot_bias_mps2{};
  Vector2 pelvis_com_bias_mps2 = Vector2::Zero();
  std::array<Vector2, 2> thigh_com_bias_mps2{};
  std::array<Vector2, 2> shin_com_bias_mps2{};
  Vector2 com_bias_mps2 = Vector2::Zero();
  /// d(pitch)/dq: constant e_2, kept here so controllers treat pitch like any other output.
  RowJacobian pitch_jacobian = RowJacobian::Unit(kDofPitch);

  // --- compute_dynamics: M qdd + c + g = B tau - damping .* qd + contact forces ---
  Matrix7 mass_matrix = Matrix7::Zero();  ///< including armature (= MuJoCo's mj_fullM of qM)
  Vector7 coriolis = Vector7::Zero();     ///< c(q, qd): Coriolis and centrifugal (N, N m)
  Vector7 gravity = Vector7::Zero();      ///< g(q), MuJoCo sign: +m_total g on z at rest
};

/// Fills the positions (and link angles) of `data` for configuration q.
void forward_kinematics(const PlanarModel& model, const Vector7& q, ModelData& data);
/// forward_kinematics plus all Jacobians and Jdot*qd terms at (q, qd).
void compute_jacobians(const PlanarModel& model, const Vector7& q, const Vector7& qd,
                       ModelData& data);
/// compute_jacobians plus M (with armature), c and g at (q, qd): everything in ModelData.
void compute_dynamics(const PlanarModel& model, const Vector7& q, const Vector7& qd,
                      ModelData& data);
/// Everything ModelData holds (same as compute_dynamics; the name controllers call per tick).
inline void update_all(const PlanarModel& model, const Vector7& q, const Vector7& qd,
                       ModelData& data) {
  compute_dynamics(model, q, qd, data);
}

/// Unconstrained forward dynamics qdd = M^-1 (B tau - damping .* qd - c - g) from computed data
/// (no contacts, explicit damping; MuJoCo's mj_forward qacc without constraints).
Vector7 forward_dynamics(const PlanarModel& model, const ModelData& data,
                         const JointArray& joint_torque_Nm);

/// COM relative to a foot contact point: position (m) and velocity (m/s), world x-z axes.
struct RelativeCom {
  Vector2 position_m = Vector2::Zero();
  Vector2 velocity_mps = Vector2::Zero();
};

/// COM minus the contact point of `stance` (needs compute_jacobians; uses data.qd).
RelativeCom com_relative_to_foot(const ModelData& data, Side stance);
/// The robot's angular momentum about +y about the contact point of `stance`, from velocities
/// relative to that point (so the unmeasured base velocity drops out): every link's spin Iyy w
/// plus m (r - c) x (v - v_c). kg m^2/s; needs compute_jacobians (uses data.qd). For a point
/// mass m at height z moving at v it is m z v.
double angular_momentum_about_foot(const PlanarModel& model, const ModelData& data, Side stance);

/// d(COM - contact point of `stance`)/dq (needs compute_jacobians).
inline Jacobian2 com_relative_to_foot_jacobian(const ModelData& data, Side stance) {
  const int s = static_cast<int>(stance);
  return data.com_jacobian - data.foot_jacobian[s];
}
/// Foot contact point of `swing` relative to that of `stance` (m; needs forward_kinematics).
inline Vector2 foot_relative_to_foot(const ModelData& data, Side swing, Side stance) {
  return data.foot_contact_m[static_cast<int>(swing)] -
         data.foot_contact_m[static_cast<int>(stance)];
}

}  // namespace stride::model
