#include "hw/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace stride::hw {

int set_tty_baud_termios2(int fd, int baud) noexcept;  // serial_baud.cpp

namespace {

speed_t standard_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return B0;
  }
}

std::string errno_text(int err) { return std::strerror(err); }

long now_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1000000L + ts.tv_nsec / 1000;
}

}  // namespace

int set_tty_baud(int fd, int baud) noexcept {
  const speed_t s = standard_speed(baud);
  if (s != B0) {
    termios t{};
    if (tcgetattr(fd, &t) != 0) return errno;
    cfsetispeed(&t, s);
    cfsetospeed(&t, s);
    if (tcsetattr(fd, TCSANOW, &t) != 0) return errno;
    return 0;
  }
  return set_tty_baud_termios2(fd, baud);
}

SerialPort::~SerialPort() { close(); }

void SerialPort::open(const SerialOptions& options) {
  close();
  options_ = options;
  const std::string& dev = options.device;
  if (options.baud <= 0) throw DeviceError(dev + ": baud must be positive");
  // O_NOCTTY: the link must never become our controlling terminal (a hang-up would signal us).
  const int fd = ::open(dev.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    std::string why = errno_text(err);
    if (err == ENOENT) why += " (is the Arduino plugged in? see docs/hardware.md)";
    if (err == EACCES) why += " (add yourself to the 'dialout' group)";
    if (err == EBUSY) why += " (another program has it open exclusively)";
    throw DeviceError(dev + ": cannot open: " + why);
  }
  auto fail = [&](const std::string& what) {
    ::close(fd);
    throw DeviceError(dev + ": " + what);
  };
  if (!isatty(fd)) fail("not a serial device (tty)");
  if (options.exclusive) {
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      fail(errno == EWOULDBLOCK ? "in use by another process (flock held)"
                                : "flock: " + errno_text(errno));
    }
    if (ioctl(fd, TIOCEXCL) != 0) fail("TIOCEXCL: " + errno_text(errno));
  }
  termios t{};
  if (tcgetattr(fd, &t) != 0) fail("tcgetattr: " + errno_text(errno));
  cfmakeraw(&t);  // 8 bits, no parity, no echo, no line editing, no CR/LF translation
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  // Closing must not drop DTR: the next open would reset the Mega and lose its encoder zero.
  t.c_cflag &= ~static_cast<tcflag_t>(HUPCL);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;  // reads never block: poll() does the waiting, with a timeout
  t.c_cc[VTIME] = 0;
  if (tcsetattr(fd, TCSANOW, &t) != 0) fail("tcsetattr: " + errno_text(errno));
  if (const int err = set_tty_baud(fd, options.baud); err != 0) {
    fail("baud " + std::to_string(options.baud) + " not supported: " + errno_text(err));
  }
  tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  last_error_.clear();
}

void SerialPort::close() noexcept {
  if (fd_ < 0) return;
  if (options_.exclusive) ioctl(fd_, TIOCNXCL);
  ::close(fd_);  // releases the flock too
  fd_ = -1;
}

bool SerialPort::reconnect() noexcept {
  close();
  try {
    SerialOptions o = options_;
    open(o);
    ++reconnects_;
    return true;
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return false;
  }
}

void SerialPort::lost(const char* what, int err) noexcept {
  last_error_ = options_.device + ": " + what + ": " + (err ? errno_text(err) : "hang-up");
  close();
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n, int timeout_us) noexcept {
  if (fd_ < 0) return false;
  const long deadline = now_us() + timeout_us;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      lost("write", errno);
      return false;
    }
    const long left = deadline - now_us();
    if (left <= 0) {
      last_error_ = options_.device + ": write timed out";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    const int ms = static_cast<int>((left + 999) / 1000);
    if (poll(&p, 1, ms) > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
      lost("write", 0);
      return false;
    }
  }
  return true;
}

long SerialPort::read_some(std::uint8_t* buf, std::size_t cap, int timeout_us) noexcept {
  if (fd_ < 0) return kReadLost;
  bool hangup = false;
  for (;;) {
    const ssize_t r = ::read(fd_, buf, cap);
    if (r > 0) return r;
    if (r < 0 && errno != EAGAIN && errno != EINTR) {
      lost("read", errno);  // EIO: USB-serial gone or pty master closed
      return kReadLost;
    }
    // With VMIN = 0 a read of 0 is "no data" -- unless poll reported a hang-up: then it is EOF.
    if (hangup) {
      lost("read", 0);
      return kReadLost;
    }
    if (timeout_us <= 0) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
        lost("read", 0);
        return kReadLost;
      }
      return 0;
    }
    // ppoll: microsecond timeouts (poll() would round a 300 us wait up to 1 ms).
    pollfd p{fd_, POLLIN, 0};
    timespec ts{timeout_us / 1000000, static_cast<long>(timeout_us % 1000000) * 1000};
    const int n = ppoll(&p, 1, &ts, nullptr);
    if (n == 0) return 0;
    if (n < 0) {
      if (errno == EINTR) return 0;
      lost("poll", errno);
      return kReadLost;
    }
    hangup = (p.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0;
    timeout_us = 0;  // data (or an error) is there now: one more read, no second wait
  }
}

void SerialPort::flush() noexcept {
  if (fd_ >= 0) tcflush(fd_, TCIOFLUSH);
}

}  // namespace stride::hw
