// sim.model_error: the simulated plant differs from the description the controller and the
// servo's constants keep -- checked on the description it derives and on the MuJoCo model built.
#include "sim/model_error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>

#include "sim/mujoco_backend.hpp"
#include "world.hpp"

namespace stride::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kRigidWalk = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "rigid_walk.yaml";

double TotalBodyMass(const mjModel* m) {
  return std::accumulate(m->body_mass, m->body_mass + m->nbody, 0.0);
}

TEST(ModelError, ShippedDefaultIsTheIdentity) {
  const World w = LoadWorld(kRigidWalk);
  EXPECT_TRUE(w.sim.model_error.identity());
}

TEST(ModelError, ScalesBodiesLinksAndMotorsOfThePlantOnly) {
  const World w = LoadWorld(kRigidWalk);
  ModelError e;
  e.bodies[0].mass_scale = 1.2;
  e.bodies[0].com_offset_m = {0.01, 0.0, -0.005};
  e.bodies[3].inertia_scale = 0.5;  // left thigh
  e.thigh_length_scale = 1.03;
  e.shin_length_scale = 0.98;
  e.motor_constant_scale = 0.9;
  e.rotor_inertia_scale = 2.0;
  e.coulomb_friction_scale = 0.0;
  EXPECT_FALSE(e.identity());
  const model::RobotDescription p = apply_model_error(w.robot, e);
  EXPECT_DOUBLE_EQ(p.pelvis.mass_kg, 1.2 * w.robot.pelvis.mass_kg);
  EXPECT_DOUBLE_EQ(p.pelvis.com_m.x(), w.robot.pelvis.com_m.x() + 0.01);
  EXPECT_DOUBLE_EQ(p.pelvis.com_m.z(), w.robot.pelvis.com_m.z() - 0.005);
  EXPECT_DOUBLE_EQ(p.legs[1].thigh.inertia_kgm2[1], 0.5 * w.robot.legs[1].thigh.inertia_kgm2[1]);
  EXPECT_DOUBLE_EQ(p.legs[0].thigh.inertia_kgm2[1], w.robot.legs[0].thigh.inertia_kgm2[1]);
  EXPECT_DOUBLE_EQ(p.legs[0].knee_position_m.z(), 1.03 * w.robot.legs[0].knee_position_m.z());
  EXPECT_DOUBLE_EQ(p.legs[1].foot_center_m.z(), 0.98 * w.robot.legs[1].foot_center_m.z());
  EXPECT_DOUBLE_EQ(p.motor.torque_constant_Nm_per_A, 0.9 * w.robot.motor.torque_constant_Nm_per_A);
  EXPECT_DOUBLE_EQ(p.motor.back_emf_constant_Vs_per_rad,
                   0.9 * w.robot.motor.back_emf_constant_Vs_per_rad);
  EXPECT_DOUBLE_EQ(p.joint_armature_kgm2(), 2.0 * w.robot.joint_armature_kgm2());
  EXPECT_DOUBLE_EQ(p.joint_coulomb_friction_Nm, 0.0);
}

TEST(ModelError, TheSimulatedModelIsThePlantWhileTheDescriptionStaysNominal) {
  const World nominal = LoadWorld(kRigidWalk);
  const World changed = LoadWorld(kRigidWalk, {{"sim.model_error.bodies.pelvis.mass_scale", "1.2"},
                                               {"sim.model_error.rotor_inertia_scale", "2.0"},
                                               {"sim.model_error.motor_constant_scale", "0.9"}});
  const MujocoBackend a(nominal.robot, nominal.rig, nominal.sim, nominal.seed);
  const MujocoBackend b(changed.robot, changed.rig, changed.sim, changed.seed);
  EXPECT_NEAR(TotalBodyMass(b.model()) - TotalBodyMass(a.model()),
              0.2 * nominal.robot.pelvis.mass_kg, 1e-9);
  const mjModel* ma = a.model();
  const mjModel* mb = b.model();
  bool some_armature = false;
  for (int i = 0; i < ma->nv; ++i) {
    if (ma->dof_armature[i] > 0.0) {
      some_armature = true;
      EXPECT_NEAR(mb->dof_armature[i], 2.0 * ma->dof_armature[i], 1e-12) << "dof " << i;
    }
  }
  EXPECT_TRUE(some_armature);
  ASSERT_GT(ma->nu, 0);
  for (int u = 0; u < ma->nu; ++u) {
    EXPECT_NEAR(mb->actuator_gear[u * 6], 0.9 * ma->actuator_gear[u * 6], 1e-9);  // k_t N / R
  }
  // The controller's description is the same in both worlds: only the plant changed.
  EXPECT_DOUBLE_EQ(changed.robot.pelvis.mass_kg, nominal.robot.pelvis.mass_kg);
}

TEST(ModelError, OutOfRangeFactorsNameTheKey) {
  try {
    LoadWorld(kRigidWalk, {{"sim.model_error.bodies.left_shin.mass_scale", "0"}});
    FAIL() << "accepted a zero mass";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.model_error.bodies.left_shin.mass_scale"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stride::sim
