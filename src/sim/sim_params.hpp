// The `sim` section of a run's configuration (config/sim/default.yaml), validated: the
// simulation's own settings (physics numerics, sensors as reported, the link and servo rates, the
// start sequence, the terrain track, the scheduled pushes), and the seeds of its random parts.
// What is simulated comes from the descriptions the hardware shares: the robot
// (model/robot_description) and the disturbance rig (model/rig_description).
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "config/config.hpp"
#include "model/mjcf.hpp"
#include "sim/faults.hpp"
#include "sim/model_error.hpp"
#include "sim/propellers.hpp"
#include "sim/terrain.hpp"

namespace stride::sim {

/// How the simulated operator holds the robot at the start: held in the air (x, pitch fixed),
/// lowered until a foot touches, then let go.
struct StartParams {
  double hold_s = 0.5;           ///< time held still in the air
  double clearance_m = 0.02;     ///< foot clearance (straight legs) while held
  double lower_speed_mps = 0.1;  ///< lowering speed after hold_s
  double release_delay_s = 0.1;  ///< x and pitch are let go this long after the first contact
};

/// Longest link latency the back-end's command ring holds (control periods).
inline constexpr int kMaxLinkLatencyCycles = 64;

/// The host's fault checks as HardwareRobot applies them (sensing/host_checks.hpp), with the
/// values of the robot's `hw` section (`sim.host_checks`; config/sim/default.yaml says which).
struct HostCheckParams {
  double max_joint_speed_radps = 30.0;  ///< hw.safety.max_joint_speed_radps
  double joint_range_margin_rad = 0.5;  ///< hw.safety.joint_range_margin_rad
  int imu_max_failed_reads = 3;         ///< hw.i2c.imu_max_failed_reads
};

struct SimParams {
  model::MjcfOptions mjcf;
  double control_period_s = 0.001;
  /// false: exact sensors -- no noise, no drawn encoder zero or IMU bias errors, no switch bounce
  /// (still quantized, and still through the host's filters).
  bool sensor_noise = true;
  bool ideal_joint_sensing = false;  ///< true: true joint angles and velocities (no encoder)
  double encoder_velocity_cutoff_hz = 200.0;  ///< firmware velocity low-pass
  int encoder_velocity_window_samples = 20;   ///< firmware velocity difference window
  double bus_voltage_V = 12.0;
  double servo_limit_margin_rad = 0.2;
  /// The firmware's servo runs every this many physics steps (its output held in between):
  /// `motors.servo_rate_hz`, default the physics rate.
  int servo_period_steps = 1;
  /// The host <-> motor-controller link takes a command and reports the joints once every this
  /// many control periods (`motors.link_rate_hz`, the firmware's STRIDE_FW_LINK_HZ); between two
  /// the servo extrapolates q_des with qd_des and the observation holds the last report.
  int link_period_cycles = 1;
  /// The firmware's PWM applies the servo's duty in 1/800 steps (20 kHz timer, pwm_duty.h); the
  /// simulated motors get that quantized duty (`motors.pwm_duty_quantization`).
  bool pwm_duty_quantization = true;
  /// A command the controller computes at cycle k reaches the servo at cycle k + this
  /// (`motors.link_latency_s` in control periods): the link's transport and waits between the
  /// observation the controller used and the servo applying its command.
  int link_latency_cycles = 0;
  double safe_damping_kd_Nms_per_rad = 1.0;  ///< kd of stop()'s and the host's stop command
  /// The motor controller's command watchdog (`motors.watchdog_timeout_ms`, the firmware's
  /// hw.firmware.watchdog_timeout_ms): no command for this long latches a fault, motors braked.
  int watchdog_timeout_ms = 50;
  /// The IMUs' gyro full-scale ranges (`sensors.pelvis_gyro_range_dps`, `boom_gyro_range_dps`,
  /// as hw.i2c.*_imu.gyro_range_dps configure the chips): readings saturate there, and the host
  /// faults near it.
  double pelvis_gyro_range_radps = 500.0 * std::numbers::pi / 180.0;
  double boom_gyro_range_radps = 250.0 * std::numbers::pi / 180.0;
  HostCheckParams host_checks;
  /// `faults`: what this run breaks, and when (docs/simulation.md, "Fault injection").
  std::vector<FaultSpec> faults;
  double fall_height_m = 0.15;  ///< pitch axis below this: the robot has collapsed
  StartParams start;
  TerrainParams terrain;
  /// `disturbances`: the pushes this run schedules on the rig's propellers.
  std::vector<DisturbanceSchedule> disturbances;
  /// `model_error`: how the simulated robot differs from the `robot` section the controller and
  /// the servo's constants are given (identity by default).
  ModelError model_error;
};

/// Reads `sim` (physics, sensors, start, terrain, disturbances) given the rig that pushes (the
/// top-level `rig`: the scheduled pushes are checked against it), the controller's period and the
/// world's gravity.
SimParams parse_sim_params(const config::Section& sim, const model::RigDescription& rig,
                           double control_period_s, double gravity_mps2);

/// The simulation's random parts, each its own reproducible stream of one run seed (so that,
/// e.g., a terrain change leaves the sensor noise as it was).
enum class SeedStream : std::uint64_t {
  kPelvisImu = 1,
  kBoomImu = 2,
  kDisturbanceRig = 3,
  kTerrain = 4,
  // New streams go last: an enumerator's value is its stream, so the others keep their sequences.
  kSensorErrors = 5,        ///< the constant encoder zeros and IMU biases of the run
  kContactBounceRight = 6,  ///< the right foot switch's bounce
  kContactBounceLeft = 7,
  kFaults = 8,  ///< the injected faults' random parts, one sub-stream per entry of sim.faults
};
/// The seed of one stream for a run seed (splitmix64 finaliser).
std::uint64_t stream_seed(std::uint64_t run_seed, SeedStream stream);

/// The index-th sub-stream of a stream's seed (the same finaliser), e.g. one per injected fault,
/// so that adding a fault leaves the others' draws as they were.
std::uint64_t substream_seed(std::uint64_t stream_seed, std::uint64_t index);

/// The seed of the terrain track's grain layout for a run seed (what the back-end uses), so a
/// viewer can rebuild the exact track of a run.
std::uint64_t terrain_seed(std::uint64_t run_seed);

}  // namespace stride::sim
