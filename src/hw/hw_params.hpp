// The `hw` section of a run's configuration (config/hw/default.yaml), validated, plus what is
// derived from it and the descriptions of what it drives: the motor firmware's Config message
// (robot description), the propeller firmware's PropellerConfig (rig description), the
// calibration file.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "config/config.hpp"
#include "hw/gpio_input.hpp"
#include "hw/icm20948.hpp"
#include "hw/realtime.hpp"
#include "hw/serial_port.hpp"
#include "model/rig_description.hpp"
#include "model/robot_description.hpp"
#include "protocol/messages.h"

namespace stride::hw {

/// The link to the disturbance rig's Arduino Uno (firmware/disturbance; `hw.propellers`,
/// optional). What the rig is (thrust curve, directions) is the rig description's.
struct PropellerLinkParams {
  bool present = false;  ///< hw.propellers exists
  SerialOptions serial{"/dev/ttyUSB0", 250000, true};
  double first_telemetry_timeout_s = 3.0;
  double ack_timeout_s = 0.2;
  double telemetry_timeout_s = 0.1;  ///< no PropellerTelemetry this long -> link lost
  double command_period_s = 0.01;    ///< PropellerCommand this often (well inside failsafe_ms)
  double request_timeout_s = 0.5;    ///< no force request this long -> zero thrust
  double ramp_N_per_s = 50.0;
  int failsafe_ms = 50;
};

struct HwParams {
  PropellerLinkParams propellers;
  SerialOptions serial;
  double first_telemetry_timeout_s = 3.0;
  double ack_timeout_s = 0.2;
  double telemetry_timeout_s = 0.02;
  double reconnect_interval_s = 0.2;
  double link_rate_hz =
      1000.0;  ///< commands taken and joints reported per second (firmware STRIDE_FW_LINK_HZ)

  int watchdog_timeout_ms = 50;
  int velocity_window_samples = 10;
  double velocity_cutoff_hz = 100.0;
  std::uint8_t encoder_invert_mask = 0;
  std::uint8_t motor_invert_mask = 0;
  double limit_margin_rad = 0.2;

  std::string i2c_bus = "/dev/i2c-1";
  ImuConfig pelvis_imu;
  ImuConfig boom_imu;
  double boom_speed_sign = 1.0;
  int imu_max_failed_reads = 3;
  double gyro_calibration_s = 1.0;
  double gyro_max_std_radps = 0.02;
  /// The world's gravity (not from `hw`): the pitch filter's gate, the absent IMU's stand-in.
  double gravity_mps2 = 9.81;

  GpioLineOptions right_foot;
  GpioLineOptions left_foot;

  RealtimeOptions realtime;

  int stop_cycles = 10;
  double stop_damping_kd_Nms_per_rad = 1.0;
  double max_joint_speed_radps = 30.0;
  double joint_range_margin_rad = 0.5;

  std::string calibration_file = "hw_calibration.yaml";
  std::array<double, 4> calibration_pose_rad{};
};

/// Reads and validates the `hw` section (every key required; unknown keys are caught by the
/// config's check_all_used()). Throws config::ConfigError naming file and key.
HwParams parse_hw_params(const config::Section& hw);

/// The Config message for the firmware: watchdog and estimator from hw, counts/rev, motor
/// constants and joint limits from the robot description.
protocol::ConfigMsg firmware_config(const HwParams& hw, const model::RobotDescription& robot);

/// The PropellerConfig message for the propeller firmware: the rig's thrust curve (in N; the
/// description's throttles are whole DShot values) and the link's ramp and failsafe. Throws
/// DeviceError naming rig.thrust_curve when the curve does not fit the message or the firmware's
/// range checks (2..8 points, 48..2047 increasing, thrust non-decreasing).
protocol::PropellerConfigMsg propeller_config(const model::RigDescription& rig,
                                              const PropellerLinkParams& link);

/// What `stride hw calibrate` measured.
struct Calibration {
  bool has_encoders = false;
  /// Raw counts (after inversion) that read zero: q = (counts - offset) / counts_per_rad.
  std::array<std::int32_t, 4> encoder_offset_counts{};
  bool has_pelvis_gyro_bias = false;
  std::array<double, 3> pelvis_gyro_bias_radps{};
  bool has_boom_gyro_bias = false;
  std::array<double, 3> boom_gyro_bias_radps{};
};

/// Loads a calibration file; a missing file gives an empty Calibration. Bad content throws
/// config::ConfigError naming file and key.
Calibration load_calibration(const std::filesystem::path& path);
void save_calibration(const std::filesystem::path& path, const Calibration& c);

/// The SetZero offset the firmware computes for `angle_rad` at `signed_counts` (same float
/// arithmetic as firmware/motor_controller/controller.h, so host and firmware agree exactly).
std::int32_t zero_offset_counts(std::int32_t signed_counts, double angle_rad,
                                double counts_per_rev);

}  // namespace stride::hw
