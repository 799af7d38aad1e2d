// RobotDescription: the robot as config/robot/*.yaml describes it, as plain data.
// Everything else (planar model, MJCF, motor map, sensor models) is derived from this struct.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "config/config.hpp"
#include "core/types.hpp"

namespace stride::model {

/// Mass properties of one rigid body, in its own frame.
struct BodyInertia {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  /// Inertia about the COM: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] in kg m^2 (MuJoCo's fullinertia order).
  std::array<double, 6> inertia_kgm2{};
  double iyy() const { return inertia_kgm2[1]; }
};

/// One leg: hip joint on the pelvis, knee joint on the thigh, foot disc on the shin.
struct LegDescription {
  Eigen::Vector3d hip_position_m = Eigen::Vector3d::Zero();  ///< in the pelvis frame
  BodyInertia thigh;
  Eigen::Vector3d knee_position_m = Eigen::Vector3d::Zero();  ///< in the thigh frame
  BodyInertia shin;
  Eigen::Vector3d foot_center_m = Eigen::Vector3d::Zero();  ///< foot disc centre, shin frame
};

struct Range {
  double min = 0.0;
  double max = 0.0;
};

/// Datasheet values of the gearmotor (what config holds).
struct MotorDatasheet {
  double gear_ratio = 0.0;
  double voltage_nominal_V = 0.0;
  double no_load_speed_rpm = 0.0;
  double no_load_current_A = 0.0;
  double stall_torque_kgcm = 0.0;
  double stall_current_A = 0.0;
};

/// Electrical constants derived from a MotorDatasheet (see derive_motor_constants).
struct MotorConstants {
  double resistance_ohm = 0.0;
  double torque_constant_Nm_per_A = 0.0;      ///< k_t, motor side
  double back_emf_constant_Vs_per_rad = 0.0;  ///< k_e, motor side
  double gear_ratio = 0.0;                    ///< N
  double voltage_limit_V = 0.0;
  double duty_max = 1.0;
  /// (k_t N)(k_e N)/R: joint torque per joint speed from back-EMF with the winding driven.
  double back_emf_damping_Nms_per_rad() const {
    return torque_constant_Nm_per_A * gear_ratio * back_emf_constant_Vs_per_rad * gear_ratio /
           resistance_ohm;
  }
  /// k_t N / R: joint torque per applied volt at zero speed.
  double voltage_gain_Nm_per_V() const {
    return torque_constant_Nm_per_A * gear_ratio / resistance_ohm;
  }
  /// Stall torque at the joint at the voltage limit.
  double torque_max_Nm() const { return voltage_gain_Nm_per_V() * voltage_limit_V; }
};

/// R = V/I_stall, k_t N = tau_stall/I_stall, k_e N = (V - I_noload R)/omega_noload.
MotorConstants derive_motor_constants(const MotorDatasheet& d, double duty_max);

/// An IMU's errors as the host sees them after its start-up gyro calibration: white noise (1
/// sigma per sample) and the spread (1 sigma) of the constant biases the simulation draws once per
/// seed.
struct ImuNoise {
  double gyro_noise_radps = 0.0;
  double accel_noise_mps2 = 0.0;
  /// Bandwidths of the chip's digital low-passes on gyro and accelerometer (Hz; 0: none).
  double gyro_lowpass_hz = 0.0;
  double accel_lowpass_hz = 0.0;
  double gyro_bias_std_radps = 0.0;             ///< gyro bias left after the calibration
  std::array<double, 3> accel_bias_std_mps2{};  ///< accelerometer zero-g offset per axis (x, y, z)
};

/// The host's pelvis pitch filter (sensing::PitchFilter, a planar Mahony filter): hardware and
/// simulation run it with these gains.
struct OrientationFilterSpec {
  double kp_per_s = 0.0;         ///< proportional gain on the accelerometer's pitch error
  double ki_per_s2 = 0.0;        ///< integral gain (tracks the residual gyro bias)
  double accel_gate_mps2 = 0.0;  ///< accelerometer used only when | |a| - g | is below this
};

struct SensorSpec {
  double encoder_counts_per_rev = 0.0;
  /// Spread (1 sigma) of each joint encoder's zero after `stride hw calibrate` (rad).
  double encoder_zero_offset_std_rad = 0.0;
  double contact_force_threshold_N = 0.0;
  double contact_debounce_s = 0.0;
  /// How long a switch's line chatters after each make and break (s; 0: a clean edge).
  double contact_bounce_s = 0.0;
  ImuNoise pelvis_imu;
  ImuNoise boom_imu;  ///< only its gyro z (the yaw rate) is used
  OrientationFilterSpec orientation_filter;
  /// Cutoff of the first-order low-pass on boom radius x yaw rate (Hz; 0: none).
  double boom_speed_lowpass_hz = 0.0;
};

struct BoomDescription {
  double radius_m = 0.0;
  double x_damping_Ns_per_m = 0.0;
  double z_damping_Ns_per_m = 0.0;
  double pitch_damping_Nms_per_rad = 0.0;
  double x_armature_kg = 0.0;
  double z_armature_kg = 0.0;
  Range z_range_m;
  Range pitch_range_rad;
};

/// The whole robot. Legs are indexed by Side (0 right, 1 left).
struct RobotDescription {
  std::string name;
  BodyInertia pelvis;
  Eigen::Vector3d imu_position_m = Eigen::Vector3d::Zero();  ///< pelvis frame
  std::array<LegDescription, 2> legs;
  double foot_radius_m = 0.0;
  double foot_friction = 0.0;
  BoomDescription boom;
  Range hip_range_rad;
  Range knee_range_rad;
  double joint_viscous_damping_Nms_per_rad = 0.0;
  /// Dry (Coulomb) friction of motor and gearbox at the joint: a torque of this size opposes
  /// motion and holds the joint still below it (MuJoCo's joint frictionloss).
  double joint_coulomb_friction_Nm = 0.0;
  double rotor_inertia_kgm2 = 0.0;
  MotorDatasheet motor_datasheet;
  MotorConstants motor;
  SensorSpec sensors;

  const LegDescription& leg(Side s) const { return legs[static_cast<int>(s)]; }
  double total_mass_kg() const;
  /// Joint range of joint j (hip or knee).
  Range joint_range(int j) const { return j % 2 == 0 ? hip_range_rad : knee_range_rad; }
  /// Joint-side reflected rotor inertia, rotor inertia x N^2.
  double joint_armature_kgm2() const {
    return rotor_inertia_kgm2 * motor.gear_ratio * motor.gear_ratio;
  }
  /// Total joint damping seen by the physics: back-EMF (winding shorted or driven) + gearbox.
  double joint_damping_Nms_per_rad() const {
    return motor.back_emf_damping_Nms_per_rad() + joint_viscous_damping_Nms_per_rad;
  }
};

/// Reads and validates the `robot` section of a config.
RobotDescription parse_robot_description(const config::Section& robot);
/// Loads a robot YAML file on its own (tests, tools).
RobotDescription load_robot_description(const std::string& path);

}  // namespace stride::model
