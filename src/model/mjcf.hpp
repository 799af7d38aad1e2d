// MJCF generation: the XML the simulation loads is written from the RobotDescription (no XML file
// in the repo, no number copied), so MuJoCo and the planar model cannot drift apart. Only the
// numerics of the simulation itself (step, solver, floor contact) come from MjcfOptions.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "model/robot_description.hpp"

namespace stride::model {

/// MJCF joint names in qpos/qvel order (= the planar model's q order).
inline constexpr std::array<std::string_view, 7> kMjcfJointNames = {
    "x", "z", "pitch", "right_hip", "right_knee", "left_hip", "left_knee"};
/// MJCF body names, in body-id order after the world (1..5).
inline constexpr std::array<std::string_view, 5> kMjcfBodyNames = {
    "pelvis", "right_thigh", "right_shin", "left_thigh", "left_shin"};
/// Sites at the foot disc centres (also the touch sensors' volumes), by Side.
inline constexpr std::array<std::string_view, 2> kMjcfFootSites = {"right_foot", "left_foot"};
/// Sites at the hip and knee joints (named like the joints), by Side.
inline constexpr std::array<std::string_view, 2> kMjcfHipSites = {"right_hip", "left_hip"};
inline constexpr std::array<std::string_view, 2> kMjcfKneeSites = {"right_knee", "left_knee"};
/// Collision spheres of the feet, by Side.
inline constexpr std::array<std::string_view, 2> kMjcfFootGeoms = {"right_foot", "left_foot"};
/// Touch sensors of the feet (normal force inside the foot site, N), by Side.
inline constexpr std::array<std::string_view, 2> kMjcfTouchSensors = {"right_touch", "left_touch"};
inline constexpr std::string_view kMjcfImuSite = "imu";
inline constexpr std::string_view kMjcfFloorGeom = "floor";
/// Pelvis IMU sensors on the imu site: orientation quaternion, gyro (rad/s), accelerometer (m/s^2).
inline constexpr std::string_view kMjcfImuQuatSensor = "imu_quat";
inline constexpr std::string_view kMjcfImuGyroSensor = "imu_gyro";
inline constexpr std::string_view kMjcfImuAccelSensor = "imu_accel";
// Actuators are named like the leg joints (kJointNames); jointpos/jointvel sensors are
// "<joint>_pos" / "<joint>_vel".

/// Simulation numerics of the generated model (filled from the sim config). Defaults reproduce
/// the upstream STRIDE MJCF's options, which the walking prototype was validated with.
struct MjcfOptions {
  double timestep_s = 0.0005;  ///< physics step; the joint PD must run at this rate
  /// "Euler" (damping is integrated implicitly, see the joint comment in mjcf.cpp), "RK4" or
  /// "implicit" (2.2.2 has no "implicitfast").
  std::string integrator = "Euler";
  /// "PGS", "CG" or "Newton". PGS as upstream: with at most two foot contacts it is cheap, and it
  /// is the solver the walking prototype was measured with.
  std::string solver = "PGS";
  int iterations = 50;         ///< constraint solver iterations (upstream 50)
  double gravity_mps2 = 9.81;  ///< magnitude along -z; pass the same to make_planar_model
  /// Sliding friction of the floor. MuJoCo 2.2.2 takes the larger of the two geoms' coefficients
  /// (equal priority), so the default 0 leaves the description's foot friction in charge; a value
  /// >= 0 with `floor_friction_overrides` set replaces it for foot-floor contacts (ice, carpet).
  double floor_friction = 0.0;
  /// Height of the floor plane. 0 normally; a terrain track lowers it and lays its own level
  /// surface (rigid boxes at z = 0, blocks filled to the brim) on top.
  double floor_height_m = 0.0;
  bool floor_friction_overrides = false;  ///< gives the floor geom contact priority over feet
  /// Contact solref (timeconst s, dampratio) and solimp (dmin, dmax, width m, mid, power), set on
  /// the floor and the feet alike because MuJoCo mixes the two geoms' values. MuJoCo defaults.
  std::array<double, 2> contact_solref = {0.02, 1.0};
  std::array<double, 5> contact_solimp = {0.9, 0.95, 0.001, 0.5, 2.0};
  /// Extra XML inserted verbatim into <worldbody> (terrain). Colliding terrain geoms should use
  /// contype="0" conaffinity="1" like the floor, so that they touch only the feet.
  std::string worldbody_extra_xml;
  /// Extra XML inserted verbatim into <asset> (terrain height fields).
  std::string asset_extra_xml;
  int offscreen_width_px = 1280;  ///< offscreen framebuffer for the recorder
  int offscreen_height_px = 720;
  double camera_distance_m = 1.2;  ///< side camera (name "side") tracking the robot's COM
};

/// The MJCF of the robot on its boom (see mjcf.cpp for the modelling choices). Throws
/// std::invalid_argument for an unknown integrator or solver name.
std::string generate_mjcf(const RobotDescription& robot, const MjcfOptions& options = {});

}  // namespace stride::model
