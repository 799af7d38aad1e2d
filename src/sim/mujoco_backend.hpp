// MuJoCo back-end: the simulated STRIDE behind the same Backend interface as the hardware.
//
// Physics: the generated MJCF (model/mjcf.hpp) on MuJoCo 2.2.2. The boom is the x/z slides and
// pitch hinge of the pelvis (left out: the boom's circular path, its four-bar mass and inertia,
// the counterweights). Motors: DC motors with a 12 V limit and back-EMF: the voltage part of the
// motor law is the actuator (ctrl = terminal voltage), the back-EMF part is joint damping that
// MuJoCo integrates implicitly. The joint servo (control/servo, the firmware's source) turns each
// JointCommand into voltages at every physics step from encoder-quantized positions. Sensors are
// reported as the hardware reports them: encoder counts; the IMUs' raw gyro and accelerometer
// samples and the switches' lines, through the host's own pitch filter, boom-speed low-pass and
// debouncer (sensing/). The host's fault checks (sensing/host_checks.hpp) run on them as
// HardwareRobot runs them, and the motor controller's command watchdog (control/servo/safety.h) on
// the commands that reach it; injected faults (sim/faults.hpp) break the sensors and the link
// where the robot's would break. write() advances one control period: the loop is lockstep and
// deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "control/servo/joint_servo.h"
#include "control/servo/safety.h"
#include "core/interfaces.hpp"
#include "model/mjcf.hpp"
#include "model/planar_model.hpp"
#include "model/rig_description.hpp"
#include "model/robot_description.hpp"
#include "sensing/estimators.hpp"
#include "sensing/host_checks.hpp"
#include "sim/faults.hpp"
#include "sim/mujoco_loader.hpp"
#include "sim/propellers.hpp"
#include "sim/sensor_models.hpp"
#include "sim/sim_params.hpp"
#include "sim/terrain.hpp"

namespace stride::sim {

/// The simulation's telemetry (beyond Diagnostics): the terrain material under each foot (index
/// into sim.terrain.materials, -1 the rigid floor), the DShot throttle each propeller is sent, and
/// the run's constant sensor errors drawn from its seed (SensorErrors), so a run folder shows them;
/// then the state of the stack's safety: 1 while an injected fault acts, 1 once the host has
/// latched a fault, 1 once the motor controller has, 1 while every motor is damped or braked.
enum SimTelemetryIndex : int {
  kTelTerrainRight = 0,
  kTelTerrainLeft,
  kTelThrottleX,
  kTelThrottleZ,
  kTelEncoderZero,  // 4 joints, kJointNames order
  kTelPelvisGyroBias = kTelEncoderZero + kNumJoints,
  kTelPelvisAccelBias,  // x, y, z
  kTelBoomGyroBias = kTelPelvisAccelBias + 3,
  kTelFaultActive,
  kTelHostFault,
  kTelFirmwareFault,
  kTelMotorsSafe,
  kNumSimTelemetry,
};
inline constexpr std::array<std::string_view, kNumSimTelemetry> kSimTelemetryNames = {
    "terrain_right",
    "terrain_left",
    "push_throttle_x",
    "push_throttle_z",
    "encoder_zero_right_hip_rad",
    "encoder_zero_right_knee_rad",
    "encoder_zero_left_hip_rad",
    "encoder_zero_left_knee_rad",
    "pelvis_gyro_bias_radps",
    "pelvis_accel_bias_x_mps2",
    "pelvis_accel_bias_y_mps2",
    "pelvis_accel_bias_z_mps2",
    "boom_gyro_bias_radps",
    "fault_active",
    "host_fault",
    "firmware_fault",
    "motors_safe"};

class MujocoBackend final : public Backend {
 public:
  /// Builds the model from the robot's description, the propellers from the rig's; throws
  /// std::runtime_error on a bad model.
  MujocoBackend(const model::RobotDescription& robot, const model::RigDescription& rig,
                const SimParams& params, std::uint64_t seed);

  Observation read() override;
  void write(const JointCommand& command) override;
  void stop() noexcept override;
  const Diagnostics* diagnostics() const override { return &diag_; }
  std::span<const std::string_view> telemetry_names() const override { return kSimTelemetryNames; }
  std::span<const double> telemetry() const override { return telemetry_; }
  /// The injected faults (sim.faults) and what the host and the motor controller made of them.
  const FaultReport* fault_report() const override { return &fault_report_; }
  /// The fault the simulated host latched, as HardwareRobot::fault() says it ("" if none).
  const std::string& host_fault() const { return host_fault_; }

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  /// Adds an external force (N) on the pelvis at the pitch axis, on top of the propellers, for
  /// the following control periods (e.g. a viewer's interactive push).
  void set_pelvis_force(double fx_N, double fz_N) { pelvis_force_ = {fx_N, fz_N}; }
  const TerrainParams& terrain() const { return params_.terrain; }
  /// The generated track (seeded from the run seed) whose pieces the model holds near the robot.
  const TerrainTrack& terrain_track() const { return track_; }
  const DisturbanceRig& disturbance_rig() const { return rig_; }
  /// True once the operator has let go of the robot.
  bool released() const { return released_; }
  /// Physics steps per control period.
  int substeps() const { return substeps_; }
  /// kd of stop()'s damping command (sim.motors.safe_damping_kd_Nms_per_rad).
  double safe_damping_kd() const { return params_.safe_damping_kd_Nms_per_rad; }
  /// The constant encoder zero and IMU bias errors of this run, drawn from its seed
  /// (SeedStream::kSensorErrors, spreads robot.sensors.*_std_*); all 0 without sensor noise.
  const SensorErrors& sensor_errors() const { return sensor_errors_; }

 private:
  /// One link frame's command, as the servo will receive it, and the write() it arrives at.
  struct InFlightCommand {
    long arrives_at_write = 0;
    std::array<servo::FixedServoCommand, kNumJoints> joints{};
  };

  void physics_step();
  /// The command through the wire format, as the hardware back-end sends it.
  static InFlightCommand encode_command(const JointCommand& command, long arrives_at_write);
  void take_command(const InFlightCommand& command);
  /// The host's fault latch, as HardwareRobot keeps it: the first fault's reason stays, and from
  /// then on link_ok is false and every command is replaced by the stop command.
  void latch_host_fault(const std::string& why, double t_s);
  /// One read of both IMUs, as HardwareRobot::read_imus: a failed read holds the last values.
  void read_imus(Observation& o, double t_s);
  /// The firmware's millisecond tick at physics time t_s (its watchdog's clock).
  static std::uint32_t firmware_ms(double t_s);
  void update_truth();
  void foot_forces(std::array<double, 2>& out) const;

  model::RobotDescription robot_;  // what the firmware's constants and the sensors assume
  SimParams params_;
  model::RobotDescription plant_;  // what is simulated: robot_ with sim.model_error applied
  model::PlanarModel planar_;
  model::ModelData planar_data_;
  TerrainTrack track_;  // before model_: the model is built from its XML
  MjModelPtr model_;
  MjDataPtr data_;
  int substeps_ = 1;
  long physics_steps_ = 0;  // since construction: the servo's sampling phase
  std::array<int, 2> foot_geom_{};
  int accel_adr_ = -1;
  servo::MotorParams motor_{};        // the firmware's (robot_), for the servo's constants
  servo::MotorParams plant_motor_{};  // the plant's, for the reported torque and current
  // The firmware's integer servo constants, derived once (as the firmware does per Config).
  std::array<servo::FixedJointLimits, kNumJoints> fixed_limits_{};
  servo::FixedMotorDrive fixed_drive_{};
  servo::FixedVelocityParams extrapolation_{};  // the servo period's q_des extrapolation scale
  SensorErrors sensor_errors_;                  // before the sensor models built from it
  std::array<EncoderModel, kNumJoints> encoders_;
  PelvisImuModel imu_;
  // The pelvis IMU's low-pass state, updated every physics step while released.
  double imu_gyro_alpha_ = 1.0, imu_accel_alpha_ = 1.0;  // per physics step
  std::array<double, 3> imu_accel_lp_mps2_{};
  double imu_rate_lp_radps_ = 0.0;
  BoomImuModel boom_imu_;
  std::array<ContactSwitchModel, 2> switches_;
  // The host's processing of the IMUs and switches, as HardwareRobot runs it (sensing/).
  sensing::PitchFilter pitch_filter_;
  bool pitch_started_ = false;
  sensing::BoomSpeed boom_speed_;
  std::array<sensing::Debouncer, 2> debouncers_;
  DisturbanceRig rig_;
  std::array<servo::FixedServoCommand, kNumJoints> servo_cmd_{};  // as received over the wire
  std::uint8_t command_age_ = 0;  // servo ticks since the last command (q_des extrapolation)
  // Commands on their way to the servo (sim.motors.link_latency_s, plus any injected delay): a
  // ring sized at construction for the longest latency the run can see, oldest first.
  std::vector<InFlightCommand> in_flight_;
  int in_flight_head_ = 0;
  int in_flight_count_ = 0;
  long writes_ = 0;  // write() calls: the link takes every link_period_cycles-th
  long reads_ = 0;   // read() calls: the joints are reported at the same cadence
  std::array<double, kNumJoints> reported_q_rad_{}, reported_qd_radps_{};
  Diagnostics diag_;
  std::array<double, kNumSimTelemetry> telemetry_{-1.0, -1.0};  // the rest set by the constructor
  // The host's fault checks (sensing/host_checks.hpp) and its latch.
  sensing::PlausibilityLimits plausibility_;
  sensing::FailedReads pelvis_failures_, boom_failures_;
  std::string host_fault_;
  JointCommand stop_command_;  // HardwareRobot's stop command: damping, safe_damping_kd
  // What the host holds when an IMU read fails.
  double last_pitch_rad_ = 0.0, last_pitch_rate_radps_ = 0.0, last_boom_speed_mps_ = 0.0;
  std::array<double, 3> last_accel_mps2_{};
  // The motor controller's arming state and command watchdog (the firmware's source); armed at the
  // host's first command, as HardwareRobot arms it.
  servo::Safety firmware_{};
  bool armed_once_ = false;
  bool motors_driven_once_ = false;  // some motor was driven by an active command at some tick
  FaultInjector faults_;
  int first_fault_ = -1;  // index into faults_.faults() of the first to start
  FaultReport fault_report_;
  std::array<double, 2> pelvis_force_{};
  // Start sequence state.
  double hold_z_m_ = 0.0;
  bool lowering_done_ = false;
  double first_contact_s_ = -1.0;
  bool released_ = false;
};

}  // namespace stride::sim
