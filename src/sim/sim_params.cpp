#include "sim/sim_params.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "control/servo/velocity_estimator.h"

namespace stride::sim {

namespace {

std::uint64_t splitmix(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t stream_seed(std::uint64_t run_seed, SeedStream stream) {
  return splitmix(run_seed, static_cast<std::uint64_t>(stream));
}

std::uint64_t substream_seed(std::uint64_t stream_seed, std::uint64_t index) {
  return splitmix(stream_seed, index);
}

std::uint64_t terrain_seed(std::uint64_t run_seed) {
  return stream_seed(run_seed, SeedStream::kTerrain);
}

SimParams parse_sim_params(const config::Section& s, const model::RigDescription& rig,
                           double control_period_s, double gravity_mps2) {
  SimParams p;
  p.control_period_s = control_period_s;
  p.mjcf.gravity_mps2 = gravity_mps2;
  const auto ph = s.child("physics");
  p.mjcf.timestep_s = ph.number("timestep_s", 1e-5, 0.01);
  p.mjcf.integrator = ph.choice("integrator", {"Euler", "RK4", "implicit"});
  p.mjcf.solver = ph.choice("solver", {"PGS", "CG", "Newton"});
  p.mjcf.iterations = ph.integer("iterations", 1, 1000);
  const auto fl = s.child("floor");
  p.mjcf.floor_friction_overrides = fl.boolean("friction_overrides_foot");
  p.mjcf.floor_friction = fl.number("friction", 0.0, 5.0);
  const auto sr = fl.numbers("solref", 2, 1e-4, 10.0);
  p.mjcf.contact_solref = {sr[0], sr[1]};
  const auto si = fl.numbers("solimp", 5, 0.0, 10.0);
  for (int i = 0; i < 5; ++i) p.mjcf.contact_solimp[i] = si[i];
  const double ratio = control_period_s / p.mjcf.timestep_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 || ratio < 1.0) {
    ph.fail("timestep_s",
            "the control period (1/controller.rate_hz = " + std::to_string(control_period_s) +
                " s) must be a whole multiple of it");
  }
  const auto se = s.child("sensors");
  p.sensor_noise = se.boolean("noise");
  p.ideal_joint_sensing = se.boolean("ideal_joint_sensing");
  p.encoder_velocity_cutoff_hz = se.number("encoder_velocity_cutoff_hz", 0.0, 100000.0);
  p.encoder_velocity_window_samples =
      se.integer("encoder_velocity_window_samples", 1, servo::kVelocityWindowMax - 1);
  // The ICM-20948's full-scale choices (GYRO_FS_SEL), as hw.i2c.*_imu.gyro_range_dps.
  const auto gyro_range = [&](std::string_view key) {
    return std::stod(se.choice(key, {"250", "500", "1000", "2000"})) * std::numbers::pi / 180.0;
  };
  p.pelvis_gyro_range_radps = gyro_range("pelvis_gyro_range_dps");
  p.boom_gyro_range_radps = gyro_range("boom_gyro_range_dps");
  const auto mo = s.child("motors");
  p.bus_voltage_V = mo.number("bus_voltage_V", 1.0, 60.0);
  p.servo_limit_margin_rad = mo.number("servo_limit_margin_rad", 0.0, 1.0);
  const double physics_rate_hz = 1.0 / p.mjcf.timestep_s;
  const double servo_rate_hz = mo.number_or("servo_rate_hz", physics_rate_hz, 1.0, physics_rate_hz);
  const double servo_ratio = physics_rate_hz / servo_rate_hz;
  if (std::abs(servo_ratio - std::round(servo_ratio)) > 1e-6) {
    mo.fail("servo_rate_hz", "must divide the physics rate (1/physics.timestep_s = " +
                                 std::to_string(physics_rate_hz) + " Hz) into whole steps");
  }
  p.servo_period_steps = static_cast<int>(std::round(servo_ratio));
  const double control_rate_hz = 1.0 / control_period_s;
  const double link_rate_hz = mo.number_or("link_rate_hz", control_rate_hz, 1.0, control_rate_hz);
  const double link_ratio = control_rate_hz / link_rate_hz;
  if (std::abs(link_ratio - std::round(link_ratio)) > 1e-6) {
    mo.fail("link_rate_hz", "must divide the control rate (" + std::to_string(control_rate_hz) +
                                " Hz) into whole cycles");
  }
  p.link_period_cycles = static_cast<int>(std::round(link_ratio));
  p.pwm_duty_quantization = mo.boolean("pwm_duty_quantization");
  const double latency_s =
      mo.number("link_latency_s", 0.0, kMaxLinkLatencyCycles * control_period_s);
  const double latency_cycles = latency_s / control_period_s;
  if (std::abs(latency_cycles - std::round(latency_cycles)) > 1e-6) {
    mo.fail("link_latency_s", "must be a whole number of control periods (" +
                                  std::to_string(control_period_s) + " s)");
  }
  p.link_latency_cycles = static_cast<int>(std::round(latency_cycles));
  p.safe_damping_kd_Nms_per_rad = mo.number("safe_damping_kd_Nms_per_rad", 0.0, 50.0);
  p.watchdog_timeout_ms = mo.integer("watchdog_timeout_ms", 1, 1000);  // hw.firmware's range
  const auto hc = s.child("host_checks");
  p.host_checks.max_joint_speed_radps = hc.number("max_joint_speed_radps", 0.1, 1000.0);
  p.host_checks.joint_range_margin_rad = hc.number("joint_range_margin_rad", 0.0, 3.0);
  p.host_checks.imu_max_failed_reads = hc.integer("imu_max_failed_reads", 1, 1000);
  p.fall_height_m = s.number("fall_height_m", 0.0, 1.0);
  const auto st = s.child("start");
  p.start.hold_s = st.number("hold_s", 0.0, 60.0);
  p.start.clearance_m = st.number("clearance_m", 0.0, 0.3);
  p.start.lower_speed_mps = st.number("lower_speed_mps", 0.001, 2.0);
  p.start.release_delay_s = st.number("release_delay_s", 0.0, 5.0);
  p.terrain = parse_terrain_params(s);
  // The rig itself (thrust curve, directions, lags) is the top-level `rig` the hardware shares;
  // a tree written before it moved says where it went rather than "unknown key".
  if (s.has("propellers")) {
    s.fail("propellers", "moved to the top-level `rig` section (config/rig/default.yaml)");
  }
  p.disturbances = parse_disturbance_schedules(s, rig);
  p.model_error = parse_model_error(s);
  p.faults = parse_faults(s, control_period_s);
  return p;
}

}  // namespace stride::sim
