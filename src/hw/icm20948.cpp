#include "hw/icm20948.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "hw/serial_port.hpp"  // DeviceError

namespace stride::hw {

namespace {

void sleep_s(double s) {
  timespec ts{static_cast<time_t>(s), static_cast<long>((s - std::floor(s)) * 1e9)};
  nanosleep(&ts, nullptr);
}

int range_index(const auto& ranges, int value, const char* what) {
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (ranges[i] == value) return static_cast<int>(i);
  }
  throw std::invalid_argument(std::string("ICM-20948: unsupported ") + what + " " +
                              std::to_string(value));
}

std::string hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", v);
  return b;
}

}  // namespace

Icm20948::Icm20948(I2cBus& bus, ImuConfig config) : bus_(bus), config_(std::move(config)) {
  using namespace icm20948;
  const int g = range_index(kGyroRangesDps, config_.gyro_range_dps, "gyro range (dps)");
  const int a = range_index(kAccelRangesG, config_.accel_range_g, "accel range (g)");
  gyro_lsb_per_radps_ = kGyroLsbPerDps[static_cast<std::size_t>(g)] * 180.0 / std::numbers::pi;
  accel_lsb_per_mps2_ = kAccelLsbPerG[static_cast<std::size_t>(a)] / kStandardGravity;
  if (config_.gyro_dlpf < 0 || config_.gyro_dlpf > 7 || config_.accel_dlpf < 0 ||
      config_.accel_dlpf > 7 || config_.sample_rate_divider < 0 ||
      config_.sample_rate_divider > 255) {
    throw std::invalid_argument("ICM-20948: DLPF must be 0..7 and divider 0..255");
  }
}

std::string Icm20948::where() const {
  return bus_.name() + " address " + hex(config_.address) + " (" + config_.name + ")";
}

bool Icm20948::select_bank(int bank) noexcept {
  if (bank == bank_) return true;
  if (!bus_.write_reg(config_.address, icm20948::kRegBankSel,
                      static_cast<std::uint8_t>(bank << 4))) {
    bank_ = -1;
    return false;
  }
  bank_ = bank;
  return true;
}

void Icm20948::write_checked(int bank, std::uint8_t reg, std::uint8_t value, const char* what) {
  if (!select_bank(bank) || !bus_.write_reg(config_.address, reg, value)) {
    throw DeviceError(where() + ": writing " + what + " failed: " + bus_.last_error());
  }
}

void Icm20948::init() {
  using namespace icm20948;
  bank_ = -1;
  std::uint8_t who = 0;
  if (!select_bank(0) || !bus_.read_regs(config_.address, kWhoAmI, &who, 1)) {
    throw DeviceError(where() + ": no device answers (" + bus_.last_error() +
                      "); check wiring, power and the AD0 address jumper");
  }
  if (who != kWhoAmIValue) {
    throw DeviceError(where() + ": WHO_AM_I reads " + hex(who) + ", expected " + hex(kWhoAmIValue) +
                      " (not an ICM-20948)");
  }
  write_checked(0, kPwrMgmt1, kPwrDeviceReset, "PWR_MGMT_1 (reset)");
  sleep_s(0.01);  // reset takes < 10 ms; the bank register is back at 0
  bank_ = -1;
  write_checked(0, kPwrMgmt1, kPwrClockAuto, "PWR_MGMT_1 (wake, auto clock)");
  sleep_s(0.005);
  write_checked(0, kPwrMgmt2, 0x00, "PWR_MGMT_2 (accel and gyro on)");
  const int div = config_.sample_rate_divider;
  const auto gyro_fs = static_cast<std::uint8_t>(
      range_index(kGyroRangesDps, config_.gyro_range_dps, "gyro range (dps)"));
  const auto accel_fs = static_cast<std::uint8_t>(
      range_index(kAccelRangesG, config_.accel_range_g, "accel range (g)"));
  // FCHOICE = 1 (bit 0) enables the DLPF selected by bits 5:3; FS_SEL in bits 2:1.
  const auto gyro_cfg = static_cast<std::uint8_t>((config_.gyro_dlpf << 3) | (gyro_fs << 1) | 1);
  const auto accel_cfg = static_cast<std::uint8_t>((config_.accel_dlpf << 3) | (accel_fs << 1) | 1);
  write_checked(2, kGyroSmplrtDiv, static_cast<std::uint8_t>(div), "GYRO_SMPLRT_DIV");
  write_checked(2, kGyroConfig1, gyro_cfg, "GYRO_CONFIG_1");
  write_checked(2, kAccelSmplrtDiv1, 0, "ACCEL_SMPLRT_DIV_1");
  write_checked(2, kAccelSmplrtDiv2, static_cast<std::uint8_t>(div), "ACCEL_SMPLRT_DIV_2");
  write_checked(2, kAccelConfig, accel_cfg, "ACCEL_CONFIG");
  write_checked(2, kOdrAlignEn, 1, "ODR_ALIGN_EN");
  std::uint8_t back_g = 0, back_a = 0;
  if (!bus_.read_regs(config_.address, kGyroConfig1, &back_g, 1) ||
      !bus_.read_regs(config_.address, kAccelConfig, &back_a, 1) || back_g != gyro_cfg ||
      back_a != accel_cfg) {
    throw DeviceError(where() + ": configuration did not read back (GYRO_CONFIG_1 " + hex(back_g) +
                      ", ACCEL_CONFIG " + hex(back_a) + ")");
  }
  if (!select_bank(0)) throw DeviceError(where() + ": bank select failed: " + bus_.last_error());
  sleep_s(0.02);  // the DLPF's group delay before the first valid samples
}

bool Icm20948::read(ImuSample& out) noexcept {
  std::uint8_t b[12];
  if (!select_bank(0) || !bus_.read_regs(config_.address, icm20948::kAccelXoutH, b, sizeof b)) {
    return false;
  }
  std::array<double, 3> accel{}, gyro{};
  for (int i = 0; i < 3; ++i) {
    const auto a = static_cast<std::int16_t>((b[2 * i] << 8) | b[2 * i + 1]);
    const auto g = static_cast<std::int16_t>((b[6 + 2 * i] << 8) | b[6 + 2 * i + 1]);
    accel[static_cast<std::size_t>(i)] = a / accel_lsb_per_mps2_;
    gyro[static_cast<std::size_t>(i)] = g / gyro_lsb_per_radps_;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const auto src = static_cast<std::size_t>(config_.axis_index[i]);
    out.accel_mps2[i] = config_.axis_sign[i] * accel[src];
    out.gyro_radps[i] = config_.axis_sign[i] * gyro[src] - bias_[i];
  }
  return true;
}

GyroCalibration Icm20948::calibrate_gyro_bias(int samples, double period_s, double max_std_radps) {
  GyroCalibration c;
  const std::array<double, 3> old = bias_;
  bias_ = {};
  std::array<double, 3> sum{}, sq{};
  for (int k = 0; k < samples; ++k) {
    ImuSample s;
    if (!read(s)) {
      bias_ = old;
      throw DeviceError(where() + ": read failed during gyro calibration: " + bus_.last_error());
    }
    for (std::size_t i = 0; i < 3; ++i) {
      sum[i] += s.gyro_radps[i];
      sq[i] += s.gyro_radps[i] * s.gyro_radps[i];
    }
    if (period_s > 0.0) sleep_s(period_s);
  }
  c.samples = samples;
  for (std::size_t i = 0; i < 3; ++i) {
    c.bias_radps[i] = sum[i] / samples;
    c.std_radps[i] = std::sqrt(std::max(0.0, sq[i] / samples - c.bias_radps[i] * c.bias_radps[i]));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    if (c.std_radps[i] > max_std_radps) {
      bias_ = old;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    ": gyro calibration: the robot moved (axis %zu std %.4f rad/s > %.4f); hold "
                    "it still and retry",
                    i, c.std_radps[i], max_std_radps);
      throw std::runtime_error(where() + buf);
    }
  }
  bias_ = c.bias_radps;
  return c;
}

}  // namespace stride::hw
