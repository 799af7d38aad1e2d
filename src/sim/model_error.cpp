#include "sim/model_error.hpp"

namespace stride::sim {
namespace {

BodyError parse_body(const config::Section& s) {
  BodyError b;
  b.mass_scale = s.number("mass_scale", 0.1, 10.0);
  b.inertia_scale = s.number("inertia_scale", 0.1, 10.0);
  const auto off = s.numbers("com_offset_m", 3, -0.1, 0.1);
  b.com_offset_m = {off[0], off[1], off[2]};
  return b;
}

void apply_body(model::BodyInertia& body, const BodyError& e) {
  body.mass_kg *= e.mass_scale;
  for (double& i : body.inertia_kgm2) i *= e.inertia_scale;
  for (int k = 0; k < 3; ++k) body.com_m[k] += e.com_offset_m[k];
}

}  // namespace

bool ModelError::identity() const {
  for (const auto& b : bodies) {
    if (b.mass_scale != 1.0 || b.inertia_scale != 1.0 || b.com_offset_m != std::array<double, 3>{})
      return false;
  }
  return thigh_length_scale == 1.0 && shin_length_scale == 1.0 && motor_constant_scale == 1.0 &&
         rotor_inertia_scale == 1.0 && coulomb_friction_scale == 1.0;
}

ModelError parse_model_error(const config::Section& sim) {
  ModelError e;
  if (!sim.has("model_error")) return e;
  const config::Section s = sim.child("model_error");
  const config::Section bodies = s.child("bodies");
  for (int b = 0; b < kNumBodies; ++b) e.bodies[b] = parse_body(bodies.child(kBodyNames[b]));
  e.thigh_length_scale = s.number("thigh_length_scale", 0.5, 2.0);
  e.shin_length_scale = s.number("shin_length_scale", 0.5, 2.0);
  e.motor_constant_scale = s.number("motor_constant_scale", 0.1, 10.0);
  e.rotor_inertia_scale = s.number("rotor_inertia_scale", 0.0, 100.0);
  e.coulomb_friction_scale = s.number("coulomb_friction_scale", 0.0, 100.0);
  return e;
}

model::RobotDescription apply_model_error(const model::RobotDescription& nominal,
                                          const ModelError& error) {
  model::RobotDescription plant = nominal;
  apply_body(plant.pelvis, error.bodies[0]);
  for (int s = 0; s < 2; ++s) {
    model::LegDescription& leg = plant.legs[s];
    apply_body(leg.thigh, error.bodies[1 + 2 * s]);
    apply_body(leg.shin, error.bodies[2 + 2 * s]);
    leg.knee_position_m *= error.thigh_length_scale;
    leg.foot_center_m *= error.shin_length_scale;
  }
  // k_t and k_e are one constant in SI units: a weaker magnet lowers both.
  plant.motor.torque_constant_Nm_per_A *= error.motor_constant_scale;
  plant.motor.back_emf_constant_Vs_per_rad *= error.motor_constant_scale;
  plant.rotor_inertia_kgm2 *= error.rotor_inertia_scale;
  plant.joint_coulomb_friction_Nm *= error.coulomb_friction_scale;
  return plant;
}

}  // namespace stride::sim
