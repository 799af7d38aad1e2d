// The shared vocabulary of stride: what a back-end measures (Observation) and what a controller
// commands (JointCommand). Everything is SI and radians; joint order is kJointNames.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace stride {

inline constexpr int kNumJoints = 4;
/// Joint order everywhere (arrays, logs, wire): right_hip, right_knee, left_hip, left_knee.
enum JointIndex : int { kRightHip = 0, kRightKnee = 1, kLeftHip = 2, kLeftKnee = 3 };
inline constexpr std::array<std::string_view, kNumJoints> kJointNames = {"right_hip", "right_knee",
                                                                         "left_hip", "left_knee"};

enum class Side : std::uint8_t { kRight = 0, kLeft = 1 };
constexpr Side other(Side s) { return s == Side::kRight ? Side::kLeft : Side::kRight; }
constexpr std::string_view name(Side s) { return s == Side::kRight ? "right" : "left"; }
/// Index of a leg's hip joint; the knee is hip + 1.
constexpr int hip_index(Side s) { return s == Side::kRight ? kRightHip : kLeftHip; }

using JointArray = std::array<double, kNumJoints>;

/// What the robot can measure, as the hardware reports it, with its timestamp.
/// Joint zero is straight legs; all joint axes are +y (pitch-positive rotates the foot backward).
struct Observation {
  double time_s = 0.0;
  JointArray joint_position_rad{};            ///< from encoder counts (quantized)
  JointArray joint_velocity_radps{};          ///< as the motor controller estimates it
  double pelvis_pitch_rad = 0.0;              ///< pelvis IMU orientation filter, +y rotation
  double pelvis_pitch_rate_radps = 0.0;       ///< pelvis IMU gyro y (bias and noise included)
  std::array<double, 3> pelvis_accel_mps2{};  ///< pelvis IMU accelerometer, pelvis frame
  double boom_forward_speed_mps = 0.0;        ///< boom IMU yaw rate times boom radius
  bool contact_right = false;                 ///< foot contact switches, debounced
  bool contact_left = false;
  double bus_voltage_V = 12.0;
  bool link_ok = true;  ///< false when the back-end lost its sensors or motor controller
};

/// Mode of a JointCommand, as in ros2_control / ODRI / the upstream ActuatorCmds.
enum class JointMode : std::uint8_t {
  kDisabled = 0,  ///< motor driver off (coasting)
  kDamping = 1,   ///< q_des/qd_des/kp/tau_ff ignored, pure damping with kd (safe state)
  kActive = 2,    ///< tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff
};

/// Per-joint set-point for the joint servo below the controller.
struct JointCommand {
  JointMode mode = JointMode::kDisabled;
  JointArray q_des_rad{};
  JointArray qd_des_radps{};
  JointArray kp_Nm_per_rad{};
  JointArray kd_Nms_per_rad{};
  JointArray tau_ff_Nm{};
};

}  // namespace stride
