// Register-level fake of the ICM-20948 on a fake I2C bus, and a fake GPIO line source.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "hw/gpio_input.hpp"
#include "hw/i2c_bus.hpp"
#include "hw/icm20948.hpp"

namespace stride::hw::testing {

/// The chip as the datasheet describes it: four register banks selected by REG_BANK_SEL, reset
/// defaults (asleep after reset), data registers that hold the physical motion scaled by the
/// *currently configured* full-scale range (so a driver that scales wrongly reads wrong values),
/// zeros while asleep or with the sensors disabled in PWR_MGMT_2.
class FakeIcm20948 {
 public:
  explicit FakeIcm20948(std::uint8_t who_am_i = icm20948::kWhoAmIValue) : who_(who_am_i) {
    reset();
  }
  void reset() {
    for (auto& b : regs_) b.fill(0);
    regs_[0][icm20948::kWhoAmI] = who_;
    regs_[0][icm20948::kPwrMgmt1] = 0x41;  // datasheet reset value: SLEEP, auto clock
    regs_[2][icm20948::kGyroConfig1] = 0x01;
    regs_[2][icm20948::kAccelConfig] = 0x01;
    bank_ = 0;
  }
  /// Physical motion in the chip frame.
  void set_motion(std::array<double, 3> gyro_dps, std::array<double, 3> accel_g) {
    gyro_dps_ = gyro_dps;
    accel_g_ = accel_g;
  }
  bool write(std::uint8_t reg, std::uint8_t v) {
    writes.push_back({bank_, reg, v});
    if (reg == icm20948::kRegBankSel) {
      bank_ = (v >> 4) & 3;
      return true;
    }
    if (bank_ == 0 && reg == icm20948::kPwrMgmt1 && (v & icm20948::kPwrDeviceReset)) {
      reset();  // self-clearing
      return true;
    }
    if (bank_ == 0 && reg == icm20948::kWhoAmI) return true;  // read-only
    regs_[bank_][reg] = v;
    return true;
  }
  /// Adds +-wobble_dps to every gyro axis, alternating with each data read (a robot that moves).
  double wobble_dps = 0.0;
  bool read(std::uint8_t reg, std::uint8_t* out, std::size_t n) {
    if (reg == icm20948::kAccelXoutH && bank_ == 0) wobble_sign_ = -wobble_sign_;
    for (std::size_t i = 0; i < n; ++i) {
      const auto r = static_cast<std::uint8_t>(reg + i);
      out[i] = (bank_ == 0 && r >= icm20948::kAccelXoutH && r < icm20948::kAccelXoutH + 12)
                   ? data_byte(r - icm20948::kAccelXoutH)
                   : regs_[bank_][r];
    }
    ++reads;
    return true;
  }
  int bank() const { return bank_; }
  std::uint8_t reg(int bank, std::uint8_t r) const { return regs_[bank][r]; }
  bool asleep() const { return regs_[0][icm20948::kPwrMgmt1] & icm20948::kPwrSleep; }

  struct Write {
    int bank;
    std::uint8_t reg, value;
  };
  std::vector<Write> writes;
  long reads = 0;

 private:
  std::uint8_t data_byte(int offset) const {
    const int axis = (offset % 6) / 2;
    const bool gyro = offset >= 6;
    std::int16_t raw = 0;
    const std::uint8_t pm2 = regs_[0][icm20948::kPwrMgmt2];
    const bool off = asleep() || (gyro ? (pm2 & 0x07) : (pm2 & 0x38));
    if (!off) {
      double v;
      if (gyro) {
        const int fs = (regs_[2][icm20948::kGyroConfig1] >> 1) & 3;
        v = (gyro_dps_[axis] + wobble_sign_ * wobble_dps) * icm20948::kGyroLsbPerDps[fs];
      } else {
        const int fs = (regs_[2][icm20948::kAccelConfig] >> 1) & 3;
        v = accel_g_[axis] * icm20948::kAccelLsbPerG[fs];
      }
      raw = static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
    }
    const auto u = static_cast<std::uint16_t>(raw);
    return offset % 2 == 0 ? static_cast<std::uint8_t>(u >> 8) : static_cast<std::uint8_t>(u);
  }
  std::uint8_t who_;
  double wobble_sign_ = 1.0;
  std::array<std::array<std::uint8_t, 128>, 4> regs_{};
  int bank_ = 0;
  std::array<double, 3> gyro_dps_{};
  std::array<double, 3> accel_g_{0.0, 0.0, 1.0};
};

/// An I2C bus with fake chips at addresses; any other address NACKs (ENXIO, as i2c-dev reports).
class FakeI2cBus final : public I2cBus {
 public:
  explicit FakeI2cBus(std::string name = "/dev/i2c-fake") : name_(std::move(name)) {}
  void attach(std::uint8_t address, FakeIcm20948* chip) { chips_[address] = chip; }
  const std::string& name() const override { return name_; }
  bool write_reg(std::uint8_t a, std::uint8_t reg, std::uint8_t v) noexcept override {
    auto it = chips_.find(a);
    if (it == chips_.end() || fail_) return nack();
    return it->second->write(reg, v);
  }
  bool read_regs(std::uint8_t a, std::uint8_t reg, std::uint8_t* out,
                 std::size_t n) noexcept override {
    auto it = chips_.find(a);
    if (it == chips_.end() || fail_) return nack();
    return it->second->read(reg, out, n);
  }
  const std::string& last_error() const override { return error_; }
  void set_failing(bool f) { fail_ = f; }

 private:
  bool nack() {
    error_ = "No such device or address";
    return false;
  }
  std::string name_, error_;
  std::map<std::uint8_t, FakeIcm20948*> chips_;
  bool fail_ = false;
};

/// A GPIO line whose level the test sets.
class FakeLine final : public GpioInput {
 public:
  explicit FakeLine(std::string name) : name_(std::move(name)) {}
  const std::string& name() const override { return name_; }
  bool read(bool& pressed) noexcept override {
    if (fail_) return false;
    pressed = level_;
    return true;
  }
  const std::string& last_error() const override { return error_; }
  void set(bool level) { level_ = level; }
  void set_failing(bool f) {
    fail_ = f;
    error_ = "line gone";
  }

 private:
  std::string name_, error_;
  bool level_ = false;
  bool fail_ = false;
};

}  // namespace stride::hw::testing
