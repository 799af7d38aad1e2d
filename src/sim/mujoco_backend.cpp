#include "sim/mujoco_backend.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "control/servo/fixed_servo.h"
#include "control/servo/pwm_duty.h"
#include "protocol/host_convert.hpp"

namespace stride::sim {
namespace {

constexpr int kDofX = model::kDofX, kDofZ = model::kDofZ, kDofPitch = model::kDofPitch;

// What `stride hw calibrate` and the start-up gyro calibration leave, one draw per seed; exact
// sensors have none.
SensorErrors draw_errors(const model::RobotDescription& r, bool noise, std::uint64_t seed) {
  SensorErrorSpread sigma;
  if (noise) {
    sigma.encoder_zero_rad = r.sensors.encoder_zero_offset_std_rad;
    sigma.pelvis_gyro_bias_radps = r.sensors.pelvis_imu.gyro_bias_std_radps;
    sigma.pelvis_accel_bias_mps2 = r.sensors.pelvis_imu.accel_bias_std_mps2;
    sigma.boom_gyro_bias_radps = r.sensors.boom_imu.gyro_bias_std_radps;
  }
  return draw_sensor_errors(sigma, stream_seed(seed, SeedStream::kSensorErrors));
}

std::array<EncoderModel, kNumJoints> make_encoders(const model::RobotDescription& r,
                                                   const SimParams& p, const SensorErrors& err) {
  EncoderParams e;
  e.counts_per_rev = r.sensors.encoder_counts_per_rev;
  e.sample_period_s = p.mjcf.timestep_s * p.servo_period_steps;  // sampled by the servo
  e.velocity_cutoff_hz = p.encoder_velocity_cutoff_hz;
  e.velocity_window_samples = p.encoder_velocity_window_samples;
  auto at = [&](int j) {
    EncoderParams ej = e;
    ej.zero_offset_rad = err.encoder_zero_rad[j];
    return EncoderModel(ej);
  };
  return {at(0), at(1), at(2), at(3)};
}

ImuNoiseParams imu_noise(const model::RobotDescription& r, bool noise, const SensorErrors& err) {
  ImuNoiseParams n;
  n.gyro_bias_radps = err.pelvis_gyro_bias_radps;
  n.accel_bias_mps2 = err.pelvis_accel_bias_mps2;
  if (!noise) return n;
  n.gyro_noise_std_radps = r.sensors.pelvis_imu.gyro_noise_radps;
  n.accel_noise_std_mps2 = r.sensors.pelvis_imu.accel_noise_mps2;
  return n;
}

BoomImuParams boom_imu(const model::RobotDescription& r, bool noise, const SensorErrors& err) {
  BoomImuParams n;
  n.radius_m = r.boom.radius_m;
  n.gyro_bias_radps = err.boom_gyro_bias_radps;
  if (noise) n.gyro_noise_std_radps = r.sensors.boom_imu.gyro_noise_radps;
  return n;
}

ContactSwitchParams switch_params(const model::RobotDescription& r, bool noise) {
  return {r.sensors.contact_force_threshold_N, noise ? r.sensors.contact_bounce_s : 0.0};
}

sensing::PitchFilterParams pitch_filter_params(const model::RobotDescription& r, double g) {
  const model::OrientationFilterSpec& f = r.sensors.orientation_filter;
  return {f.kp_per_s, f.ki_per_s2, f.accel_gate_mps2, g};
}

// The track's rigid pieces behave like the floor they replace.
TerrainParams with_rigid_floor(TerrainParams t, const model::RobotDescription& r,
                               const model::MjcfOptions& o) {
  t.rigid.name = "rigid";
  t.rigid.friction = o.floor_friction_overrides ? o.floor_friction : r.foot_friction;
  t.rigid.solref = o.contact_solref;
  t.rigid.solimp = o.contact_solimp;
  return t;
}

}  // namespace

MujocoBackend::MujocoBackend(const model::RobotDescription& robot, const model::RigDescription& rig,
                             const SimParams& params, std::uint64_t seed)
    : robot_(robot),
      params_(params),
      plant_(apply_model_error(robot, params.model_error)),
      planar_(model::make_planar_model(plant_, params.mjcf.gravity_mps2)),
      track_(with_rigid_floor(params.terrain, plant_, params.mjcf), terrain_seed(seed)),
      model_(load_mjcf_string(model::generate_mjcf(plant_,
                                                   [&] {
                                                     model::MjcfOptions o = params.mjcf;
                                                     if (!track_.empty())
                                                       o.floor_height_m = -params.terrain.depth_m;
                                                     o.worldbody_extra_xml += track_.xml();
                                                     return o;
                                                   }()))),
      data_(make_data(model_.get())),
      sensor_errors_(draw_errors(robot, params.sensor_noise, seed)),
      encoders_(make_encoders(robot, params, sensor_errors_)),
      imu_(imu_noise(robot, params.sensor_noise, sensor_errors_),
           stream_seed(seed, SeedStream::kPelvisImu)),
      boom_imu_(boom_imu(robot, params.sensor_noise, sensor_errors_),
                stream_seed(seed, SeedStream::kBoomImu)),
      switches_{ContactSwitchModel(switch_params(robot, params.sensor_noise),
                                   stream_seed(seed, SeedStream::kContactBounceRight)),
                ContactSwitchModel(switch_params(robot, params.sensor_noise),
                                   stream_seed(seed, SeedStream::kContactBounceLeft))},
      pitch_filter_(pitch_filter_params(robot, params.mjcf.gravity_mps2)),
      // The simulated boom IMU is mounted the right way round: sign +1 (hw.i2c.boom_speed_sign).
      boom_speed_(robot.boom.radius_m, 1.0, robot.sensors.boom_speed_lowpass_hz),
      debouncers_{sensing::Debouncer(robot.sensors.contact_debounce_s),
                  sensing::Debouncer(robot.sensors.contact_debounce_s)},
      rig_(rig, params.disturbances, stream_seed(seed, SeedStream::kDisturbanceRig)),
      pelvis_failures_(params.host_checks.imu_max_failed_reads),
      boom_failures_(params.host_checks.imu_max_failed_reads),
      faults_(params.faults, stream_seed(seed, SeedStream::kFaults)) {
  track_.bind(model_.get());
  for (int j = 0; j < kNumJoints; ++j) {
    plausibility_.joint_min_rad[j] = robot.joint_range(j).min;
    plausibility_.joint_max_rad[j] = robot.joint_range(j).max;
  }
  plausibility_.joint_range_margin_rad = params.host_checks.joint_range_margin_rad;
  plausibility_.max_joint_speed_radps = params.host_checks.max_joint_speed_radps;
  stop_command_.mode = JointMode::kDamping;
  stop_command_.kd_Nms_per_rad.fill(params.safe_damping_kd_Nms_per_rad);
  servo::safety_init(firmware_);
  firmware_.timeout_ms = static_cast<std::uint16_t>(params.watchdog_timeout_ms);
  // At most one frame per cycle, none on the wire longer than the latency plus every injected
  // delay that may overlap: the ring never fills.
  int extra_delay = 0;
  for (const FaultSpec& f : params.faults) {
    if (f.type == FaultType::kLinkDelay) extra_delay += f.delay_cycles;
  }
  in_flight_.resize(static_cast<std::size_t>(params.link_latency_cycles + extra_delay + 2));
  first_fault_ = first_fault(params.faults);
  fault_report_.scheduled = static_cast<int>(params.faults.size());
  if (first_fault_ >= 0) {
    const FaultSpec& f = params.faults[static_cast<std::size_t>(first_fault_)];
    fault_report_.type = name(f.type);
    fault_report_.start_s = f.start_s;
    fault_report_.end_s = f.end_s();
  }
  for (int j = 0; j < kNumJoints; ++j) {
    telemetry_[kTelEncoderZero + j] = sensor_errors_.encoder_zero_rad[j];
  }
  telemetry_[kTelPelvisGyroBias] = sensor_errors_.pelvis_gyro_bias_radps;
  for (int k = 0; k < 3; ++k) {
    telemetry_[kTelPelvisAccelBias + k] = sensor_errors_.pelvis_accel_bias_mps2[k];
  }
  telemetry_[kTelBoomGyroBias] = sensor_errors_.boom_gyro_bias_radps;
  telemetry_[kTelFaultActive] = 0.0;
  telemetry_[kTelHostFault] = 0.0;
  telemetry_[kTelFirmwareFault] = 0.0;
  telemetry_[kTelMotorsSafe] = 1.0;  // disabled until the first command arrives
  substeps_ = static_cast<int>(std::lround(params_.control_period_s / model_->opt.timestep));
  const auto alpha = [&](double hz) {
    return hz > 0.0 ? 1.0 - std::exp(-2.0 * std::numbers::pi * hz * model_->opt.timestep) : 1.0;
  };
  imu_gyro_alpha_ = alpha(robot.sensors.pelvis_imu.gyro_lowpass_hz);
  imu_accel_alpha_ = alpha(robot.sensors.pelvis_imu.accel_lowpass_hz);
  for (int s = 0; s < 2; ++s) {
    foot_geom_[s] = mj_name2id(model_.get(), mjOBJ_GEOM, model::kMjcfFootGeoms[s].data());
    if (foot_geom_[s] < 0) throw std::runtime_error("generated MJCF has no foot geom");
  }
  const int accel = mj_name2id(model_.get(), mjOBJ_SENSOR, model::kMjcfImuAccelSensor.data());
  if (accel < 0) throw std::runtime_error("generated MJCF has no IMU accelerometer");
  accel_adr_ = model_->sensor_adr[accel];

  const auto& m = robot_.motor;
  const auto motor_params = [](const model::MotorConstants& c) {
    return servo::MotorParams{
        static_cast<float>(c.resistance_ohm), static_cast<float>(c.torque_constant_Nm_per_A),
        static_cast<float>(c.back_emf_constant_Vs_per_rad), static_cast<float>(c.gear_ratio),
        static_cast<float>(c.voltage_limit_V)};
  };
  motor_ = motor_params(m);
  plant_motor_ = motor_params(plant_.motor);
  // The constants the firmware derives from its Config, from the same description.
  const servo::EncoderConfig encoder{static_cast<float>(robot_.sensors.encoder_counts_per_rev)};
  for (int j = 0; j < kNumJoints; ++j) {
    const auto r = robot_.joint_range(j);
    const servo::JointLimits limits{
        static_cast<float>(r.min), static_cast<float>(r.max), static_cast<float>(m.torque_max_Nm()),
        static_cast<float>(m.duty_max), static_cast<float>(params_.servo_limit_margin_rad)};
    fixed_limits_[j] = servo::fixed_joint_limits_derive(limits, encoder);
    if (!fixed_limits_[j].valid) {
      throw std::invalid_argument("joint " + std::to_string(j) +
                                  ": limits, torque limit or encoder do not fit the firmware's "
                                  "integer servo (|limit| <= 3.2767 rad, tau_max <= 1000 N m)");
    }
    servo_cmd_[j] = {servo::kModeDisabled, 0, 0, 0, 0, 0};
  }
  fixed_drive_ = servo::fixed_motor_drive_derive(motor_, static_cast<float>(params_.bus_voltage_V));
  if (!fixed_drive_.valid) {
    throw std::invalid_argument(
        "motor constants at sim.motors.bus_voltage_V do not fit the "
        "firmware's integer servo");
  }
  extrapolation_ = servo::fixed_velocity_derive(
      {0.0f, 1}, encoder, static_cast<float>(params_.mjcf.timestep_s * params_.servo_period_steps));

  // Start: straight legs, held so that the feet clear the floor by clearance_m.
  mj_resetData(model_.get(), data_.get());
  model::ModelData pd;
  model::forward_kinematics(planar_, model::Vector7::Zero(), pd);
  const double lowest =
      std::min(pd.foot_contact_m[0].y(), pd.foot_contact_m[1].y());  // (x, z) pairs
  hold_z_m_ = -lowest + params_.start.clearance_m;
  data_->qpos[kDofZ] = hold_z_m_;
  track_.update(model_.get(), 0.0);
  mj_forward(model_.get(), data_.get());
  for (int j = 0; j < kNumJoints; ++j) encoders_[j].reset(0.0, 0.0);
  diag_.push_start_s = rig_.active() ? rig_.first_start_s() : NAN;
  update_truth();
}

void MujocoBackend::foot_forces(std::array<double, 2>& out) const {
  out = {0.0, 0.0};
  mjtNum f[6];
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    for (int s = 0; s < 2; ++s) {
      if (c.geom1 == foot_geom_[s] || c.geom2 == foot_geom_[s]) {
        mj_contactForce(model_.get(), data_.get(), i, f);
        out[s] += std::abs(f[0]);  // normal component in the contact frame
      }
    }
  }
}

void MujocoBackend::physics_step() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  const double t = d->time;
  // The operator's hands: x and pitch held, z held then lowered, all let go after touchdown.
  if (!released_) {
    if (t >= params_.start.hold_s && !lowering_done_) {
      hold_z_m_ -= params_.start.lower_speed_mps * m->opt.timestep;
    }
    d->qpos[kDofX] = 0.0;
    d->qvel[kDofX] = 0.0;
    d->qpos[kDofPitch] = 0.0;
    d->qvel[kDofPitch] = 0.0;
    if (!lowering_done_) {
      d->qpos[kDofZ] = hold_z_m_;
      d->qvel[kDofZ] = t >= params_.start.hold_s ? -params_.start.lower_speed_mps : 0.0;
    }
    if (first_contact_s_ < 0.0 && (diag_.foot_force_N[0] > 0.0 || diag_.foot_force_N[1] > 0.0)) {
      first_contact_s_ = t;
      lowering_done_ = true;  // the weight goes onto the feet; z is free from here
    }
    if (first_contact_s_ >= 0.0 && t - first_contact_s_ >= params_.start.release_delay_s) {
      released_ = true;
    }
  }
  // Joint servo at the firmware's rate, on what the encoders report (as on the Arduino); its
  // voltages hold between its samples. Its watchdog ticks first, as in controller_cycle().
  std::uint32_t flags = 0;
  const bool servo_tick = physics_steps_++ % params_.servo_period_steps == 0;
  if (servo_tick) {
    servo::safety_tick(firmware_, firmware_ms(t));
    const bool enabled = servo::safety_enabled(firmware_);
    std::array<double, kNumJoints> duty{};
    bool driven = false;
    for (int j = 0; j < kNumJoints; ++j) {
      const int dof = model::dof_of_joint(j);
      if (faults_.has_encoder_faults()) {
        encoders_[j].set_error_counts(
            faults_.encoder_error(j, t, encoders_[j].counts(d->qpos[dof])));
      }
      encoders_[j].update(t, d->qpos[dof]);
      // What the firmware's servo sees: counts -> 1e-4 rad and its own velocity estimate.
      const bool ideal = params_.ideal_joint_sensing;
      const std::int16_t q_e4 =
          ideal ? servo::angle_e4_from_rad(static_cast<float>(d->qpos[dof]))
                : servo::fixed_counts_to_angle_e4(encoders_[j].last_counts(), fixed_limits_[j]);
      const std::int16_t qd_mradps =
          ideal ? servo::velocity_mradps_from_radps(static_cast<float>(d->qvel[dof]))
                : encoders_[j].velocity_mradps();
      // Disarmed or faulted, the firmware still runs the servo, disabled (its flags are reported).
      static constexpr servo::FixedServoCommand kOff = {servo::kModeDisabled, 0, 0, 0, 0, 0};
      servo::FixedServoCommand cmd = enabled ? servo_cmd_[j] : kOff;
      cmd.q_des_e4 = servo::fixed_extrapolate_q_des(cmd, command_age_, extrapolation_);
      const servo::FixedServoOutput out =
          servo::fixed_servo_update(cmd, q_e4, qd_mradps, fixed_limits_[j], fixed_drive_);
      // The bridge applies what its 20 kHz timer can: whole 1/800 periods (pwm_duty.h; exactly
      // h / 800, of which telemetry's 1e-4 units are a rounding).
      duty[j] = out.duty_e4 * 1e-4;
      if (params_.pwm_duty_quantization) {
        const servo::BridgeCommand bridge = servo::bridge_from_duty_e4(out.duty_e4);
        duty[j] =
            bridge.direction * static_cast<double>(bridge.high_clocks) / servo::kPwmPeriodClocks;
      }
      driven |= cmd.mode == servo::kModeActive && (out.flags & servo::kFlagPositionLimit) == 0;
      flags |= out.flags;
    }
    if (flags & servo::kFlagInvalidInput) {
      servo::safety_fault(firmware_, servo::kFaultInvalidCommand);
    }
    // Decided after all four joints, as the firmware does: a fault in one stops all of them now.
    const bool drive = servo::safety_enabled(firmware_);
    for (int j = 0; j < kNumJoints; ++j) d->ctrl[j] = drive ? duty[j] * params_.bus_voltage_V : 0.0;
    driven &= drive;
    motors_driven_once_ |= driven;
    telemetry_[kTelMotorsSafe] = driven ? 0.0 : 1.0;
    // The safe state after a fault: every motor damped or braked, having been driven before (the
    // motors are off until the first command arrives; that is no reaction to anything), or with
    // a fault latched before they ever were (caught before anything moved).
    const bool reacted = motors_driven_once_ || !host_fault_.empty() || firmware_.fault != 0;
    if (!driven && reacted && first_fault_ >= 0 && std::isnan(fault_report_.safe_state_s) &&
        t + 1e-9 >= fault_report_.start_s) {
      fault_report_.safe_state_s = t;
    }
    if (firmware_.fault != 0 && std::isnan(fault_report_.firmware_detected_s)) {
      fault_report_.firmware_detected_s = t;
      fault_report_.firmware_reason = protocol::describe_status(
          static_cast<std::uint16_t>(protocol::kStatusFaultLatched | firmware_.fault));
      telemetry_[kTelFirmwareFault] = 1.0;
    }
    if (command_age_ < 255) ++command_age_;
  }
  diag_.servo_flags |= flags;
  // Propellers on the boom: their thrust reaches the pelvis at the pitch axis (no pitch torque).
  rig_.step(t, m->opt.timestep);
  for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = 0.0;
  d->qfrc_applied[kDofX] = pelvis_force_[0] + rig_.state(model::PropellerAxis::kHorizontal).force_N;
  d->qfrc_applied[kDofZ] = pelvis_force_[1] + rig_.state(model::PropellerAxis::kVertical).force_N;
  mj_step(m, d);
  // The pelvis IMU's digital low-pass (the ICM-20948's DLPFs,
  // robot.sensors.pelvis_imu.*_lowpass_hz) runs on every physics step: a contact impulse reaches
  // the reading smoothed and delayed, as on the chip, not caught or missed depending on which
  // physics step a read falls on.
  if (released_) {
    for (int k = 0; k < 3; ++k) {
      imu_accel_lp_mps2_[k] +=
          imu_accel_alpha_ * (d->sensordata[accel_adr_ + k] - imu_accel_lp_mps2_[k]);
    }
    imu_rate_lp_radps_ += imu_gyro_alpha_ * (d->qvel[kDofPitch] - imu_rate_lp_radps_);
  }
  // The switches' contacts see every physics step.
  foot_forces(diag_.foot_force_N);
  switches_[0].update(d->time, diag_.foot_force_N[0]);
  switches_[1].update(d->time, diag_.foot_force_N[1]);
}

void MujocoBackend::update_truth() {
  const mjData* d = data_.get();
  model::Vector7 q, qd;
  for (int i = 0; i < model::kNq; ++i) {
    q[i] = d->qpos[i];
    qd[i] = d->qvel[i];
  }
  model::compute_jacobians(planar_, q, qd, planar_data_);
  diag_.base_x_m = q[kDofX];
  diag_.base_z_m = q[kDofZ];
  diag_.base_xd_mps = qd[kDofX];
  diag_.pitch_rad = q[kDofPitch];
  diag_.collapsed = released_ && q[kDofZ] < params_.fall_height_m;
  diag_.com_x_m = planar_data_.com_m.x();
  diag_.com_z_m = planar_data_.com_m.y();
  diag_.com_xd_mps = (planar_data_.com_jacobian.row(0) * qd)(0);
  for (int s = 0; s < 2; ++s) {
    diag_.foot_x_m[s] = planar_data_.foot_contact_m[s].x();
    // Slip is the velocity of the disc's material point at the contact, not of its centre: a
    // rolling foot moves its centre by r * shin rate without slipping.
    const int hip = model::dof_of_joint(hip_index(static_cast<Side>(s)));
    const double shin_rate = qd[kDofPitch] + qd[hip] + qd[hip + 1];
    diag_.foot_xd_mps[s] =
        (planar_data_.foot_jacobian[s].row(0) * qd)(0) - planar_.foot_radius_m * shin_rate;
    telemetry_[kTelTerrainRight + s] = material_at(params_.terrain, diag_.foot_x_m[s]);
  }
  for (int a = 0; a < model::kNumPropellers; ++a) {
    const PropellerState& ps = rig_.state(static_cast<model::PropellerAxis>(a));
    diag_.push_request_N[a] = ps.request_N;
    diag_.push_force_N[a] = ps.force_N;
    telemetry_[kTelThrottleX + a] = ps.throttle;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const int dof = model::dof_of_joint(j);
    const double v = d->ctrl[j];
    const double w = d->qvel[dof];
    diag_.q_rad[j] = q[dof];
    diag_.qd_radps[j] = w;
    diag_.voltage_V[j] = v;
    diag_.torque_Nm[j] =
        servo::voltage_to_torque(plant_motor_, static_cast<float>(v), static_cast<float>(w));
    diag_.current_A[j] =
        servo::current_A(plant_motor_, static_cast<float>(v), static_cast<float>(w));
  }
}

std::uint32_t MujocoBackend::firmware_ms(double t_s) {
  return static_cast<std::uint32_t>(std::lround(t_s * 1e3));
}

// Every caller checks host_fault_ first: the reason is text, and text after the first fault would
// be an allocation per cycle for nothing.
void MujocoBackend::latch_host_fault(const std::string& why, double t_s) {
  if (!host_fault_.empty()) return;
  host_fault_ = why;
  fault_report_.host_detected_s = t_s;
  fault_report_.host_reason = why;
  telemetry_[kTelHostFault] = 1.0;
}

void MujocoBackend::read_imus(Observation& o, double t_s) {
  const mjData* d = data_.get();
  const double dt = params_.control_period_s;
  ImuTruth truth;
  truth.pitch_rate_radps = d->qvel[kDofPitch];
  if (released_) {
    truth.pitch_rate_radps = imu_rate_lp_radps_;
    truth.accel_mps2 = imu_accel_lp_mps2_;
  } else {
    // Held by the operator, the robot is still: the IMU feels gravity only. (MuJoCo's
    // accelerometer would read the unsupported model's free fall: the hold overwrites the state
    // each step rather than constraining it.)
    const double g = params_.mjcf.gravity_mps2, pitch = d->qpos[kDofPitch];
    truth.accel_mps2 = {-g * std::sin(pitch), 0.0, g * std::cos(pitch)};
  }
  if (!released_) {  // the low-pass starts from the still robot's reading at the release
    imu_accel_lp_mps2_ = truth.accel_mps2;
    imu_rate_lp_radps_ = truth.pitch_rate_radps;
  }
  // Sampled whether or not a fault eats the read, so the noise streams stay aligned.
  ImuReading imu = imu_.sample(truth);
  const bool pelvis_ok = faults_.empty() || faults_.imu_read(ImuSite::kPelvis, t_s,
                                                             imu.pitch_rate_radps, &imu.accel_mps2);
  // The chip's output saturates at its full scale (a NaN stays NaN).
  const double pelvis_range = params_.pelvis_gyro_range_radps;
  if (imu.pitch_rate_radps > pelvis_range) imu.pitch_rate_radps = pelvis_range;
  if (imu.pitch_rate_radps < -pelvis_range) imu.pitch_rate_radps = -pelvis_range;
  if (pelvis_ok) {
    pelvis_failures_.ok();
    if (!pitch_started_) {  // the filter starts from the accelerometer's pitch, as on the robot
      pitch_filter_.reset(imu.accel_mps2);
      pitch_started_ = true;
    }
    o.pelvis_pitch_rad = pitch_filter_.update(imu.accel_mps2, imu.pitch_rate_radps, dt);
    o.pelvis_pitch_rate_radps = imu.pitch_rate_radps;
    o.pelvis_accel_mps2 = imu.accel_mps2;
    if (host_fault_.empty() && sensing::gyro_saturated({&imu.pitch_rate_radps, 1}, pelvis_range)) {
      latch_host_fault("pelvis IMU: gyro saturated", t_s);
    }
  } else {
    o.pelvis_pitch_rad = last_pitch_rad_;
    o.pelvis_pitch_rate_radps = last_pitch_rate_radps_;
    o.pelvis_accel_mps2 = last_accel_mps2_;
    if (pelvis_failures_.fail() && host_fault_.empty()) {
      latch_host_fault("pelvis IMU: " + std::to_string(pelvis_failures_.count()) +
                           " reads failed in a row: no answer (injected dropout)",
                       t_s);
    }
  }
  double yaw_rate = boom_imu_.sample(d->qvel[kDofX]);
  const bool boom_ok = faults_.empty() || faults_.imu_read(ImuSite::kBoom, t_s, yaw_rate, nullptr);
  const double boom_range = params_.boom_gyro_range_radps;
  if (yaw_rate > boom_range) yaw_rate = boom_range;
  if (yaw_rate < -boom_range) yaw_rate = -boom_range;
  if (boom_ok) {
    boom_failures_.ok();
    o.boom_forward_speed_mps = boom_speed_.update(yaw_rate, dt);
    if (host_fault_.empty() && sensing::gyro_saturated({&yaw_rate, 1}, boom_range)) {
      latch_host_fault("boom IMU: gyro saturated", t_s);
    }
  } else {
    o.boom_forward_speed_mps = last_boom_speed_mps_;
    if (boom_failures_.fail() && host_fault_.empty()) {
      latch_host_fault("boom IMU: " + std::to_string(boom_failures_.count()) +
                           " reads failed in a row: no answer (injected dropout)",
                       t_s);
    }
  }
  last_pitch_rad_ = o.pelvis_pitch_rad;
  last_pitch_rate_radps_ = o.pelvis_pitch_rate_radps;
  last_accel_mps2_ = o.pelvis_accel_mps2;
  last_boom_speed_mps_ = o.boom_forward_speed_mps;
}

Observation MujocoBackend::read() {
  const mjData* d = data_.get();
  Observation o;
  o.time_s = d->time;
  // The joints as the last telemetry frame reported them (the link's cadence, as on the robot),
  // and with the frame the firmware's status: a fault it latched reaches the host here.
  if (reads_++ % params_.link_period_cycles == 0) {
    for (int j = 0; j < kNumJoints; ++j) {
      const int dof = model::dof_of_joint(j);
      reported_q_rad_[j] = params_.ideal_joint_sensing ? d->qpos[dof] : encoders_[j].position_rad();
      reported_qd_radps_[j] =
          params_.ideal_joint_sensing ? d->qvel[dof] : encoders_[j].velocity_radps();
    }
    if (firmware_.fault != 0 && host_fault_.empty()) {
      latch_host_fault("firmware fault latched: " + fault_report_.firmware_reason, o.time_s);
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    o.joint_position_rad[j] = reported_q_rad_[j];
    o.joint_velocity_radps[j] = reported_qd_radps_[j];
  }
  // The IMUs and switches as HardwareRobot reads them, once per control cycle, through the same
  // pitch filter, boom-speed low-pass and debouncer (sensing/), then the same checks.
  read_imus(o, o.time_s);
  for (const Side s : {Side::kRight, Side::kLeft}) {
    const int i = static_cast<int>(s);
    bool line = switches_[i].read(o.time_s);
    if (!faults_.empty()) line = faults_.contact_line(s, o.time_s, line);
    const bool pressed = debouncers_[i].update(line, o.time_s);
    (s == Side::kRight ? o.contact_right : o.contact_left) = pressed;
  }
  o.bus_voltage_V = params_.bus_voltage_V;
  if (!faults_.empty()) {
    telemetry_[kTelFaultActive] =
        faults_.any_acting(o.time_s, params_.control_period_s) ? 1.0 : 0.0;
  }
  if (std::string why; host_fault_.empty() && !sensing::plausible(o, plausibility_, why)) {
    latch_host_fault("implausible sensor: " + why, o.time_s);
  }
  o.link_ok = host_fault_.empty();
  return o;
}

void MujocoBackend::write(const JointCommand& command) {
  const long k = writes_++;
  const double t = data_->time;
  // The host's side of the link, as HardwareRobot::write: a command that cannot go on the wire
  // latches a fault, and after a fault the stop command goes instead of the controller's. The
  // host's first command arms the firmware and starts its watchdog.
  if (host_fault_.empty()) {
    protocol::JointCommandMsg wire{};
    if (protocol::to_wire(command, wire) & protocol::kConvertInvalid) {
      latch_host_fault(
          "the controller produced an invalid command (NaN/inf or negative gain); sent the stop "
          "command instead",
          t);
    }
  }
  const JointCommand& sent = host_fault_.empty() ? command : stop_command_;
  if (!armed_once_) {
    armed_once_ = servo::safety_arm(firmware_, firmware_ms(t), host_fault_.empty());
  }
  // The link takes every link_period_cycles-th command (the hardware back-end sends only those);
  // it reaches the servo link_latency_cycles later, unless a fault delays, loses or never sends
  // it. The physics advances either way.
  if (k % params_.link_period_cycles == 0) {
    const long due = k + params_.link_latency_cycles;
    const FaultInjector::Frame frame =
        faults_.empty()
            ? FaultInjector::Frame{}
            : faults_.command_frame(t, t + params_.link_latency_cycles * params_.control_period_s);
    if (frame.sent && !frame.lost) {
      const int size = static_cast<int>(in_flight_.size());
      const int tail = (in_flight_head_ + in_flight_count_) % size;
      in_flight_[tail] = encode_command(sent, due + frame.extra_delay_cycles);
      ++in_flight_count_;  // sized for the longest latency the run can see: never full
    }
  }
  // First in, first out, as on a serial line: a frame that a delay held back holds back the
  // frames behind it.
  while (in_flight_count_ > 0 && in_flight_[in_flight_head_].arrives_at_write <= k) {
    take_command(in_flight_[in_flight_head_]);
    in_flight_head_ = (in_flight_head_ + 1) % static_cast<int>(in_flight_.size());
    --in_flight_count_;
  }
  diag_.servo_flags = 0;
  // Terrain near the robot into the model (moves only pieces no foot can reach yet).
  track_.update(model_.get(), data_->qpos[kDofX]);
  for (int i = 0; i < substeps_; ++i) physics_step();
  update_truth();
  if (!faults_.empty()) {
    int injected = 0;
    for (const FaultSpec& f : faults_.faults()) injected += f.start_s <= t + 1e-9 ? 1 : 0;
    fault_report_.injected = injected;
    fault_report_.detectable_s = faults_.detectable_s(first_fault_);
  }
}

MujocoBackend::InFlightCommand MujocoBackend::encode_command(const JointCommand& command,
                                                             long arrives_at_write) {
  // Through the wire format, as the hardware back-end sends it: the same quantization.
  InFlightCommand out;
  out.arrives_at_write = arrives_at_write;
  protocol::JointCommandMsg wire{};
  const bool invalid = (protocol::to_wire(command, wire) & protocol::kConvertInvalid) != 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const protocol::JointSetpointMsg& w = wire.joint[j];
    // write() sends the stop command instead of one the wire cannot carry; should one get here,
    // it reaches the servo as an invalid mode: duty 0 and kFlagInvalidInput, which the firmware
    // model latches as its invalid-command fault.
    out.joints[j] = {invalid ? std::uint8_t{0xFF} : wire.mode,
                     w.q_des_100urad,
                     w.qd_des_mradps,
                     w.kp_cNm_per_rad,
                     w.kd_mNms_per_rad,
                     w.tau_ff_mNm};
  }
  return out;
}

void MujocoBackend::take_command(const InFlightCommand& command) {
  servo_cmd_ = command.joints;
  command_age_ = 0;
  servo::safety_command(firmware_, firmware_ms(data_->time));
}

void MujocoBackend::stop() noexcept {
  const auto kd =
      static_cast<std::uint16_t>(std::lround(params_.safe_damping_kd_Nms_per_rad * 1e3));
  for (auto& c : servo_cmd_) c = {servo::kModeDamping, 0, 0, 0, kd, 0};
  in_flight_count_ = 0;  // nothing still on the wire may override the safe state
}

}  // namespace stride::sim
