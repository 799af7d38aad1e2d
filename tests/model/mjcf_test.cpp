// The generated MJCF: structure, names, contact filtering and bit-exact numbers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "model_test_support.hpp"

namespace stride::model {
namespace {

using testing::default_description;
using testing::make_sim;
using testing::Sim;

std::string name_of(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : "";
}

TEST(Mjcf, LoadsWithPlanarDofsInModelOrder) {
  const RobotDescription robot = default_description();
  const Sim sim = make_sim(robot);
  const mjModel* m = sim.model.get();
  ASSERT_EQ(m->nq, kNq);
  ASSERT_EQ(m->nv, kNq);
  ASSERT_EQ(m->nu, kNumJoints);
  ASSERT_EQ(m->njnt, kNq);
  ASSERT_EQ(m->nbody, 6);
  const int types[kNq] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE, mjJNT_HINGE,
                          mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE};
  for (int j = 0; j < kNq; ++j) {
    EXPECT_EQ(name_of(m, mjOBJ_JOINT, j), kMjcfJointNames[j]);
    EXPECT_EQ(m->jnt_qposadr[j], j);
    EXPECT_EQ(m->jnt_dofadr[j], j);
    EXPECT_EQ(m->jnt_type[j], types[j]);
  }
  EXPECT_EQ(m->jnt_bodyid[kDofX], 1);
  EXPECT_EQ(m->jnt_limited[kDofX], 0);  // the track is unbounded
  for (int j = kDofZ; j < kNq; ++j) EXPECT_EQ(m->jnt_limited[j], 1) << j;
  for (int b = 0; b < 5; ++b) EXPECT_EQ(name_of(m, mjOBJ_BODY, b + 1), kMjcfBodyNames[b]);
  for (int a = 0; a < kNumJoints; ++a) {
    EXPECT_EQ(name_of(m, mjOBJ_ACTUATOR, a), kJointNames[a]);
    EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT);
    EXPECT_EQ(m->actuator_trnid[2 * a], dof_of_joint(a));
  }
  EXPECT_DOUBLE_EQ(mj_getTotalmass(m), robot.total_mass_kg());
  EXPECT_EQ(m->opt.timestep, 0.0005);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m->opt.solver, mjSOL_PGS);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  // Sensors the back-end reads.
  for (const char* s : {"right_touch", "left_touch", "imu_quat", "imu_gyro", "imu_accel",
                        "right_hip_pos", "left_knee_vel"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SENSOR, s), 0) << s;
  }
  for (const char* s :
       {"right_foot", "left_foot", "imu", "right_hip", "right_knee", "left_hip", "left_knee"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SITE, s), 0) << s;
  }
}

TEST(Mjcf, OnlyFootFloorPairsCanCollide) {
  const Sim sim = make_sim(default_description());
  const mjModel* m = sim.model.get();
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  const int feet[2] = {mj_name2id(m, mjOBJ_GEOM, "right_foot"),
                       mj_name2id(m, mjOBJ_GEOM, "left_foot")};
  ASSERT_GE(floor, 0);
  int colliding_pairs = 0;
  for (int a = 0; a < m->ngeom; ++a) {
    for (int b = a + 1; b < m->ngeom; ++b) {
      const bool can = (m->geom_contype[a] & m->geom_conaffinity[b]) ||
                       (m->geom_contype[b] & m->geom_conaffinity[a]);
      if (!can) continue;
      ++colliding_pairs;
      const bool foot_floor = (a == floor && (b == feet[0] || b == feet[1])) ||
                              (b == floor && (a == feet[0] || a == feet[1]));
      EXPECT_TRUE(foot_floor) << name_of(m, mjOBJ_GEOM, a) << " / " << name_of(m, mjOBJ_GEOM, b);
    }
  }
  EXPECT_EQ(colliding_pairs, 2);
}

// %.17g in the XML: what MuJoCo compiled is the description to the last bit.
TEST(Mjcf, NumbersRoundTripExactly) {
  const RobotDescription robot = default_description();
  const Sim sim = make_sim(robot);
  const mjModel* m = sim.model.get();
  const int thigh = mj_name2id(m, mjOBJ_BODY, "right_thigh");
  const int shin = mj_name2id(m, mjOBJ_BODY, "left_shin");
  EXPECT_EQ(m->body_mass[thigh], robot.leg(Side::kRight).thigh.mass_kg);
  EXPECT_EQ(m->body_mass[shin], robot.leg(Side::kLeft).shin.mass_kg);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m->body_pos[3 * thigh + i], robot.leg(Side::kRight).hip_position_m[i]);
    EXPECT_EQ(m->body_ipos[3 * shin + i], robot.leg(Side::kLeft).shin.com_m[i]);
  }
  EXPECT_EQ(m->dof_damping[dof_of_joint(kLeftKnee)], robot.joint_damping_Nms_per_rad());
  EXPECT_EQ(m->dof_damping[kDofX], robot.boom.x_damping_Ns_per_m);
  EXPECT_EQ(m->dof_armature[dof_of_joint(kRightHip)], robot.joint_armature_kgm2());
  EXPECT_GT(robot.joint_coulomb_friction_Nm, 0.0);
  EXPECT_EQ(m->dof_frictionloss[dof_of_joint(kLeftKnee)], robot.joint_coulomb_friction_Nm);
  EXPECT_EQ(m->dof_frictionloss[kDofPitch], 0.0);  // the boom's bearings: viscous only
  EXPECT_EQ(m->actuator_gear[6 * kRightHip], robot.motor.voltage_gain_Nm_per_V());
  EXPECT_EQ(m->actuator_ctrlrange[2 * kLeftHip + 1], robot.motor.voltage_limit_V);
  EXPECT_EQ(m->jnt_range[2 * kDofZ], robot.boom.z_range_m.min);
  EXPECT_EQ(m->jnt_range[2 * dof_of_joint(kRightKnee) + 1], robot.knee_range_rad.max);
  const int foot = mj_name2id(m, mjOBJ_GEOM, "left_foot");
  EXPECT_EQ(m->geom_size[3 * foot], robot.foot_radius_m);
  EXPECT_EQ(m->geom_friction[3 * foot], robot.foot_friction);
}

// With straight legs and the pitch axis just low enough, both spheres touch the floor exactly
// where the planar model's contact points are, and the touch sensors see the normal force.
TEST(Mjcf, FootContactMatchesPlanarContactPoint) {
  const RobotDescription robot = default_description();
  const PlanarModel model = make_planar_model(robot);
  const Sim sim = make_sim(robot);
  ModelData data;
  Vector7 q = Vector7::Zero();
  q[kDofPitch] = 0.05;
  q[dof_of_joint(kRightHip)] = -0.05;
  q[dof_of_joint(kLeftHip)] = -0.05;
  forward_kinematics(model, q, data);
  const double penetration_m = 1e-4;
  q[kDofZ] = -data.foot_contact_m[0].y() - penetration_m;
  forward_kinematics(model, q, data);
  testing::set_state(sim, q, Vector7::Zero());
  ASSERT_EQ(sim.data->ncon, 2);
  for (int c = 0; c < sim.data->ncon; ++c) {
    const mjContact& con = sim.data->contact[c];
    const int foot_geom =
        con.geom1 == mj_name2id(sim.model.get(), mjOBJ_GEOM, "floor") ? con.geom2 : con.geom1;
    const int s = foot_geom == mj_name2id(sim.model.get(), mjOBJ_GEOM, "right_foot") ? 0 : 1;
    EXPECT_NEAR(con.dist, data.foot_contact_m[s].y(), 1e-12);
    EXPECT_NEAR(con.pos[0], data.foot_contact_m[s].x(), 1e-12);
    EXPECT_EQ(con.dim, 3);
    EXPECT_DOUBLE_EQ(con.friction[0], robot.foot_friction);
  }
  for (const char* touch : {"right_touch", "left_touch"}) {
    const int id = mj_name2id(sim.model.get(), mjOBJ_SENSOR, touch);
    EXPECT_GT(sim.data->sensordata[sim.model->sensor_adr[id]], 0.0) << touch;
  }
}

TEST(Mjcf, OptionsReachTheModel) {
  const RobotDescription robot = default_description();
  MjcfOptions o;
  o.timestep_s = 0.001;
  o.integrator = "RK4";
  o.solver = "Newton";
  o.iterations = 20;
  o.gravity_mps2 = 9.80665;
  o.floor_friction = 0.3;
  o.floor_friction_overrides = true;
  o.contact_solref = {0.01, 0.9};
  o.worldbody_extra_xml =
      "<geom name=\"step\" type=\"box\" pos=\"1 0 0.01\" size=\"0.1 0.2 0.01\" contype=\"0\" "
      "conaffinity=\"1\"/>";
  const Sim sim = make_sim(robot, o);
  const mjModel* m = sim.model.get();
  EXPECT_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.iterations, 20);
  EXPECT_EQ(m->opt.gravity[2], -9.80665);
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  EXPECT_EQ(m->geom_friction[3 * floor], 0.3);
  EXPECT_GT(m->geom_priority[floor], m->geom_priority[mj_name2id(m, mjOBJ_GEOM, "left_foot")]);
  EXPECT_EQ(m->geom_solref[2 * floor], 0.01);
  EXPECT_GE(mj_name2id(m, mjOBJ_GEOM, "step"), 0);

  MjcfOptions bad;
  bad.integrator = "implicitfast";  // MuJoCo >= 2.3.3 only
  EXPECT_THROW(generate_mjcf(robot, bad), std::invalid_argument);
}

TEST(MujocoLoader, ReportsMujocoErrorText) {
  try {
    sim::load_mjcf_string(
        "<mujoco><worldbody><body><geom type=\"nosuch\"/></body></worldbody>"
        "</mujoco>");
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("nosuch"));
  }
}

}  // namespace
}  // namespace stride::model
