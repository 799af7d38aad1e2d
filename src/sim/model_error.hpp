// How the simulated robot differs from the description its controller is given (`sim.model_error`):
// the benchmark's model-mismatch trials (docs/benchmark.md) scale the plant's masses, inertias,
// link lengths, motor torque, rotor inertia and friction, and move its centres of mass, while the
// controller, the firmware's servo constants and the sensor models keep the nominal `robot`
// section. All factors 1 and offsets 0 (the default) leave the plant equal to the description.
#pragma once

#include <array>

#include "config/config.hpp"
#include "model/robot_description.hpp"

namespace stride::sim {

/// One body's error: mass and inertia scaled, COM moved (m, body frame).
struct BodyError {
  double mass_scale = 1.0;
  double inertia_scale = 1.0;
  std::array<double, 3> com_offset_m{};
};

/// Body order of `bodies`: pelvis, right thigh, right shin, left thigh, left shin.
inline constexpr int kNumBodies = 5;
inline constexpr std::array<const char*, kNumBodies> kBodyNames = {
    "pelvis", "right_thigh", "right_shin", "left_thigh", "left_shin"};

struct ModelError {
  std::array<BodyError, kNumBodies> bodies{};
  double thigh_length_scale = 1.0;  ///< hip-to-knee vector of both legs
  double shin_length_scale = 1.0;   ///< knee-to-foot vector of both legs
  /// Motor torque constant and back-EMF constant together (k_t = k_e in SI): the plant's motors
  /// give this factor times the torque per amp the servo's constants assume.
  double motor_constant_scale = 1.0;
  double rotor_inertia_scale = 1.0;     ///< reflected rotor inertia (MuJoCo armature)
  double coulomb_friction_scale = 1.0;  ///< gearbox dry friction
  bool identity() const;
};

/// Reads `sim.model_error` (absent: no error).
ModelError parse_model_error(const config::Section& sim);

/// The plant: `nominal` with `error` applied (motor constants re-derived, then scaled).
model::RobotDescription apply_model_error(const model::RobotDescription& nominal,
                                          const ModelError& error);

}  // namespace stride::sim
