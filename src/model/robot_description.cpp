#include "model/robot_description.hpp"

#include <numbers>

namespace stride::model {
namespace {

Eigen::Vector3d vec3(const config::Section& s, std::string_view key, double limit) {
  const auto v = s.numbers(key, 3, -limit, limit);
  return {v[0], v[1], v[2]};
}

Range range(const config::Section& s, std::string_view key, double lo, double hi) {
  const auto v = s.numbers(key, 2, lo, hi);
  if (v[0] >= v[1]) {
    s.fail(key, "lower bound must be below upper bound");
  }
  return {v[0], v[1]};
}

BodyInertia body(const config::Section& s) {
  BodyInertia b;
  b.mass_kg = s.number("mass_kg", 1e-4, 100.0);
  b.com_m = vec3(s, "com_m", 2.0);
  const auto in = s.numbers("inertia_kgm2", 6, -1.0, 1.0);
  for (int i = 0; i < 6; ++i) b.inertia_kgm2[i] = in[i];
  for (int i = 0; i < 3; ++i) {
    if (in[i] <= 0.0) s.fail("inertia_kgm2", "the moments Ixx, Iyy, Izz must be positive");
  }
  return b;
}

LegDescription leg(const config::Section& s) {
  LegDescription l;
  l.hip_position_m = vec3(s, "hip_position_m", 1.0);
  l.thigh = body(s.child("thigh"));
  l.knee_position_m = vec3(s, "knee_position_m", 1.0);
  l.shin = body(s.child("shin"));
  l.foot_center_m = vec3(s, "foot_center_m", 1.0);
  return l;
}

}  // namespace

MotorConstants derive_motor_constants(const MotorDatasheet& d, double duty_max) {
  constexpr double kKgCmToNm = 9.80665 / 100.0;
  MotorConstants m;
  m.gear_ratio = d.gear_ratio;
  m.voltage_limit_V = d.voltage_nominal_V;
  m.duty_max = duty_max;
  m.resistance_ohm = d.voltage_nominal_V / d.stall_current_A;
  const double stall_torque_Nm = d.stall_torque_kgcm * kKgCmToNm;
  m.torque_constant_Nm_per_A = stall_torque_Nm / d.stall_current_A / d.gear_ratio;
  const double no_load_speed_radps = d.no_load_speed_rpm * 2.0 * std::numbers::pi / 60.0;
  m.back_emf_constant_Vs_per_rad = (d.voltage_nominal_V - d.no_load_current_A * m.resistance_ohm) /
                                   no_load_speed_radps / d.gear_ratio;
  return m;
}

double RobotDescription::total_mass_kg() const {
  double m = pelvis.mass_kg;
  for (const auto& l : legs) m += l.thigh.mass_kg + l.shin.mass_kg;
  return m;
}

RobotDescription parse_robot_description(const config::Section& s) {
  RobotDescription r;
  r.name = s.string("name");
  const auto pelvis = s.child("pelvis");
  r.pelvis = body(pelvis);
  r.imu_position_m = vec3(pelvis, "imu_position_m", 1.0);
  const auto legs = s.child("legs");
  r.legs[static_cast<int>(Side::kRight)] = leg(legs.child("right"));
  r.legs[static_cast<int>(Side::kLeft)] = leg(legs.child("left"));
  const auto foot = s.child("foot");
  r.foot_radius_m = foot.number("radius_m", 0.001, 0.2);
  r.foot_friction = foot.number("friction", 0.01, 5.0);

  const auto boom = s.child("boom");
  r.boom.radius_m = boom.number("radius_m", 0.1, 10.0);
  r.boom.x_damping_Ns_per_m = boom.number("x_damping_Ns_per_m", 0.0, 1000.0);
  r.boom.z_damping_Ns_per_m = boom.number("z_damping_Ns_per_m", 0.0, 1000.0);
  r.boom.pitch_damping_Nms_per_rad = boom.number("pitch_damping_Nms_per_rad", 0.0, 100.0);
  r.boom.x_armature_kg = boom.number("x_armature_kg", 0.0, 100.0);
  r.boom.z_armature_kg = boom.number("z_armature_kg", 0.0, 100.0);
  r.boom.z_range_m = range(boom, "z_range_m", -5.0, 5.0);
  r.boom.pitch_range_rad = range(boom, "pitch_range_rad", -std::numbers::pi, std::numbers::pi);

  const auto joints = s.child("joints");
  r.hip_range_rad = range(joints.child("hip"), "range_rad", -std::numbers::pi, std::numbers::pi);
  r.knee_range_rad = range(joints.child("knee"), "range_rad", -std::numbers::pi, std::numbers::pi);
  r.joint_viscous_damping_Nms_per_rad = joints.number("viscous_damping_Nms_per_rad", 0.0, 100.0);
  r.joint_coulomb_friction_Nm = joints.number("coulomb_friction_Nm", 0.0, 100.0);
  r.rotor_inertia_kgm2 = joints.number("rotor_inertia_kgm2", 0.0, 1e-3);

  const auto motor = s.child("motor");
  r.motor_datasheet.gear_ratio = motor.number("gear_ratio", 1.0, 1000.0);
  r.motor_datasheet.voltage_nominal_V = motor.number("voltage_nominal_V", 1.0, 60.0);
  r.motor_datasheet.no_load_speed_rpm = motor.number("no_load_speed_rpm", 1.0, 100000.0);
  r.motor_datasheet.no_load_current_A = motor.number("no_load_current_A", 0.0, 100.0);
  r.motor_datasheet.stall_torque_kgcm = motor.number("stall_torque_kgcm", 0.1, 10000.0);
  r.motor_datasheet.stall_current_A = motor.number("stall_current_A", 0.01, 500.0);
  if (r.motor_datasheet.no_load_current_A >= r.motor_datasheet.stall_current_A) {
    motor.fail("no_load_current_A", "must be below motor.stall_current_A");
  }
  r.motor = derive_motor_constants(r.motor_datasheet, motor.number("duty_max", 0.05, 1.0));

  const auto sensors = s.child("sensors");
  r.sensors.encoder_counts_per_rev = sensors.number("encoder_counts_per_rev", 1.0, 1e7);
  r.sensors.encoder_zero_offset_std_rad = sensors.number("encoder_zero_offset_std_rad", 0.0, 0.1);
  const auto contact = sensors.child("contact_switch");
  r.sensors.contact_force_threshold_N = contact.number("force_threshold_N", 0.0, 1000.0);
  r.sensors.contact_debounce_s = contact.number("debounce_s", 0.0, 0.1);
  r.sensors.contact_bounce_s = contact.number("bounce_s", 0.0, 0.05);
  const auto imu = sensors.child("pelvis_imu");
  // The pitch is the orientation filter's output now, not a noisy truth (docs/simulation.md).
  for (const char* gone : {"pitch_noise_rad", "pitch_bias_rad"}) {
    if (imu.has(gone)) {
      imu.fail(gone, "gone: the pitch comes from the orientation filter (docs/simulation.md)");
    }
  }
  if (imu.has("gyro_bias_radps")) {
    imu.fail("gyro_bias_radps",
             "gone: the simulation draws the bias per seed with spread gyro_bias_std_radps");
  }
  r.sensors.pelvis_imu.gyro_noise_radps = imu.number("gyro_noise_radps", 0.0, 5.0);
  r.sensors.pelvis_imu.accel_noise_mps2 = imu.number("accel_noise_mps2", 0.0, 50.0);
  r.sensors.pelvis_imu.gyro_lowpass_hz = imu.number("gyro_lowpass_hz", 0.0, 10000.0);
  r.sensors.pelvis_imu.accel_lowpass_hz = imu.number("accel_lowpass_hz", 0.0, 10000.0);
  r.sensors.pelvis_imu.gyro_bias_std_radps = imu.number("gyro_bias_std_radps", 0.0, 0.5);
  const auto accel_bias = imu.numbers("accel_bias_std_mps2", 3, 0.0, 5.0);
  for (std::size_t k = 0; k < 3; ++k) r.sensors.pelvis_imu.accel_bias_std_mps2[k] = accel_bias[k];
  if (sensors.has("boom_speed_noise_mps")) {
    sensors.fail("boom_speed_noise_mps",
                 "replaced by boom_imu.gyro_noise_radps (the boom IMU's "
                 "yaw rate goes through the host's low-pass)");
  }
  const auto boom_imu = sensors.child("boom_imu");
  r.sensors.boom_imu.gyro_noise_radps = boom_imu.number("gyro_noise_radps", 0.0, 5.0);
  r.sensors.boom_imu.gyro_bias_std_radps = boom_imu.number("gyro_bias_std_radps", 0.0, 0.5);
  const auto of = sensors.child("orientation_filter");
  r.sensors.orientation_filter.kp_per_s = of.number("kp_per_s", 0.0, 100.0);
  r.sensors.orientation_filter.ki_per_s2 = of.number("ki_per_s2", 0.0, 100.0);
  r.sensors.orientation_filter.accel_gate_mps2 = of.number("accel_gate_mps2", 0.0, 100.0);
  r.sensors.boom_speed_lowpass_hz = sensors.number("boom_speed_lowpass_hz", 0.0, 500.0);
  return r;
}

RobotDescription load_robot_description(const std::string& path) {
  const auto cfg = config::Config::load_file(path);
  auto r = parse_robot_description(cfg.section(""));
  cfg.check_all_used();
  return r;
}

}  // namespace stride::model
