// TDK InvenSense ICM-20948 accelerometer + gyroscope over I2C (the magnetometer is not used).
// Register map and scale factors: ICM-20948 datasheet DS-000189 rev 1.3, §7-§8 (banks 0 and 2):
// REG_BANK_SEL 0x7F (bank in bits 5:4), WHO_AM_I 0x00 = 0xEA, PWR_MGMT_1 0x06, PWR_MGMT_2 0x07,
// ACCEL_XOUT_H 0x2D .. GYRO_ZOUT_L 0x38 (big-endian int16); bank 2: GYRO_SMPLRT_DIV 0x00,
// GYRO_CONFIG_1 0x01, ODR_ALIGN_EN 0x09, ACCEL_SMPLRT_DIV_1/2 0x10/0x11, ACCEL_CONFIG 0x14.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hw/i2c_bus.hpp"

namespace stride::hw {

namespace icm20948 {
inline constexpr std::uint8_t kRegBankSel = 0x7F;
inline constexpr std::uint8_t kWhoAmI = 0x00;  // bank 0
inline constexpr std::uint8_t kWhoAmIValue = 0xEA;
inline constexpr std::uint8_t kUserCtrl = 0x03;
inline constexpr std::uint8_t kPwrMgmt1 = 0x06;
inline constexpr std::uint8_t kPwrMgmt2 = 0x07;
inline constexpr std::uint8_t kAccelXoutH = 0x2D;
inline constexpr std::uint8_t kGyroSmplrtDiv = 0x00;  // bank 2
inline constexpr std::uint8_t kGyroConfig1 = 0x01;
inline constexpr std::uint8_t kOdrAlignEn = 0x09;
inline constexpr std::uint8_t kAccelSmplrtDiv1 = 0x10;
inline constexpr std::uint8_t kAccelSmplrtDiv2 = 0x11;
inline constexpr std::uint8_t kAccelConfig = 0x14;
inline constexpr std::uint8_t kPwrDeviceReset = 0x80;
inline constexpr std::uint8_t kPwrSleep = 0x40;
inline constexpr std::uint8_t kPwrClockAuto = 0x01;
/// Internal sample rate the dividers divide: ODR = 1125 Hz / (1 + div).
inline constexpr double kBaseRateHz = 1125.0;
/// Sensitivity per full-scale setting 0..3 (datasheet tables 1 and 2).
inline constexpr std::array<int, 4> kGyroRangesDps = {250, 500, 1000, 2000};
inline constexpr std::array<double, 4> kGyroLsbPerDps = {131.0, 65.5, 32.8, 16.4};
inline constexpr std::array<int, 4> kAccelRangesG = {2, 4, 8, 16};
inline constexpr std::array<double, 4> kAccelLsbPerG = {16384.0, 8192.0, 4096.0, 2048.0};
inline constexpr double kStandardGravity = 9.80665;
}  // namespace icm20948

struct ImuConfig {
  std::string name = "imu";     ///< "pelvis_imu", for messages
  std::uint8_t address = 0x69;  ///< 0x69 with AD0 high (SparkFun default), 0x68 with AD0 low
  int gyro_range_dps = 500;     ///< 250 | 500 | 1000 | 2000
  int accel_range_g = 4;        ///< 2 | 4 | 8 | 16
  int gyro_dlpf = 3;            ///< GYRO_DLPFCFG 0..7
  int accel_dlpf = 3;           ///< ACCEL_DLPFCFG 0..7
  int sample_rate_divider = 0;  ///< both sensors, ODR = 1125 / (1 + div) Hz
  /// Robot axis i = axis_sign[i] * chip axis axis_index[i] (mounting).
  std::array<int, 3> axis_index = {0, 1, 2};
  std::array<int, 3> axis_sign = {1, 1, 1};
};

/// One sample in the robot frame, SI. Gyro with the calibrated bias removed.
struct ImuSample {
  std::array<double, 3> accel_mps2{};
  std::array<double, 3> gyro_radps{};
};

struct GyroCalibration {
  std::array<double, 3> bias_radps{};
  std::array<double, 3> std_radps{};
  int samples = 0;
};

class Icm20948 {
 public:
  Icm20948(I2cBus& bus, ImuConfig config);

  /// Checks WHO_AM_I, resets, wakes, sets ranges, DLPF and rates, verifies them by reading back.
  /// Throws DeviceError naming bus, address and what failed (no answer, wrong chip, readback).
  void init();
  /// Burst-reads accel + gyro; false on a bus error (last_error()).
  bool read(ImuSample& out) noexcept;
  /// Averages `samples` gyro readings `period_s` apart with the robot still; sets the bias.
  /// Throws DeviceError on bus errors, std::runtime_error if the robot moved (std above
  /// max_std_radps on any axis) -- then the bias is left unchanged.
  GyroCalibration calibrate_gyro_bias(int samples, double period_s, double max_std_radps);
  void set_gyro_bias(const std::array<double, 3>& bias_radps) { bias_ = bias_radps; }
  const std::array<double, 3>& gyro_bias() const { return bias_; }
  const ImuConfig& config() const { return config_; }
  /// "/dev/i2c-1 address 0x69 (pelvis_imu)"
  std::string where() const;
  const std::string& last_error() const { return bus_.last_error(); }
  double gyro_lsb_per_radps() const { return gyro_lsb_per_radps_; }
  double accel_lsb_per_mps2() const { return accel_lsb_per_mps2_; }

 private:
  bool select_bank(int bank) noexcept;
  void write_checked(int bank, std::uint8_t reg, std::uint8_t value, const char* what);

  I2cBus& bus_;
  ImuConfig config_;
  int bank_ = -1;
  double gyro_lsb_per_radps_ = 0.0;
  double accel_lsb_per_mps2_ = 0.0;
  std::array<double, 3> bias_{};
};

}  // namespace stride::hw
