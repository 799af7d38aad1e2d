// Register access to I2C devices, behind a small interface so drivers can be tested against
// register-level fakes (there is no /dev/i2c-* in CI).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stride::hw {

class I2cBus {
 public:
  virtual ~I2cBus() = default;
  /// The bus as a user names it ("/dev/i2c-1"), for messages.
  virtual const std::string& name() const = 0;
  /// Writes one register; false if the device did not acknowledge (reason in last_error()).
  virtual bool write_reg(std::uint8_t address, std::uint8_t reg, std::uint8_t value) noexcept = 0;
  /// Reads n consecutive registers from reg (auto-increment, one repeated-start transfer).
  virtual bool read_regs(std::uint8_t address, std::uint8_t reg, std::uint8_t* out,
                         std::size_t n) noexcept = 0;
  virtual const std::string& last_error() const = 0;
};

/// Linux i2c-dev: one I2C_RDWR transfer per access (register write + repeated start + read),
/// so several devices share the bus without I2C_SLAVE switching.
class LinuxI2cBus final : public I2cBus {
 public:
  /// Opens e.g. "/dev/i2c-1"; throws DeviceError naming it (missing: "enable I2C", permission).
  explicit LinuxI2cBus(std::string path);
  ~LinuxI2cBus() override;
  LinuxI2cBus(const LinuxI2cBus&) = delete;
  LinuxI2cBus& operator=(const LinuxI2cBus&) = delete;

  const std::string& name() const override { return path_; }
  bool write_reg(std::uint8_t address, std::uint8_t reg, std::uint8_t value) noexcept override;
  bool read_regs(std::uint8_t address, std::uint8_t reg, std::uint8_t* out,
                 std::size_t n) noexcept override;
  const std::string& last_error() const override { return error_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string error_;
};

}  // namespace stride::hw
