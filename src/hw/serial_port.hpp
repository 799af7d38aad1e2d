// A termios serial port for the Arduino link: raw 8N1, any baud (1 Mbaud by default), exclusive,
// non-blocking with explicit timeouts, and a reconnect that re-opens the same device without
// resetting the Mega (HUPCL cleared: closing leaves DTR asserted, so the next open makes no DTR
// edge and the auto-reset circuit does not fire; docs/firmware.md "Port open resets").
//
// Nothing here sends anything on open or reconnect: encoder zero offsets live in the firmware and
// are only changed by an explicit SetZero (upstream re-zeroed on every port open).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace stride::hw {

/// A device that cannot be opened or configured; the message names the device and the reason.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SerialOptions {
  std::string device = "/dev/ttyACM0";
  int baud = 1000000;
  /// flock(LOCK_EX) + TIOCEXCL: a second stride (or a serial monitor) cannot share the port.
  bool exclusive = true;
};

/// Result of a read: bytes read (> 0), 0 on timeout, or kReadLost when the device went away
/// (USB unplugged, pty master closed).
inline constexpr long kReadLost = -1;

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Opens and configures the device. Throws DeviceError naming device and cause (missing,
  /// permission, busy, not a tty, unsupported baud).
  void open(const SerialOptions& options);
  /// Closes (idempotent, never throws).
  void close() noexcept;
  bool is_open() const { return fd_ >= 0; }
  const SerialOptions& options() const { return options_; }
  int fd() const { return fd_; }

  /// Closes and re-opens the same device with the same options; false (with the reason in
  /// last_error()) if it is not back yet. Never throws, never writes.
  bool reconnect() noexcept;
  const std::string& last_error() const { return last_error_; }

  /// Writes all n bytes, waiting for room up to timeout_us in total; false on timeout or a lost
  /// device (then the port is closed).
  bool write_all(const std::uint8_t* data, std::size_t n, int timeout_us) noexcept;
  /// Reads what is available, waiting up to timeout_us for the first byte (0: do not wait).
  long read_some(std::uint8_t* buf, std::size_t cap, int timeout_us) noexcept;
  /// Discards unread input and unsent output.
  void flush() noexcept;

  /// Monotonic reconnect counter (successful re-opens).
  long reconnects() const { return reconnects_; }

 private:
  void lost(const char* what, int err) noexcept;

  int fd_ = -1;
  SerialOptions options_;
  std::string last_error_;
  long reconnects_ = 0;
};

/// Sets an arbitrary baud on an open tty: a standard Bxxx constant where one exists, else
/// termios2 with BOTHER (serial_baud.cpp, kept apart because <asm/termbits.h> and <termios.h>
/// cannot share a translation unit). Returns 0 or an errno.
int set_tty_baud(int fd, int baud) noexcept;

}  // namespace stride::hw
