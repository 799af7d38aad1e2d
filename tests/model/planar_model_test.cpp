// The planar model against MuJoCo on the MJCF generated from the same description.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "model_test_support.hpp"

// Test-only allocation counter: proves the per-tick functions never reach operator new.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace stride::model {
namespace {

using testing::default_description;
using testing::make_sim;
using testing::random_configuration;
using testing::random_velocity;
using testing::set_state;
using testing::Sim;
using testing::site_jacobian;
using testing::site_xz;

constexpr double kTol = 1e-9;  // the brief's bar; the achieved errors are ~1e-13 (printed below)

/// Largest error seen per quantity, to report the achieved agreement.
struct MaxErrors {
  double position = 0, jacobian = 0, bias = 0, mass = 0, coriolis_gravity = 0, gravity = 0;
  double angular_momentum = 0;
};

template <typename A, typename B>
double err(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

Vector7 to_vec(const mjtNum* v) { return Eigen::Map<const Vector7>(v); }

/// Linear acceleration of a MuJoCo object with qacc = 0 and no gravity: exactly Jdot * qd.
/// (2.2.2 has no mj_jacDot; cacc comes from mj_rnePostConstraint, and mj_objectAcceleration adds
/// the w x v term that turns the spatial acceleration into the classical one.)
Vector2 bias_of(const Sim& sim, int objtype, int id) {
  mjtNum acc[6];
  mj_objectAcceleration(sim.model.get(), sim.data.get(), objtype, id, acc, 0);
  return {acc[3], acc[5]};
}

void prepare_bias(const Sim& sim) {
  mjModel* m = sim.model.get();
  const int flags = m->opt.disableflags;
  m->opt.disableflags |= mjDSBL_GRAVITY;
  mju_zero(sim.data->qacc, m->nv);
  mj_rnePostConstraint(m, sim.data.get());
  m->opt.disableflags = flags;
}

/// Compares everything ModelData holds with MuJoCo at `states` random states; returns the errors.
MaxErrors compare_with_mujoco(const RobotDescription& robot, int states, unsigned seed) {
  const PlanarModel model = make_planar_model(robot);
  const Sim sim = make_sim(robot);
  mjModel* m = sim.model.get();
  mjData* d = sim.data.get();
  std::mt19937 rng(seed);
  ModelData data;
  MaxErrors e;
  const auto track = [](double& worst, double x) { worst = std::max(worst, x); };
  for (int n = 0; n < states; ++n) {
    const Vector7 q = random_configuration(rng, robot);
    const Vector7 qd = random_velocity(rng, 5.0);
    update_all(model, q, qd, data);
    set_state(sim, q, qd);

    for (int s = 0; s < 2; ++s) {
      const std::string_view foot = kMjcfFootSites[s], hip = kMjcfHipSites[s],
                             knee = kMjcfKneeSites[s];
      track(e.position, err(site_xz(sim, foot), data.foot_center_m[s]));
      track(e.position, err(site_xz(sim, hip), data.hip_m[s]));
      track(e.position, err(site_xz(sim, knee), data.knee_m[s]));
      track(e.position, std::abs(data.foot_contact_m[s].y() -
                                 (data.foot_center_m[s].y() - robot.foot_radius_m)));
      track(e.jacobian, err(site_jacobian(sim, foot), data.foot_jacobian[s]));
      track(e.jacobian, err(site_jacobian(sim, hip), data.hip_jacobian[s]));
      track(e.jacobian, err(site_jacobian(sim, knee), data.knee_jacobian[s]));
    }
    const mjtNum* com = d->subtree_com + 3 * 1;
    track(e.position, err(Vector2(com[0], com[2]), data.com_m));
    mjtNum jacp[3 * kNq];
    mj_jacSubtreeCom(m, d, jacp, 1);
    Jacobian2 jcom;
    for (int c = 0; c < kNq; ++c) {
      jcom(0, c) = jacp[c];
      jcom(1, c) = jacp[2 * kNq + c];
    }
    track(e.jacobian, err(jcom, data.com_jacobian));

    // Angular momentum about each foot's contact point, from MuJoCo's about the whole robot's
    // COM: L_c = L_com + m (r_com - c) x (v_com - v_c), y components.
    mj_subtreeVel(m, d);
    const double l_com = d->subtree_angmom[3 * 1 + 1];
    const Vector2 v_com(d->subtree_linvel[3 * 1 + 0], d->subtree_linvel[3 * 1 + 2]);
    for (int s = 0; s < 2; ++s) {
      const Vector2 c = data.foot_contact_m[s];
      const Vector2 v_c = data.foot_jacobian[s] * qd;
      const Vector2 r = data.com_m - c, v = v_com - v_c;
      const double expected = l_com + model.total_mass_kg * (r.y() * v.x() - r.x() * v.y());
      track(e.angular_momentum,
            std::abs(angular_momentum_about_foot(model, data, static_cast<Side>(s)) - expected));
    }

    // Dynamics.
    mjtNum full[kNq * kNq];
    mj_fullM(m, full, d->qM);
    const Matrix7 mass = Eigen::Map<const Eigen::Matrix<double, kNq, kNq, Eigen::RowMajor>>(full);
    track(e.mass, err(mass, data.mass_matrix));
    track(e.coriolis_gravity, err(to_vec(d->qfrc_bias), data.coriolis + data.gravity));
    for (int i = 0; i < kNumJoints; ++i) {  // actuator_moment includes the gear; B does not
      for (int j = 0; j < kNq; ++j) {
        EXPECT_EQ(d->actuator_moment[i * kNq + j] / m->actuator_gear[6 * i], model.input_map(j, i));
      }
    }

    // Jdot*qd (qacc is clobbered, so this comes after everything mj_forward produced).
    prepare_bias(sim);
    for (int s = 0; s < 2; ++s) {
      const auto id = [&](std::string_view name) {
        return mj_name2id(m, mjOBJ_SITE, std::string(name).c_str());
      };
      track(e.bias, err(bias_of(sim, mjOBJ_SITE, id(kMjcfFootSites[s])), data.foot_bias_mps2[s]));
      track(e.bias, err(bias_of(sim, mjOBJ_SITE, id(kMjcfHipSites[s])), data.hip_bias_mps2[s]));
      track(e.bias, err(bias_of(sim, mjOBJ_SITE, id(kMjcfKneeSites[s])), data.knee_bias_mps2[s]));
    }
    Vector2 com_bias = Vector2::Zero();  // mjOBJ_BODY is the body's COM frame (xipos)
    for (int b = 1; b < m->nbody; ++b) com_bias += m->body_mass[b] * bias_of(sim, mjOBJ_BODY, b);
    track(e.bias, err(com_bias / model.total_mass_kg, data.com_bias_mps2));

    // Gravity alone: MuJoCo's bias at rest.
    set_state(sim, q, Vector7::Zero());
    track(e.gravity, err(to_vec(d->qfrc_bias), data.gravity));
  }
  return e;
}

void expect_within(const MaxErrors& e, double tol) {
  EXPECT_LT(e.position, tol);
  EXPECT_LT(e.jacobian, tol);
  EXPECT_LT(e.bias, tol);
  EXPECT_LT(e.mass, tol);
  EXPECT_LT(e.coriolis_gravity, tol);
  EXPECT_LT(e.gravity, tol);
  EXPECT_LT(e.angular_momentum, tol);
  ::testing::Test::RecordProperty("max_jacobian_error", std::to_string(e.jacobian));
  std::printf(
      "max |error|: position %.2e m, Jacobian %.2e, Jdot*qd %.2e m/s^2, M %.2e, c+g %.2e, "
      "g %.2e, L %.2e kg m^2/s\n",
      e.position, e.jacobian, e.bias, e.mass, e.coriolis_gravity, e.gravity, e.angular_momentum);
}

TEST(PlanarModel, MatchesMujocoAtRandomStates) {
  expect_within(compare_with_mujoco(default_description(), 200, 20240611u), kTol);
}

TEST(PlanarModel, GravityAtRestIsTotalWeightOnZ) {
  const RobotDescription robot = default_description();
  const PlanarModel model = make_planar_model(robot);
  ModelData data;
  update_all(model, Vector7::Zero(), Vector7::Zero(), data);
  EXPECT_NEAR(data.gravity[kDofZ], robot.total_mass_kg() * 9.81, 1e-12);
  EXPECT_NEAR(data.gravity[kDofX], 0.0, 1e-15);
}

// One source of truth: editing the YAML moves MJCF and planar model together.
TEST(PlanarModel, DescriptionEditChangesBothConsistently) {
  auto cfg = config::Config::load_file(STRIDE_CONFIG_DIR "/robot/stride.yaml");
  const RobotDescription before = parse_robot_description(cfg.section(""));
  cfg.set("legs.right.thigh.mass_kg", "1.18102");  // doubled
  cfg.set("legs.left.shin.com_m", "[0.01, 0.03, -0.1]");
  cfg.set("pelvis.inertia_kgm2", "[1.3e-3, 9.0e-4, 1.1e-3, 2e-5, -3e-5, 1e-5]");
  cfg.set("joints.rotor_inertia_kgm2", "2.0e-6");  // armature on the joints
  cfg.set("boom.x_armature_kg", "0.8");
  cfg.set("boom.z_armature_kg", "0.4");
  cfg.set("boom.pitch_damping_Nms_per_rad", "0.05");
  const RobotDescription after = parse_robot_description(cfg.section(""));
  EXPECT_NE(generate_mjcf(before), generate_mjcf(after));
  const Sim sim = make_sim(after);
  EXPECT_DOUBLE_EQ(mj_getTotalmass(sim.model.get()), after.total_mass_kg());
  EXPECT_NEAR(after.total_mass_kg() - before.total_mass_kg(), 0.59051, 1e-12);
  const PlanarModel m_after = make_planar_model(after);
  EXPECT_GT(m_after.armature[dof_of_joint(kRightHip)], 0.0);
  expect_within(compare_with_mujoco(after, 100, 7u), kTol);
}

/// A state with both feet well above the floor and no joint near a limit.
void airborne_state(Vector7& q, Vector7& qd) {
  q << 0.3, 0.55, 0.1, -0.4, 0.9, 0.3, 1.2;
  qd << 0.4, -0.3, 1.5, -2.0, 3.0, 2.5, -1.0;
}

// Forward dynamics round trip: mj_forward's qacc and mj_step's implicit-damping Euler update.
// Without the joints' dry friction, which the planar model does not have (in MuJoCo it is a
// constraint row per joint, solved with the contacts).
TEST(PlanarModel, ForwardDynamicsMatchesMujocoStep) {
  auto cfg = config::Config::load_file(STRIDE_CONFIG_DIR "/robot/stride.yaml");
  cfg.set("joints.coulomb_friction_Nm", "0.0");
  const RobotDescription robot = parse_robot_description(cfg.section(""));
  ASSERT_GT(robot.joint_armature_kgm2(), 0.0);  // the armature is in both
  const PlanarModel model = make_planar_model(robot);
  const Sim sim = make_sim(robot);
  mjModel* m = sim.model.get();
  mjData* d = sim.data.get();
  Vector7 q, qd;
  airborne_state(q, qd);
  ModelData data;
  update_all(model, q, qd, data);
  for (const JointArray volts : {JointArray{0, 0, 0, 0}, JointArray{3.0, -6.0, 9.0, -1.5}}) {
    set_state(sim, q, qd);
    for (int i = 0; i < kNumJoints; ++i) d->ctrl[i] = volts[i];
    mj_forward(m, d);
    ASSERT_EQ(d->ncon, 0);
    ASSERT_EQ(d->nefc, 0);  // no contact and no active limit
    JointArray tau{};
    for (int i = 0; i < kNumJoints; ++i) tau[i] = robot.motor.voltage_gain_Nm_per_V() * volts[i];
    const Vector7 qdd = forward_dynamics(model, data, tau);
    const double qacc_error = err(to_vec(d->qacc), qdd);
    EXPECT_LT(qacc_error, 1e-8);

    // 2.2.2's Euler integrates dof damping implicitly whenever any dof_damping > 0 (there is no
    // eulerdamp flag yet): qd' = qd + h (M + h D)^-1 (B tau - D qd - c - g), q' = q + h qd'.
    const double h = m->opt.timestep;
    const Matrix7 implicit_mass = data.mass_matrix + h * Matrix7(model.damping.asDiagonal());
    const Eigen::Map<const Eigen::Vector4d> tau_vec(tau.data());
    const Vector7 force =
        model.input_map * tau_vec - model.damping.cwiseProduct(qd) - data.coriolis - data.gravity;
    const Vector7 qd_next = qd + h * implicit_mass.llt().solve(force);
    mj_step(m, d);
    const double qvel_error = err(to_vec(d->qvel), qd_next);
    const double qpos_error = err(to_vec(d->qpos), q + h * qd_next);
    EXPECT_LT(qvel_error, 1e-10);
    EXPECT_LT(qpos_error, 1e-12);
    std::printf("round trip (V = %g ...): |qacc| err %.2e, |qvel| err %.2e, |qpos| err %.2e\n",
                volts[0], qacc_error, qvel_error, qpos_error);
  }
}

// Independent of MuJoCo: J q̇ and Jdot q̇ are the time derivatives of the positions.
TEST(PlanarModel, JacobiansAreDerivativesOfPositions) {
  const RobotDescription robot = default_description();
  const PlanarModel model = make_planar_model(robot);
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    const Vector7 q = random_configuration(rng, robot);
    const Vector7 qd = random_velocity(rng, 3.0);
    const double dt = 1e-5;
    ModelData a, b, c;
    // Along q(t) = q + qd t (qdd = 0): p'' = Jdot qd.
    compute_jacobians(model, q - dt * qd, qd, a);
    compute_jacobians(model, q, qd, b);
    compute_jacobians(model, q + dt * qd, qd, c);
    for (int s = 0; s < 2; ++s) {
      const Vector2 v = (c.foot_contact_m[s] - a.foot_contact_m[s]) / (2 * dt);
      const Vector2 acc =
          (c.foot_contact_m[s] - 2 * b.foot_contact_m[s] + a.foot_contact_m[s]) / (dt * dt);
      EXPECT_LT(err(v, b.foot_jacobian[s] * qd), 1e-8);
      EXPECT_LT(err(acc, b.foot_bias_mps2[s]), 1e-3);  // second difference: ~eps/dt^2
    }
    const RelativeCom rel = com_relative_to_foot(b, Side::kLeft);
    EXPECT_LT(err(rel.position_m, b.com_m - b.foot_contact_m[1]), 1e-15);
    const Vector2 rel_v =
        ((c.com_m - c.foot_contact_m[1]) - (a.com_m - a.foot_contact_m[1])) / (2 * dt);
    EXPECT_LT(err(rel.velocity_mps, rel_v), 1e-8);
    EXPECT_LT(err(com_relative_to_foot_jacobian(b, Side::kLeft) * qd, rel.velocity_mps), 1e-15);
  }
}

TEST(PlanarModel, PerTickFunctionsDoNotAllocate) {
  const RobotDescription robot = default_description();
  const PlanarModel model = make_planar_model(robot);
  Vector7 q, qd;
  airborne_state(q, qd);
  ModelData data;
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    update_all(model, q, qd, data);
    const Vector7 qdd = forward_dynamics(model, data, JointArray{1, 2, 3, 4});
    const RelativeCom rel = com_relative_to_foot(data, Side::kRight);
    q[0] += 1e-6 * (qdd[0] + rel.position_m[0]);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace stride::model
