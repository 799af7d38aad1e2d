#include "hw/hw_params.hpp"

#include <cmath>
#include <fstream>

#include "control/servo/motor_model.h"
#include "protocol/convert.h"

namespace stride::hw {

namespace {

std::uint8_t mask_of(const config::Section& s, const char* key) {
  const auto v = s.numbers(key, 4, 0.0, 1.0);
  std::uint8_t m = 0;
  for (int j = 0; j < 4; ++j) {
    if (v[static_cast<std::size_t>(j)] != 0.0 && v[static_cast<std::size_t>(j)] != 1.0) {
      s.fail(key, "entries must be 0 or 1");
    }
    if (v[static_cast<std::size_t>(j)] == 1.0) m = static_cast<std::uint8_t>(m | (1u << j));
  }
  return m;
}

ImuConfig parse_imu(const config::Section& s, const std::string& name) {
  ImuConfig c;
  c.name = name;
  c.address = static_cast<std::uint8_t>(s.integer("address", 0x08, 0x77));
  const auto axes = s.strings("axes");
  if (axes.size() != 3) s.fail("axes", "must list 3 chip axes, e.g. [x, y, z] or [-y, x, z]");
  int used = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    std::string a = axes[i];
    int sign = 1;
    if (!a.empty() && (a[0] == '-' || a[0] == '+')) {
      sign = a[0] == '-' ? -1 : 1;
      a = a.substr(1);
    }
    if (a != "x" && a != "y" && a != "z") {
      s.fail("axes", "'" + axes[i] + "' is not one of x, y, z, -x, -y, -z");
    }
    const int idx = a[0] - 'x';
    if (used & (1 << idx)) s.fail("axes", "each chip axis may appear once");
    used |= 1 << idx;
    c.axis_index[i] = idx;
    c.axis_sign[i] = sign;
  }
  c.gyro_range_dps =
      static_cast<int>(std::stoi(s.choice("gyro_range_dps", {"250", "500", "1000", "2000"})));
  c.accel_range_g = static_cast<int>(std::stoi(s.choice("accel_range_g", {"2", "4", "8", "16"})));
  c.gyro_dlpf = s.integer("gyro_dlpf", 0, 7);
  c.accel_dlpf = s.integer("accel_dlpf", 0, 7);
  c.sample_rate_divider = s.integer("sample_rate_divider", 0, 255);
  return c;
}

}  // namespace

HwParams parse_hw_params(const config::Section& hw) {
  HwParams p;
  const auto se = hw.child("serial");
  p.serial.device = se.string("device");
  p.serial.baud = se.integer("baud", 1200, 4000000);
  p.serial.exclusive = se.boolean("exclusive");
  p.first_telemetry_timeout_s = se.number("first_telemetry_timeout_s", 0.01, 30.0);
  p.ack_timeout_s = se.number("ack_timeout_s", 0.001, 5.0);
  p.telemetry_timeout_s = se.number("telemetry_timeout_s", 0.001, 10.0);
  p.reconnect_interval_s = se.number("reconnect_interval_s", 0.001, 10.0);
  p.link_rate_hz = se.number("link_rate_hz", 1.0, 10000.0);

  const auto fw = hw.child("firmware");
  p.watchdog_timeout_ms = fw.integer("watchdog_timeout_ms", 1, 1000);
  p.velocity_window_samples = fw.integer("velocity_window_samples", 1, 31);
  p.velocity_cutoff_hz = fw.number("velocity_cutoff_hz", 0.0, 10000.0);
  p.encoder_invert_mask = mask_of(fw, "encoder_invert");
  p.motor_invert_mask = mask_of(fw, "motor_invert");
  p.limit_margin_rad = fw.number("limit_margin_rad", 0.0, 1.0);

  const auto i2c = hw.child("i2c");
  p.i2c_bus = i2c.string("bus");
  p.pelvis_imu = parse_imu(i2c.child("pelvis_imu"), "pelvis_imu");
  p.boom_imu = parse_imu(i2c.child("boom_imu"), "boom_imu");
  if (p.pelvis_imu.address == p.boom_imu.address) {
    i2c.fail("boom_imu.address", "must differ from pelvis_imu.address (same bus)");
  }
  const double sign = i2c.number("boom_speed_sign", -1.0, 1.0);
  if (sign != 1.0 && sign != -1.0) i2c.fail("boom_speed_sign", "must be 1 or -1");
  p.boom_speed_sign = sign;
  // The host's sensor processing is the robot description's (the simulation runs it too); a tree
  // written before it moved says where it went rather than "unknown key".
  if (i2c.has("boom_speed_lowpass_hz")) {
    i2c.fail("boom_speed_lowpass_hz", "moved to robot.sensors.boom_speed_lowpass_hz");
  }
  p.imu_max_failed_reads = i2c.integer("imu_max_failed_reads", 1, 1000);

  const auto gc = hw.child("gyro_calibration");
  p.gyro_calibration_s = gc.number("duration_s", 0.0, 60.0);
  p.gyro_max_std_radps = gc.number("max_std_radps", 0.0, 1.0);

  if (hw.has("orientation_filter")) {
    hw.fail("orientation_filter", "moved to robot.sensors.orientation_filter");
  }

  const auto gp = hw.child("gpio");
  const std::string chip = gp.string("chip");
  const bool active_low = gp.boolean("active_low");
  const std::string bias = gp.choice("bias", {"pull_down", "pull_up", "disable", "as_is"});
  p.right_foot = {chip, gp.integer("right_foot_line", 0, 1023), "right foot", active_low, bias};
  p.left_foot = {chip, gp.integer("left_foot_line", 0, 1023), "left foot", active_low, bias};
  if (p.right_foot.line == p.left_foot.line) {
    gp.fail("left_foot_line", "must differ from right_foot_line");
  }

  const auto rt = hw.child("realtime");
  p.realtime.sched_fifo = rt.boolean("sched_fifo");
  p.realtime.priority = rt.integer("priority", 1, 99);
  p.realtime.lock_memory = rt.boolean("lock_memory");
  p.realtime.cpu = rt.integer("cpu", -1, 1023);

  const auto sa = hw.child("safety");
  p.stop_cycles = sa.integer("stop_cycles", 5, 10000);
  p.stop_damping_kd_Nms_per_rad = sa.number("stop_damping_kd_Nms_per_rad", 0.0, 10.0);
  p.max_joint_speed_radps = sa.number("max_joint_speed_radps", 0.1, 1000.0);
  p.joint_range_margin_rad = sa.number("joint_range_margin_rad", 0.0, 3.0);

  const auto ca = hw.child("calibration");
  p.calibration_file = ca.string("file");
  const auto pose = ca.numbers("pose_rad", 4, -3.2, 3.2);
  for (int j = 0; j < 4; ++j) p.calibration_pose_rad[j] = pose[static_cast<std::size_t>(j)];
  if (hw.has("propellers")) {
    const auto pr = hw.child("propellers");
    PropellerLinkParams& q = p.propellers;
    q.present = true;
    q.serial.device = pr.string("device");
    q.serial.baud = pr.integer("baud", 1200, 4000000);
    q.serial.exclusive = pr.boolean("exclusive");
    q.first_telemetry_timeout_s = pr.number("first_telemetry_timeout_s", 0.01, 30.0);
    q.ack_timeout_s = pr.number("ack_timeout_s", 0.001, 5.0);
    q.telemetry_timeout_s = pr.number("telemetry_timeout_s", 0.001, 10.0);
    q.failsafe_ms = pr.integer("failsafe_ms", 1, 100);  // the firmware's bound
    // A command must arrive well inside the firmware's failsafe or it cuts thrust in a run.
    q.command_period_s = pr.number("command_period_s", 0.001, 0.5 * q.failsafe_ms * 1e-3);
    q.request_timeout_s = pr.number("request_timeout_s", 0.01, 10.0);
    q.ramp_N_per_s = pr.number("ramp_N_per_s", 0.01, 1000.0);
  }
  return p;
}

protocol::ConfigMsg firmware_config(const HwParams& hw, const model::RobotDescription& robot) {
  protocol::ConfigMsg m{};
  m.watchdog_timeout_ms = static_cast<std::uint16_t>(hw.watchdog_timeout_ms);
  m.velocity_window_samples = static_cast<std::uint8_t>(hw.velocity_window_samples);
  m.encoder_invert_mask = hw.encoder_invert_mask;
  m.motor_invert_mask = hw.motor_invert_mask;
  m.velocity_cutoff_hz = static_cast<float>(hw.velocity_cutoff_hz);
  m.encoder_counts_per_rev = static_cast<float>(robot.sensors.encoder_counts_per_rev);
  const model::MotorConstants& mo = robot.motor;
  m.motor.resistance_ohm = static_cast<float>(mo.resistance_ohm);
  m.motor.torque_constant_Nm_per_A = static_cast<float>(mo.torque_constant_Nm_per_A);
  m.motor.back_emf_constant_Vs_per_rad = static_cast<float>(mo.back_emf_constant_Vs_per_rad);
  m.motor.gear_ratio = static_cast<float>(mo.gear_ratio);
  m.motor.voltage_limit_V = static_cast<float>(mo.voltage_limit_V);
  for (int j = 0; j < 4; ++j) {
    const model::Range r = robot.joint_range(j);
    m.joint[j].q_min_rad = static_cast<float>(r.min);
    m.joint[j].q_max_rad = static_cast<float>(r.max);
    m.joint[j].tau_max_Nm = static_cast<float>(mo.torque_max_Nm());
    m.joint[j].duty_max = static_cast<float>(mo.duty_max);
    m.joint[j].limit_margin_rad = static_cast<float>(hw.limit_margin_rad);
  }
  return m;
}

protocol::PropellerConfigMsg propeller_config(const model::RigDescription& rig,
                                              const PropellerLinkParams& link) {
  const model::ThrustCurve& curve = rig.thrust_curve;
  protocol::PropellerConfigMsg m{};
  const std::size_t n = curve.throttle.size();
  if (n < 2 || n > protocol::kThrustCurveMaxPoints || curve.thrust_N.size() != n) {
    throw DeviceError("rig.thrust_curve: " + std::to_string(n) +
                      " points; the propeller firmware takes 2 .. " +
                      std::to_string(protocol::kThrustCurveMaxPoints));
  }
  m.points = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = std::round(curve.throttle[i]);
    if (!(u >= model::kDshotThrottleMin && u <= model::kDshotThrottleMax) ||
        (i > 0 && u <= m.throttle[i - 1]) || !(curve.thrust_N[i] >= 0.0)) {
      throw DeviceError("rig.thrust_curve: point " + std::to_string(i) +
                        " is outside the firmware's range (throttle 48..2047 increasing, "
                        "thrust >= 0)");
    }
    m.throttle[i] = static_cast<std::uint16_t>(u);
    m.thrust_N[i] = static_cast<float>(curve.thrust_N[i]);
  }
  m.ramp_N_per_s = static_cast<float>(link.ramp_N_per_s);
  m.failsafe_ms = static_cast<std::uint16_t>(link.failsafe_ms);
  return m;
}

std::int32_t zero_offset_counts(std::int32_t signed_counts, double angle_rad,
                                double counts_per_rev) {
  // As the firmware: the angle travels as 1e-4 rad fixed point, the product is float.
  protocol::SetZeroSi si{0x01, {static_cast<float>(angle_rad), 0.0f, 0.0f, 0.0f}};
  protocol::SetZeroMsg msg{};
  protocol::set_zero_from_si(si, msg);
  const float angle = protocol::from_i16(msg.angle_100urad[0], protocol::kAngleLsb);
  const float counts_per_rad = static_cast<float>(counts_per_rev) / (2.0f * servo::kPi);
  const float f = angle * counts_per_rad;
  const auto angle_counts = static_cast<std::int32_t>(f < 0.0f ? f - 0.5f : f + 0.5f);
  return signed_counts - angle_counts;
}

Calibration load_calibration(const std::filesystem::path& path) {
  Calibration c;
  if (!std::filesystem::exists(path)) return c;
  const config::Config cfg = config::Config::load_file(path);
  const auto root = cfg.section("calibration");
  if (root.has("encoder_offset_counts")) {
    const auto v = root.numbers("encoder_offset_counts", 4, -2.0e9, 2.0e9);
    for (int j = 0; j < 4; ++j) {
      c.encoder_offset_counts[j] = static_cast<std::int32_t>(v[static_cast<std::size_t>(j)]);
    }
    c.has_encoders = true;
  }
  if (root.has("pelvis_gyro_bias_radps")) {
    const auto v = root.numbers("pelvis_gyro_bias_radps", 3, -1.0, 1.0);
    for (int i = 0; i < 3; ++i) c.pelvis_gyro_bias_radps[i] = v[static_cast<std::size_t>(i)];
    c.has_pelvis_gyro_bias = true;
  }
  if (root.has("boom_gyro_bias_radps")) {
    const auto v = root.numbers("boom_gyro_bias_radps", 3, -1.0, 1.0);
    for (int i = 0; i < 3; ++i) c.boom_gyro_bias_radps[i] = v[static_cast<std::size_t>(i)];
    c.has_boom_gyro_bias = true;
  }
  cfg.check_all_used();
  return c;
}

void save_calibration(const std::filesystem::path& path, const Calibration& c) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write the calibration file");
  out << "# Written by `stride hw calibrate`; read by `stride hw`. Encoder offsets are valid only\n"
         "# until the Mega resets (it then reports 'not zeroed' and the host refuses to arm).\n"
         "calibration:\n";
  char buf[256];
  if (c.has_encoders) {
    std::snprintf(buf, sizeof buf, "  encoder_offset_counts: [%d, %d, %d, %d]\n",
                  c.encoder_offset_counts[0], c.encoder_offset_counts[1],
                  c.encoder_offset_counts[2], c.encoder_offset_counts[3]);
    out << buf;
  }
  if (c.has_pelvis_gyro_bias) {
    std::snprintf(buf, sizeof buf, "  pelvis_gyro_bias_radps: [%.9g, %.9g, %.9g]\n",
                  c.pelvis_gyro_bias_radps[0], c.pelvis_gyro_bias_radps[1],
                  c.pelvis_gyro_bias_radps[2]);
    out << buf;
  }
  if (c.has_boom_gyro_bias) {
    std::snprintf(buf, sizeof buf, "  boom_gyro_bias_radps: [%.9g, %.9g, %.9g]\n",
                  c.boom_gyro_bias_radps[0], c.boom_gyro_bias_radps[1], c.boom_gyro_bias_radps[2]);
    out << buf;
  }
}

}  // namespace stride::hw
