#include "model/planar_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace stride::model {
namespace {

/// Rotation by angle t about +y, acting on (x, z).
Vector2 rotate(double t, const Vector2& a) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return {c * a.x() + s * a.y(), -s * a.x() + c * a.y()};
}

/// d/dt of rotate(t, a) expressed through b = rotate(t, a): a +y rotation rate w moves a lever b
/// with velocity w * (b_z, -b_x).
Vector2 perp(const Vector2& b) { return {b.y(), -b.x()}; }

PlanarBody planar(const BodyInertia& b) { return {b.mass_kg, {b.com_m.x(), b.com_m.z()}, b.iyy()}; }

Vector2 xz(const Eigen::Vector3d& v) { return {v.x(), v.z()}; }

int hip_dof(int leg) { return dof_of_joint(hip_index(static_cast<Side>(leg))); }

/// Jacobian and Jdot*qd of a point p on a chain of revolute +y joints at `pivots` (pitch axis
/// first), whose links' angular rates are `rates`; levers[k] is the vector from pivot k to the
/// next pivot (or to p for the last one). Columns of joints not in the chain stay zero.
template <int kLinks>
void point_terms(const Vector2& p, const std::array<Vector2, kLinks>& pivots,
                 const std::array<Vector2, kLinks>& levers, const std::array<double, kLinks>& rates,
                 const std::array<int, kLinks>& dofs, Jacobian2& jac, Vector2& bias) {
  jac.setZero();
  jac(0, kDofX) = 1.0;
  jac(1, kDofZ) = 1.0;
  bias.setZero();
  for (int k = 0; k < kLinks; ++k) {
    jac.col(dofs[k]) = perp(p - pivots[k]);
    // Centripetal acceleration of each lever: perp(perp(b)) = -b.
    bias -= rates[k] * rates[k] * levers[k];
  }
}

/// Adds one link's m J^T J + Iyy j^T j to M and m J^T (Jdot qd) to c.
void add_link(const PlanarBody& body, const Jacobian2& jac, const Vector2& bias,
              const RowJacobian& angle_jac, Matrix7& mass, Vector7& coriolis) {
  mass.noalias() += body.mass_kg * jac.transpose() * jac;
  mass.noalias() += body.iyy_kgm2 * angle_jac.transpose() * angle_jac;
  // Planar rotation has no gyroscopic term and the angle Jacobian is constant, so the link's
  // Newton-Euler equations projected on J reduce the bias to m J^T Jdot qd.
  coriolis.noalias() += body.mass_kg * jac.transpose() * bias;
}

}  // namespace

PlanarModel make_planar_model(const RobotDescription& robot, double gravity_mps2) {
  PlanarModel m;
  m.pelvis = planar(robot.pelvis);
  for (int s = 0; s < 2; ++s) {
    const LegDescription& d = robot.legs[s];
    PlanarLeg& l = m.legs[s];
    l.hip_m = xz(d.hip_position_m);
    l.thigh = planar(d.thigh);
    l.knee_m = xz(d.knee_position_m);
    l.shin = planar(d.shin);
    l.foot_center_m = xz(d.foot_center_m);
  }
  m.foot_radius_m = robot.foot_radius_m;
  m.total_mass_kg = robot.total_mass_kg();
  m.gravity_mps2 = gravity_mps2;
  m.damping << robot.boom.x_damping_Ns_per_m, robot.boom.z_damping_Ns_per_m,
      robot.boom.pitch_damping_Nms_per_rad,
      Eigen::Vector4d::Constant(robot.joint_damping_Nms_per_rad());
  // The boom description has no pitch armature: the pelvis inertia is the whole pitch inertia.
  m.armature << robot.boom.x_armature_kg, robot.boom.z_armature_kg, 0.0,
      Eigen::Vector4d::Constant(robot.joint_armature_kgm2());
  m.input_map.setZero();
  m.input_map.bottomRows<kNumJoints>().setIdentity();
  return m;
}

void forward_kinematics(const PlanarModel& model, const Vector7& q, ModelData& data) {
  data.q = q;
  data.pelvis_angle_rad = q[kDofPitch];
  data.pelvis_origin_m = q.head<2>();
  data.pelvis_com_m = data.pelvis_origin_m + rotate(data.pelvis_angle_rad, model.pelvis.com_m);
  Vector2 weighted = model.pelvis.mass_kg * data.pelvis_com_m;
  for (int s = 0; s < 2; ++s) {
    const PlanarLeg& leg = model.legs[s];
    const int hip = hip_dof(s);
    data.thigh_angle_rad[s] = data.pelvis_angle_rad + q[hip];
    data.shin_angle_rad[s] = data.thigh_angle_rad[s] + q[hip + 1];
    data.hip_m[s] = data.pelvis_origin_m + rotate(data.pelvis_angle_rad, leg.hip_m);
    data.knee_m[s] = data.hip_m[s] + rotate(data.thigh_angle_rad[s], leg.knee_m);
    data.foot_center_m[s] = data.knee_m[s] + rotate(data.shin_angle_rad[s], leg.foot_center_m);
    data.foot_contact_m[s] = data.foot_center_m[s] - Vector2(0.0, model.foot_radius_m);
    data.thigh_com_m[s] = data.hip_m[s] + rotate(data.thigh_angle_rad[s], leg.thigh.com_m);
    data.shin_com_m[s] = data.knee_m[s] + rotate(data.shin_angle_rad[s], leg.shin.com_m);
    weighted += leg.thigh.mass_kg * data.thigh_com_m[s] + leg.shin.mass_kg * data.shin_com_m[s];
  }
  data.com_m = weighted / model.total_mass_kg;
}

void compute_jacobians(const PlanarModel& model, const Vector7& q, const Vector7& qd,
                       ModelData& data) {
  forward_kinematics(model, q, data);
  data.qd = qd;
  const Vector2& o = data.pelvis_origin_m;
  const double w_pelvis = qd[kDofPitch];
  point_terms<1>(data.pelvis_com_m, {o}, {data.pelvis_com_m - o}, {w_pelvis}, {kDofPitch},
                 data.pelvis_com_jacobian, data.pelvis_com_bias_mps2);
  Jacobian2 com_jac = model.pelvis.mass_kg * data.pelvis_com_jacobian;
  Vector2 com_bias = model.pelvis.mass_kg * data.pelvis_com_bias_mps2;
  for (int s = 0; s < 2; ++s) {
    const PlanarLeg& leg = model.legs[s];
    const int hip = hip_dof(s);
    const double w_thigh = w_pelvis + qd[hip];
    const double w_shin = w_thigh + qd[hip + 1];
    const Vector2& h = data.hip_m[s];
    const Vector2& k = data.knee_m[s];
    const Vector2& f = data.foot_center_m[s];
    const std::array<double, 3> rates = {w_pelvis, w_thigh, w_shin};
    const std::array<int, 3> dofs = {kDofPitch, hip, hip + 1};
    point_terms<1>(h, {o}, {h - o}, {w_pelvis}, {kDofPitch}, data.hip_jacobian[s],
                   data.hip_bias_mps2[s]);
    point_terms<2>(k, {o, h}, {h - o, k - h}, {w_pelvis, w_thigh}, {kDofPitch, hip},
                   data.knee_jacobian[s], data.knee_bias_mps2[s]);
    point_terms<3>(f, {o, h, k}, {h - o, k - h, f - k}, rates, dofs, data.foot_jacobian[s],
                   data.foot_bias_mps2[s]);
    const Vector2& ct = data.thigh_com_m[s];
    const Vector2& cs = data.shin_com_m[s];
    point_terms<2>(ct, {o, h}, {h - o, ct - h}, {w_pelvis, w_thigh}, {kDofPitch, hip},
                   data.thigh_com_jacobian[s], data.thigh_com_bias_mps2[s]);
    point_terms<3>(cs, {o, h, k}, {h - o, k - h, cs - k}, rates, dofs, data.shin_com_jacobian[s],
                   data.shin_com_bias_mps2[s]);
    com_jac += leg.thigh.mass_kg * data.thigh_com_jacobian[s] +
               leg.shin.mass_kg * data.shin_com_jacobian[s];
    com_bias += leg.thigh.mass_kg * data.thigh_com_bias_mps2[s] +
                leg.shin.mass_kg * data.shin_com_bias_mps2[s];
  }
  data.com_jacobian = com_jac / model.total_mass_kg;
  data.com_bias_mps2 = com_bias / model.total_mass_kg;
  data.pitch_jacobian = RowJacobian::Unit(kDofPitch);
}

void compute_dynamics(const PlanarModel& model, const Vector7& q, const Vector7& qd,
                      ModelData& data) {
  compute_jacobians(model, q, qd, data);
  Matrix7& mass = data.mass_matrix;
  Vector7& coriolis = data.coriolis;
  mass = model.armature.asDiagonal();
  coriolis.setZero();
  const RowJacobian pelvis_angle = RowJacobian::Unit(kDofPitch);
  add_link(model.pelvis, data.pelvis_com_jacobian, data.pelvis_com_bias_mps2, pelvis_angle, mass,
           coriolis);
  for (int s = 0; s < 2; ++s) {
    const PlanarLeg& leg = model.legs[s];
    const int hip = hip_dof(s);
    RowJacobian thigh_angle = pelvis_angle;
    thigh_angle[hip] = 1.0;
    RowJacobian shin_angle = thigh_angle;
    shin_angle[hip + 1] = 1.0;
    add_link(leg.thigh, data.thigh_com_jacobian[s], data.thigh_com_bias_mps2[s], thigh_angle, mass,
             coriolis);
    add_link(leg.shin, data.shin_com_jacobian[s], data.shin_com_bias_mps2[s], shin_angle, mass,
             coriolis);
  }
  // g = sum m J^T (0, g) = m_total g (dCOM_z/dq)^T: the potential energy's gradient.
  data.gravity = model.total_mass_kg * model.gravity_mps2 * data.com_jacobian.row(1).transpose();
}

Vector7 forward_dynamics(const PlanarModel& model, const ModelData& data,
                         const JointArray& joint_torque_Nm) {
  const Eigen::Map<const Eigen::Vector4d> tau(joint_torque_Nm.data());
  const Vector7 rhs =
      model.input_map * tau - model.damping.cwiseProduct(data.qd) - data.coriolis - data.gravity;
  return Eigen::LLT<Matrix7>(data.mass_matrix).solve(rhs);
}

RelativeCom com_relative_to_foot(const ModelData& data, Side stance) {
  const int s = static_cast<int>(stance);
  RelativeCom r;
  r.position_m = data.com_m - data.foot_contact_m[s];
  r.velocity_mps.noalias() = (data.com_jacobian - data.foot_jacobian[s]) * data.qd;
  return r;
}

double angular_momentum_about_foot(const PlanarModel& model, const ModelData& data, Side stance) {
  const int s = static_cast<int>(stance);
  const Vector2 c = data.foot_contact_m[s];
  const Jacobian2& jc = data.foot_jacobian[s];
  const Vector7& qd = data.qd;
  // Point (x, z) with velocity (vx, vz) relative to c: (r x v)_y = r_z v_x - r_x v_z.
  const auto orbital = [&](double mass, const Vector2& r, const Jacobian2& j) {
    const Vector2 rel = r - c;
    const Vector2 vel = (j - jc) * qd;
    return mass * (rel.y() * vel.x() - rel.x() * vel.y());
  };
  const double w_pelvis = qd[kDofPitch];
  double l = model.pelvis.iyy_kgm2 * w_pelvis +
             orbital(model.pelvis.mass_kg, data.pelvis_com_m, data.pelvis_com_jacobian);
  for (int k = 0; k < 2; ++k) {
    const PlanarLeg& leg = model.legs[k];
    const int hip = dof_of_joint(hip_index(static_cast<Side>(k)));
    const double w_thigh = w_pelvis + qd[hip];
    const double w_shin = w_thigh + qd[hip + 1];
    l += leg.thigh.iyy_kgm2 * w_thigh +
         orbital(leg.thigh.mass_kg, data.thigh_com_m[k], data.thigh_com_jacobian[k]);
    l += leg.shin.iyy_kgm2 * w_shin +
         orbital(leg.shin.mass_kg, data.shin_com_m[k], data.shin_com_jacobian[k]);
  }
  return l;
}

}  // namespace stride::model
