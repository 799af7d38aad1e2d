// Sensor models for the simulation back-end: true values in, what the hardware's devices report
// out, before the host's own processing (the pitch filter, the boom-speed low-pass and the
// debouncer of sensing/, which the back-end runs on these as HardwareRobot runs them on the real
// devices). Pure C++ (no MuJoCo): the back-end feeds them with true joint angles, pelvis motion,
// boom speed and foot normal forces. Every model is deterministic: noise comes from a
// std::mt19937_64 per sensor seeded by the caller, and Gaussian samples are drawn with an in-house
// Box-Muller so the sequence does not depend on the standard library's unspecified
// std::normal_distribution. Zero noise parameters give exact outputs (truth + bias, or the
// quantized value).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <random>

#include "control/servo/fixed_servo.h"
#include "control/servo/joint_servo.h"

namespace stride::sim {

/// Deterministic standard-normal source (seeded mt19937_64 + Box-Muller), one per sensor.
class GaussianNoise {
 public:
  /// Seeds the generator; equal seeds give bit-identical sequences (same libm for log/sin/cos).
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  /// Restarts the sequence from seed.
  void reseed(std::uint64_t seed);
  /// Next N(0, 1) sample.
  double next();
  /// sigma * N(0, 1); exactly 0 when sigma == 0 (a sample is still drawn, keeping streams aligned).
  double next(double sigma) { return sigma * next(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;  // Box-Muller makes two samples per pair of uniforms
  bool has_spare_ = false;
};

// ---------------------------------------------------------------------------------------------
// Constant errors of one run

/// The spread (1 sigma) of the sensors' constant errors: what the calibration leaves.
struct SensorErrorSpread {
  double encoder_zero_rad = 0.0;                   ///< each joint encoder's zero (rad)
  double pelvis_gyro_bias_radps = 0.0;             ///< pelvis gyro y bias (rad/s)
  std::array<double, 3> pelvis_accel_bias_mps2{};  ///< pelvis accelerometer bias, x y z (m/s^2)
  double boom_gyro_bias_radps = 0.0;               ///< boom gyro z bias (rad/s)
};

/// One run's constant sensor errors, drawn once per seed.
struct SensorErrors {
  /// Per joint (kJointNames order): the true angle (rad) at which its encoder reads 0, so the
  /// reported angle is the true one minus this (to within a count).
  std::array<double, 4> encoder_zero_rad{};
  double pelvis_gyro_bias_radps = 0.0;
  std::array<double, 3> pelvis_accel_bias_mps2{};
  double boom_gyro_bias_radps = 0.0;
};

/// Draws every error as sigma * N(0, 1) from one generator seeded with seed, in a fixed order (4
/// encoders, pelvis gyro, pelvis accelerometer x y z, boom gyro), so equal seeds give equal errors
/// and a zero sigma gives exactly 0 without shifting the others.
SensorErrors draw_sensor_errors(const SensorErrorSpread& sigma, std::uint64_t seed);

// ---------------------------------------------------------------------------------------------
// Encoder

/// One joint's quadrature encoder and the motor controller's view of it.
struct EncoderParams {
  double counts_per_rev = 0.0;      ///< counts per output turn as counted (from config; 4x: 1993.6)
  double zero_offset_rad = 0.0;     ///< true joint angle (rad) at which the counter reads 0
  double sample_period_s = 0.0;     ///< firmware sampling period (s), > 0 (the estimator's dt)
  double velocity_cutoff_hz = 0.0;  ///< velocity low-pass cutoff (Hz); <= 0: raw difference
  int velocity_window_samples = 1;  ///< velocity difference window (samples, 1..31)
};

/// Encoder counts -> quantized angle and the firmware's velocity estimate for one joint.
class EncoderModel {
 public:
  explicit EncoderModel(const EncoderParams& params);

  /// Counter value at true angle q_true_rad (rad): floor((q - zero_offset) cpr / 2 pi), like an
  /// up/down counter that changes on each edge (no rounding to the nearest edge).
  std::int32_t counts(double q_true_rad) const;
  /// Angle (rad) the firmware reports for a counter value (stride::servo::counts_to_rad, float).
  double counts_to_rad(std::int32_t counts) const;
  /// Quantized angle (rad) the firmware reports at true angle q_true_rad (rad).
  double quantized_rad(double q_true_rad) const { return counts_to_rad(counts(q_true_rad)); }
  /// Angle quantum (rad): 2 pi / counts_per_rev.
  double resolution_rad() const;

  /// Restarts at time_s (s) with the joint at q_true_rad (rad) and zero velocity.
  void reset(double time_s, double q_true_rad);
  /// Advances to time_s (s) with the true angle q_true_rad (rad); samples counts and updates the
  /// velocity estimate whenever a firmware sample is due. Call every physics step.
  void update(double time_s, double q_true_rad);

  /// Last sampled quantized angle (rad).
  double position_rad() const { return position_rad_; }
  /// Last velocity estimate (rad/s), as the firmware computes and reports it (1e-3 rad/s steps).
  double velocity_radps() const { return velocity_mradps() * 1e-3; }
  /// Last velocity estimate in the firmware's units (1e-3 rad/s): what its servo uses.
  std::int16_t velocity_mradps() const { return servo::fixed_velocity_mradps(estimator_); }
  /// Last sampled counter value.
  std::int32_t last_counts() const { return last_counts_; }
  /// From the next sample on, the counter reads its true value plus error_counts (an injected
  /// glitch or lost edges, sim/faults.hpp); the firmware's estimator sees the jump as motion.
  void set_error_counts(std::int32_t error_counts) { error_counts_ = error_counts; }

 private:
  void sample(double time_s, double q_true_rad);

  EncoderParams params_;
  servo::EncoderConfig config_;
  servo::FixedVelocityParams filter_;  // the firmware's integer estimator, at the sample period
  servo::FixedVelocityEstimator estimator_{};
  double last_sample_time_s_ = 0.0;
  double next_sample_time_s_ = 0.0;
  double position_rad_ = 0.0;
  std::int32_t last_counts_ = 0;
  std::int32_t error_counts_ = 0;
  bool started_ = false;
};

// ---------------------------------------------------------------------------------------------
// Pelvis IMU

/// Pelvis IMU error model, after the host's start-up gyro calibration: constant bias + white
/// noise per channel (standard deviations per sample). The pitch is not here: the host computes it
/// from these two sensors with its orientation filter (sensing::PitchFilter), and so does the
/// simulation.
struct ImuNoiseParams {
  double gyro_bias_radps = 0.0;             ///< gyro y bias left after calibration (rad/s)
  double gyro_noise_std_radps = 0.0;        ///< gyro y noise std (rad/s)
  std::array<double, 3> accel_bias_mps2{};  ///< accelerometer bias per pelvis axis (m/s^2)
  double accel_noise_std_mps2 = 0.0;        ///< accelerometer noise std, each axis (m/s^2)
};

/// True pelvis motion the IMU senses.
struct ImuTruth {
  double pitch_rate_radps = 0.0;       ///< pelvis angular rate about y (rad/s)
  std::array<double, 3> accel_mps2{};  ///< specific force (a - g) in the pelvis frame (m/s^2)
};

/// What the pelvis IMU reports (same fields and frames as ImuTruth).
struct ImuReading {
  double pitch_rate_radps = 0.0;       ///< gyro y (rad/s)
  std::array<double, 3> accel_mps2{};  ///< accelerometer, pelvis frame (m/s^2)
};

/// Pelvis IMU: gyro y and accelerometer, each truth + bias + white noise. One call is one IMU
/// sample (the host reads it once per control cycle).
class PelvisImuModel {
 public:
  PelvisImuModel(const ImuNoiseParams& params, std::uint64_t seed);
  /// Restarts the noise sequence.
  void reseed(std::uint64_t seed) { noise_.reseed(seed); }
  /// One IMU sample of truth. Draws exactly 4 normals (gyro, accel x/y/z) per call.
  ImuReading sample(const ImuTruth& truth);

 private:
  ImuNoiseParams params_;
  GaussianNoise noise_;
};

// ---------------------------------------------------------------------------------------------
// Boom IMU

/// The boom IMU's yaw-rate channel (the robot's forward speed divided by the boom radius).
struct BoomImuParams {
  double radius_m = 1.0;              ///< boom radius: yaw rate = forward speed / radius (> 0)
  double gyro_bias_radps = 0.0;       ///< yaw-rate bias left after calibration (rad/s)
  double gyro_noise_std_radps = 0.0;  ///< yaw-rate white noise std (rad/s)
};

/// Boom IMU gyro z: true forward speed / radius + bias + noise. The host turns it back into a
/// forward speed with its low-pass (sensing::BoomSpeed), and so does the simulation.
class BoomImuModel {
 public:
  BoomImuModel(const BoomImuParams& params, std::uint64_t seed);
  /// Restarts the noise sequence.
  void reseed(std::uint64_t seed) { noise_.reseed(seed); }
  /// One yaw-rate sample (rad/s) at forward speed true_speed_mps (m/s); draws one normal.
  double sample(double true_speed_mps);

 private:
  BoomImuParams params_;
  GaussianNoise noise_;
};

// ---------------------------------------------------------------------------------------------
// Foot contact switch

/// A foot switch's contact: closed above a force threshold; its line bounces after each change.
struct ContactSwitchParams {
  double threshold_N = 0.0;  ///< the contact closes when the foot normal force exceeds this (N)
  double bounce_s = 0.0;     ///< the line chatters this long after each make and break (s)
};

/// The switch's line as the host reads it, before its debouncer (sensing::Debouncer). When the
/// contact changes, the line takes the new level at once and then, like a microswitch's contacts,
/// drops back to the old one 1 to kMaxBounces times, each time for a random part of the bounce
/// window; from bounce_s after the change it holds the new level. The gaps come from a seeded
/// mt19937_64 (deterministic per seed); nothing allocates.
class ContactSwitchModel {
 public:
  static constexpr int kMaxBounces = 4;

  ContactSwitchModel(const ContactSwitchParams& params, std::uint64_t seed);
  /// Advances to time_s (s) with foot normal force normal_force_N (N). Call every physics step.
  void update(double time_s, double normal_force_N);
  /// The line's level read at time_s (s), no earlier than the last update.
  bool read(double time_s) const;
  /// The contact itself (force > threshold at the last update), without bounce.
  bool closed() const { return closed_; }
  /// Time (s) of the last contact change (-inf: none yet).
  double changed_at_s() const { return changed_at_s_; }

 private:
  double uniform();  // [0, 1)

  ContactSwitchParams params_;
  std::mt19937_64 engine_;
  bool closed_ = false;
  double changed_at_s_;
  // Edges of the bounce after the last change, seconds after it, sorted: the line is back at the
  // old level between edges_[2i] and edges_[2i + 1].
  std::array<double, 2 * kMaxBounces> edges_{};
  int num_edges_ = 0;
};

}  // namespace stride::sim
