#include "hw/hardware_robot.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "protocol/convert.h"
#include "protocol/host_convert.hpp"

namespace stride::hw {

namespace {

int us(double s) { return static_cast<int>(s * 1e6); }

// Whether the command would go on the wire (no NaN, negative gain or unknown mode).
bool command_encodes(const JointCommand& c) noexcept {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> scratch{};
  return protocol::encode_joint_command(c, 0, scratch.data(), scratch.size()) != 0;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

DeviceFactory DeviceFactory::linux_devices() {
  DeviceFactory f;
  f.i2c = [](const std::string& path) -> std::unique_ptr<I2cBus> {
    return std::make_unique<LinuxI2cBus>(path);
  };
  f.gpio = [](const GpioLineOptions& o) { return open_gpiod_line(o); };
  return f;
}

Sensors open_sensors(const HwParams& hw, const DeviceFactory& factory) {
  Sensors s;
  try {
    s.i2c = factory.i2c(hw.i2c_bus);
  } catch (const std::exception& e) {
    s.i2c_error = e.what();
  }
  auto open_imu = [&](const ImuConfig& cfg, std::unique_ptr<Icm20948>& out, std::string& err) {
    if (!s.i2c) {
      err = s.i2c_error;
      return;
    }
    try {
      auto imu = std::make_unique<Icm20948>(*s.i2c, cfg);
      imu->init();
      out = std::move(imu);
    } catch (const std::exception& e) {
      err = e.what();
    }
  };
  open_imu(hw.pelvis_imu, s.pelvis_imu, s.pelvis_error);
  open_imu(hw.boom_imu, s.boom_imu, s.boom_error);
  auto open_line = [&](const GpioLineOptions& o, std::unique_ptr<GpioInput>& out,
                       std::string& err) {
    try {
      out = factory.gpio(o);
    } catch (const std::exception& e) {
      err = e.what();
    }
  };
  open_line(hw.right_foot, s.right_foot, s.right_error);
  open_line(hw.left_foot, s.left_foot, s.left_error);
  return s;
}

void connect_firmware(const HwParams& hw, SerialPort& port, ProtocolClient& client) {
  port.open(hw.serial);
  client.send_delimiter();
  if (client.wait_telemetry(us(hw.first_telemetry_timeout_s))) return;
  const LinkStats s = client.stats();
  std::string why;
  if (s.bad_version > 0) {
    why = "the firmware speaks another protocol version (" + std::to_string(s.bad_version) +
          " frames rejected); flash the firmware of this checkout (docs/firmware.md)";
  } else if (s.corrupt > 0) {
    why = std::to_string(s.corrupt) + " corrupt frames, none valid: wrong baud (hw.serial.baud " +
          std::to_string(hw.serial.baud) + ") or not the stride firmware";
  } else {
    why = "nothing received: is the motor-controller firmware flashed (docs/firmware.md)?";
  }
  port.close();
  throw DeviceError(hw.serial.device + ": no telemetry within " +
                    fmt("%.1f s", hw.first_telemetry_timeout_s) + ": " + why);
}

HardwareRobot::HardwareRobot(const HwParams& hw, const model::RobotDescription& robot,
                             const HardwareOptions& options, Sensors sensors)
    : hw_(hw),
      robot_(robot),
      options_(options),
      sensors_(std::move(sensors)),
      client_(port_),
      pitch_filter_({robot.sensors.orientation_filter.kp_per_s,
                     robot.sensors.orientation_filter.ki_per_s2,
                     robot.sensors.orientation_filter.accel_gate_mps2, hw.gravity_mps2}),
      boom_speed_(robot.boom.radius_m, hw.boom_speed_sign, robot.sensors.boom_speed_lowpass_hz),
      right_debounce_(robot.sensors.contact_debounce_s),
      left_debounce_(robot.sensors.contact_debounce_s),
      pelvis_failures_(hw.imu_max_failed_reads),
      boom_failures_(hw.imu_max_failed_reads) {
  for (int j = 0; j < kNumJoints; ++j) {
    plausibility_.joint_min_rad[j] = robot.joint_range(j).min;
    plausibility_.joint_max_rad[j] = robot.joint_range(j).max;
  }
  plausibility_.joint_range_margin_rad = hw.joint_range_margin_rad;
  plausibility_.max_joint_speed_radps = hw.max_joint_speed_radps;
  counts_per_rad_ = robot.sensors.encoder_counts_per_rev / (2.0 * std::numbers::pi);
  period_s_ = 1.0 / options.rate_hz;
  const double ratio = options.rate_hz / hw.link_rate_hz;
  if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6) {
    throw std::invalid_argument("hw.serial.link_rate_hz " + fmt("%g", hw.link_rate_hz) +
                                " must divide the control rate (" + fmt("%g", options.rate_hz) +
                                " Hz) into whole cycles");
  }
  link_period_cycles_ = static_cast<int>(std::lround(ratio));
  // What this robot measures: the boom axis (integrated from the boom IMU's speed), the pelvis
  // pitch, the joints and the motor voltages (the firmware's duty times the bus voltage). No
  // current or torque sensor, no COM, feet or push ground truth: the metrics write those null.
  constexpr DiagnosticSource kAbsent = DiagnosticSource::kAbsent;
  DiagnosticFields& f = diag_.fields;
  f.base_z = f.com = f.current = f.torque = f.feet = f.push = f.servo_flags = f.collapsed = kAbsent;
}

HardwareRobot::~HardwareRobot() {
  if (state_ == HwState::kArmed) stop();
}

std::string_view name(HwState s) {
  switch (s) {
    case HwState::kIdle:
      return "idle";
    case HwState::kStarted:
      return "started";
    case HwState::kArmed:
      return "armed";
    case HwState::kStopped:
      return "stopped";
  }
  return "?";
}

void HardwareRobot::latch_fault(const std::string& why) noexcept {
  if (fault_.empty()) fault_ = why;
}

JointCommand HardwareRobot::stop_command() const {
  JointCommand c;
  c.mode = options_.dry_run ? JointMode::kDisabled : JointMode::kDamping;
  c.kd_Nms_per_rad.fill(hw_.stop_damping_kd_Nms_per_rad);
  return c;
}

void handshake(const HwParams& hw, const model::RobotDescription& robot, SerialPort& port,
               ProtocolClient& client) {
  using namespace protocol;
  connect_firmware(hw, port, client);
  const int ack_us = us(hw.ack_timeout_s);
  auto acked = [&](const char* what) {
    if (!client.wait_ack(client.last_sent_seq(), ack_us)) {
      throw DeviceError(hw.serial.device + ": the firmware did not acknowledge " + what +
                        " within " + fmt("%.3f s", hw.ack_timeout_s));
    }
  };
  // A previous session may have left it armed (its watchdog has latched a fault since): a Config
  // is refused while armed.
  client.send_disarm();
  acked("Disarm");
  if (!client.send_config(firmware_config(hw, robot))) {
    throw DeviceError(hw.serial.device + ": the Config message could not be encoded");
  }
  acked("Config");
  const std::uint16_t st = client.telemetry().status;
  if ((st & kStatusConfigRejected) || !(st & kStatusConfigured)) {
    throw DeviceError(hw.serial.device +
                      ": the firmware rejected the Config (motor constants or joint limits of the "
                      "robot description, or hw.firmware values, outside its checks); status: " +
                      describe_status(st));
  }
}

std::array<std::int32_t, 4> zero_encoders(const HwParams& hw, const model::RobotDescription& robot,
                                          ProtocolClient& client) {
  const int ack_us = us(hw.ack_timeout_s);
  protocol::SetZeroSi zero{0x0F, {}};
  for (int j = 0; j < 4; ++j) zero.angle_rad[j] = static_cast<float>(hw.calibration_pose_rad[j]);
  auto signed_counts = [&](const protocol::TelemetryMsg& t) {
    std::array<std::int32_t, 4> c{};
    for (int j = 0; j < 4; ++j) {
      const bool inv = (hw.encoder_invert_mask >> j) & 1u;
      c[j] = inv ? -t.encoder_counts[j] : t.encoder_counts[j];
    }
    return c;
  };
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (!client.wait_telemetry(ack_us)) break;
    const auto before = signed_counts(client.telemetry());
    if (!client.send_set_zero(zero) || !client.wait_ack(client.last_sent_seq(), ack_us)) {
      throw DeviceError(hw.serial.device + ": SetZero was not acknowledged");
    }
    if (!(client.telemetry().status & protocol::kStatusZeroed)) {
      throw DeviceError(hw.serial.device + ": the firmware did not apply SetZero (armed?); " +
                        "status: " + describe_status(client.telemetry().status));
    }
    // The firmware zeroed at the counts of its cycle before the acknowledging telemetry; both
    // telemetries agree when the robot was still, so the host's offsets equal the firmware's.
    if (signed_counts(client.telemetry()) != before) continue;
    std::array<std::int32_t, 4> offsets{};
    for (int j = 0; j < 4; ++j) {
      offsets[j] = zero_offset_counts(before[j], hw.calibration_pose_rad[j],
                                      robot.sensors.encoder_counts_per_rev);
    }
    return offsets;
  }
  throw std::runtime_error(
      "the encoders kept moving while zeroing: hold the robot still in the calibration pose");
}

void HardwareRobot::start() { start(load_calibration(hw_.calibration_file)); }

void HardwareRobot::start(const Calibration& calibration) {
  using namespace protocol;
  if (state_ != HwState::kIdle) throw std::logic_error("HardwareRobot::start() called twice");
  handshake(hw_, robot_, port_, client_);
  const std::uint16_t st = client_.telemetry().status;
  // Encoder zero: the firmware's own (from the last SetZero) and the host's copy of its offsets.
  const bool zeroed = (st & kStatusZeroed) != 0;
  if (zeroed && calibration.has_encoders) {
    offsets_ = calibration.encoder_offset_counts;
  } else if (options_.dry_run) {
    const TelemetryMsg& t = client_.telemetry();
    for (int j = 0; j < 4; ++j) {
      const bool inv = (hw_.encoder_invert_mask >> j) & 1u;
      offsets_[j] = inv ? -t.encoder_counts[j] : t.encoder_counts[j];
    }
    notes_.push_back(std::string("stand-in: encoders ") +
                     (zeroed ? "zeroed but no calibration file (" + hw_.calibration_file + ")"
                             : "not zeroed since the firmware's reset") +
                     ": joint angles read 0 at the start pose (dry-run only)");
  } else {
    throw DeviceError(
        zeroed ? "no encoder calibration in " + hw_.calibration_file +
                     ": hold the robot in the calibration pose and run `stride hw calibrate`"
               : hw_.serial.device +
                     ": encoders not zeroed since the firmware's last reset: hold the robot in "
                     "the calibration pose and run `stride hw calibrate`");
  }
  // Sensors: absent ones are an error unless dry-run, where they get a stand-in.
  auto need = [&](bool present, const std::string& what, const std::string& err,
                  const std::string& stand_in) {
    if (present) return;
    if (!options_.dry_run) throw DeviceError(what + ": " + err);
    notes_.push_back("stand-in: " + what + " absent (" + err + ") -> " + stand_in);
  };
  need(sensors_.pelvis_imu != nullptr, "pelvis IMU", sensors_.pelvis_error,
       "pitch 0, pitch rate 0, accel (0, 0, g)");
  need(sensors_.boom_imu != nullptr, "boom IMU", sensors_.boom_error, "forward speed 0");
  need(sensors_.right_foot != nullptr, "right foot switch", sensors_.right_error,
       "never in contact");
  need(sensors_.left_foot != nullptr, "left foot switch", sensors_.left_error, "never in contact");
  auto calibrate = [&](Icm20948* imu, bool has_saved, const std::array<double, 3>& saved) {
    if (imu == nullptr) return;
    if (has_saved) imu->set_gyro_bias(saved);
    if (hw_.gyro_calibration_s <= 0.0) return;
    const double period = 0.005;
    const int n = std::max(1, static_cast<int>(hw_.gyro_calibration_s / period));
    try {
      imu->calibrate_gyro_bias(n, period, hw_.gyro_max_std_radps);
    } catch (const DeviceError&) {
      throw;
    } catch (const std::exception& e) {
      notes_.push_back(std::string(e.what()) +
                       (has_saved ? "; using the saved bias" : "; no saved bias: bias 0"));
    }
  };
  calibrate(sensors_.pelvis_imu.get(), calibration.has_pelvis_gyro_bias,
            calibration.pelvis_gyro_bias_radps);
  calibrate(sensors_.boom_imu.get(), calibration.has_boom_gyro_bias,
            calibration.boom_gyro_bias_radps);
  // Not armed here: the firmware's command watchdog runs from its Arm, and the first command may
  // come much later (a controller node still starting). write() arms right before the first one.
  last_telemetry_count_ = client_.telemetry_count();
  client_.reset_stats();
  state_ = HwState::kStarted;
}

bool HardwareRobot::poll_link(double now_s) noexcept {
  if (!port_.is_open()) {
    if (now_s - last_reconnect_try_s_ >= hw_.reconnect_interval_s) {
      last_reconnect_try_s_ = now_s;
      if (port_.reconnect()) client_.on_reconnect();
    }
    if (!port_.is_open()) return false;
  }
  const long jumps_before = client_.stats().seq_jumps;
  if (client_.poll(0) < 0) {
    latch_fault("serial link lost: " + port_.last_error());
    return false;
  }
  if (client_.telemetry_count() != last_telemetry_count_) {
    last_telemetry_count_ = client_.telemetry_count();
    last_telemetry_s_ = now_s;
    if (client_.stats().seq_jumps != jumps_before &&
        !(client_.telemetry().status & protocol::kStatusZeroed)) {
      latch_fault("the firmware reset (telemetry sequence restarted, encoders no longer zeroed)");
    }
  }
  return true;
}

void HardwareRobot::read_imus(Observation& obs, double dt_s) noexcept {
  const double g = hw_.gravity_mps2;
  if (Icm20948* imu = sensors_.pelvis_imu.get()) {
    ImuSample s;
    if (imu->read(s)) {
      pelvis_failures_.ok();
      if (!pitch_started_) {
        pitch_filter_.reset(s.accel_mps2);
        pitch_started_ = true;
      }
      obs.pelvis_pitch_rad = pitch_filter_.update(s.accel_mps2, s.gyro_radps[1], dt_s);
      obs.pelvis_pitch_rate_radps = s.gyro_radps[1];
      obs.pelvis_accel_mps2 = s.accel_mps2;
      const double range = imu->config().gyro_range_dps * std::numbers::pi / 180.0;
      if (sensing::gyro_saturated(s.gyro_radps, range)) {
        latch_fault(imu->where() + ": gyro saturated");
      }
    } else {
      ++imu_failed_reads_;
      obs.pelvis_pitch_rad = last_.pelvis_pitch_rad;
      obs.pelvis_pitch_rate_radps = last_.pelvis_pitch_rate_radps;
      obs.pelvis_accel_mps2 = last_.pelvis_accel_mps2;
      if (pelvis_failures_.fail()) {
        latch_fault(imu->where() + ": " + std::to_string(pelvis_failures_.count()) +
                    " reads failed in a row: " + imu->last_error());
      }
    }
  } else {
    obs.pelvis_pitch_rad = 0.0;
    obs.pelvis_pitch_rate_radps = 0.0;
    obs.pelvis_accel_mps2 = {0.0, 0.0, g};
  }
  if (Icm20948* imu = sensors_.boom_imu.get()) {
    ImuSample s;
    if (imu->read(s)) {
      boom_failures_.ok();
      obs.boom_forward_speed_mps = boom_speed_.update(s.gyro_radps[2], dt_s);
    } else {
      ++imu_failed_reads_;
      obs.boom_forward_speed_mps = last_.boom_forward_speed_mps;
      if (boom_failures_.fail()) {
        latch_fault(imu->where() + ": " + std::to_string(boom_failures_.count()) +
                    " reads failed in a row: " + imu->last_error());
      }
    }
  } else {
    obs.boom_forward_speed_mps = 0.0;
  }
}

void HardwareRobot::read_switches(Observation& obs, double now_s) noexcept {
  auto one = [&](GpioInput* in, sensing::Debouncer& d, bool last) {
    if (in == nullptr) return false;
    bool raw = false;
    if (!in->read(raw)) {
      latch_fault(in->name() + ": read failed: " + in->last_error());
      return last;
    }
    return d.update(raw, now_s);
  };
  obs.contact_right = one(sensors_.right_foot.get(), right_debounce_, last_.contact_right);
  obs.contact_left = one(sensors_.left_foot.get(), left_debounce_, last_.contact_left);
}

Observation HardwareRobot::read() {
  if (state_ == HwState::kIdle) throw std::logic_error("HardwareRobot::read() before start()");
  if (reads_++ == 0) {
    start_ns_ = monotonic_ns();
    last_telemetry_s_ = 0.0;
  }
  const double now = static_cast<double>(monotonic_ns() - start_ns_) * 1e-9;
  const double dt = period_s_;
  Observation obs = last_;
  obs.time_s = now;
  if (poll_link(now)) {
    const protocol::TelemetryMsg& t = client_.telemetry();
    protocol::TelemetrySi si{};
    protocol::telemetry_to_si(t, si);
    for (int j = 0; j < kNumJoints; ++j) {
      const bool inv = (hw_.encoder_invert_mask >> j) & 1u;
      const std::int32_t c = (inv ? -si.encoder_counts[j] : si.encoder_counts[j]) - offsets_[j];
      obs.joint_position_rad[j] = static_cast<double>(c) / counts_per_rad_;
      obs.joint_velocity_radps[j] = si.velocity_radps[j];
      diag_.voltage_V[j] = std::isfinite(si.duty[j])
                               ? si.duty[j] * (std::isfinite(si.bus_voltage_V)
                                                   ? si.bus_voltage_V
                                                   : robot_.motor_datasheet.voltage_nominal_V)
                               : 0.0;
    }
    obs.bus_voltage_V = std::isfinite(si.bus_voltage_V) ? si.bus_voltage_V
                                                        : robot_.motor_datasheet.voltage_nominal_V;
    if (t.status & protocol::kStatusFaultLatched) {
      latch_fault("firmware fault latched: " + describe_status(t.status));
    } else if (state_ == HwState::kArmed && !(t.status & protocol::kStatusArmed)) {
      latch_fault("the firmware is no longer armed: " + describe_status(t.status));
    }
  }
  // Between two frames (one per link period) the joints hold the last report,
  // as the simulation's link model does (docs/simulation.md, "The link to the motor controller").
  if (now - last_telemetry_s_ > hw_.telemetry_timeout_s) {
    latch_fault("no telemetry for " + fmt("%.1f ms", (now - last_telemetry_s_) * 1e3) + " (limit " +
                fmt("%.1f ms", hw_.telemetry_timeout_s * 1e3) + ")");
  }
  read_imus(obs, dt);
  read_switches(obs, now);
  if (std::string why; !sensing::plausible(obs, plausibility_, why)) {
    latch_fault("implausible sensor: " + why);
  }
  obs.link_ok = fault_.empty();
  diag_.q_rad = obs.joint_position_rad;
  diag_.qd_radps = obs.joint_velocity_radps;
  diag_.base_xd_mps = obs.boom_forward_speed_mps;
  diag_.base_x_m += obs.boom_forward_speed_mps * dt;
  diag_.pitch_rad = obs.pelvis_pitch_rad;
  last_ = obs;
  return obs;
}

bool HardwareRobot::arm() noexcept {
  try {
    client_.send_arm();
    if (!client_.wait_ack(client_.last_sent_seq(), us(hw_.ack_timeout_s))) {
      latch_fault("the firmware did not acknowledge Arm within " +
                  fmt("%.3f s", hw_.ack_timeout_s) + " (never armed)");
      return false;
    }
    if (!(client_.telemetry().status & protocol::kStatusArmed)) {
      latch_fault("the firmware refused to arm; status: " +
                  describe_status(client_.telemetry().status));
      return false;
    }
    state_ = HwState::kArmed;
    was_armed_ = true;
    return true;
  } catch (...) {
    latch_fault("arming failed");
    return false;
  }
}

void HardwareRobot::write(const JointCommand& command) {
  if (state_ == HwState::kIdle || state_ == HwState::kStopped) return;
  if (!port_.is_open()) {
    ++writes_;
    return;
  }
  // The first command arms the firmware (its watchdog starts now, fed from this very command on);
  // a run that faulted before it, or whose command is invalid, never arms.
  const bool arm_pending = state_ == HwState::kStarted && !options_.dry_run && !was_armed_;
  if (arm_pending && fault_.empty() && command_encodes(command)) {
    if (!arm()) return;
    writes_ = 0;  // the first command goes out at once
  }
  JointCommand c = fault_.empty() ? command : stop_command();
  if (options_.dry_run) c.mode = JointMode::kDisabled;
  // The firmware takes every n-th command (its control rate); more would overflow its RX ring.
  if (writes_++ % link_period_cycles_ != 0) return;
  const long invalid_before = client_.stats().commands_invalid;
  if (!client_.send_joint_command(c) && client_.stats().commands_invalid != invalid_before) {
    latch_fault(
        "the controller produced an invalid command (NaN/inf or negative gain); sent the "
        "stop command instead");
    client_.send_joint_command(stop_command());
  }
}

void HardwareRobot::stop() noexcept {
  if (state_ != HwState::kStarted && state_ != HwState::kArmed) return;
  try {
    const JointCommand c = stop_command();
    // stop_cycles commands at the firmware's command rate (once per link period), on absolute
    // deadlines of the control period.
    std::int64_t next = monotonic_ns();
    const auto period_ns = static_cast<std::int64_t>(period_s_ * 1e9);
    for (int i = 0; i < hw_.stop_cycles * link_period_cycles_; ++i) {
      if (!port_.is_open() && port_.reconnect()) client_.on_reconnect();
      if (i % link_period_cycles_ == 0 && port_.is_open() && client_.send_joint_command(c)) {
        ++stop_commands_sent_;
      }
      next += period_ns;
      timespec ts{static_cast<time_t>(next / 1000000000LL), static_cast<long>(next % 1000000000LL)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      client_.poll(0);
    }
    if (state_ == HwState::kArmed) {
      client_.send_disarm();
      client_.wait_ack(client_.last_sent_seq(), us(hw_.ack_timeout_s));
    }
  } catch (...) {
  }
  state_ = HwState::kStopped;
}

}  // namespace stride::hw
