#include "hw/i2c_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hw/serial_port.hpp"  // DeviceError

namespace stride::hw {

LinuxI2cBus::LinuxI2cBus(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    std::string why = std::strerror(err);
    if (err == ENOENT) why += " (enable I2C: raspi-config, or dtparam=i2c_arm=on in config.txt)";
    if (err == EACCES) why += " (add yourself to the 'i2c' group)";
    throw DeviceError(path_ + ": cannot open I2C bus: " + why);
  }
}

LinuxI2cBus::~LinuxI2cBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool LinuxI2cBus::write_reg(std::uint8_t address, std::uint8_t reg, std::uint8_t value) noexcept {
  std::uint8_t buf[2] = {reg, value};
  i2c_msg msg{address, 0, 2, buf};
  i2c_rdwr_ioctl_data xfer{&msg, 1};
  if (ioctl(fd_, I2C_RDWR, &xfer) < 0) {
    error_ = std::strerror(errno);
    return false;
  }
  return true;
}

bool LinuxI2cBus::read_regs(std::uint8_t address, std::uint8_t reg, std::uint8_t* out,
                            std::size_t n) noexcept {
  i2c_msg msgs[2] = {{address, 0, 1, &reg}, {address, I2C_M_RD, static_cast<__u16>(n), out}};
  i2c_rdwr_ioctl_data xfer{msgs, 2};
  if (ioctl(fd_, I2C_RDWR, &xfer) < 0) {
    error_ = std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace stride::hw
