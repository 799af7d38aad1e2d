#include "fake_arduino.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>

namespace stride::hw::testing {

FakeArduino::FakeArduino(std::filesystem::path link, FakeArduinoOptions options)
    : link_(std::move(link)), options_(options) {
  firmware::controller_init(controller_);
  protocol::decoder_reset(decoder_);
  open_pty();
  thread_ = std::thread([this] { run(); });
}

FakeArduino::~FakeArduino() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  close_pty();
}

void FakeArduino::open_pty() {
  termios raw{};
  cfmakeraw(&raw);
  cfsetispeed(&raw, B1000000);
  cfsetospeed(&raw, B1000000);
  char name[128];
  int m = -1, s = -1;
  if (openpty(&m, &s, name, &raw, nullptr) != 0) throw std::runtime_error("openpty failed");
  fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
  std::error_code ec;
  std::filesystem::remove(link_, ec);
  std::filesystem::create_symlink(name, link_);
  master_ = m;
  slave_ = s;  // kept open so the master never reads EIO while the host has the port closed
}

void FakeArduino::close_pty() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
  std::error_code ec;
  std::filesystem::remove(link_, ec);
}

void FakeArduino::unplug() {
  std::lock_guard lock(mutex_);
  close_pty();
}

void FakeArduino::plug() {
  std::lock_guard lock(mutex_);
  if (master_ < 0) open_pty();
}

void FakeArduino::reset_mcu() {
  std::lock_guard lock(mutex_);
  firmware::controller_init(controller_);
  protocol::decoder_reset(decoder_);
  seq_ = 0;
  watchdog_ms_ = -1;
}

void FakeArduino::set_counts(int joint, std::int32_t counts) {
  std::lock_guard lock(mutex_);
  counts_[static_cast<std::size_t>(joint)] = counts;
}

std::uint16_t FakeArduino::status() {
  std::lock_guard lock(mutex_);
  protocol::TelemetryMsg t{};
  firmware::controller_telemetry(controller_, 0, 0, 0, t);
  return t.status;
}
long FakeArduino::commands_received() {
  std::lock_guard lock(mutex_);
  return commands_;
}
long FakeArduino::frames_received() {
  std::lock_guard lock(mutex_);
  return frames_;
}
long FakeArduino::rejected() {
  std::lock_guard lock(mutex_);
  return static_cast<long>(protocol::rejected_total(decoder_.stats));
}
long FakeArduino::arms_received() {
  std::lock_guard lock(mutex_);
  return arms_;
}
std::uint8_t FakeArduino::last_mode() {
  std::lock_guard lock(mutex_);
  return last_mode_;
}
long FakeArduino::watchdog_fired_ms() {
  std::lock_guard lock(mutex_);
  return watchdog_ms_;
}
long FakeArduino::last_command_ms() {
  std::lock_guard lock(mutex_);
  return last_command_ms_;
}
std::array<std::int32_t, 4> FakeArduino::offsets() {
  std::lock_guard lock(mutex_);
  return {controller_.offset_counts[0], controller_.offset_counts[1], controller_.offset_counts[2],
          controller_.offset_counts[3]};
}

void FakeArduino::run() {
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const int tick_ms = options_.period_us >= 1000 ? options_.period_us / 1000 : 1;
  std::uint8_t rx[512];
  std::uint8_t tx[protocol::kMaxFrameBytes];
  while (!stop_) {
    next.tv_nsec += static_cast<long>(options_.period_us) * 1000;
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    std::lock_guard lock(mutex_);
    tick_ms_ += static_cast<std::uint32_t>(tick_ms);
    if (master_ < 0) continue;
    for (;;) {
      const ssize_t n = ::read(master_, rx, sizeof rx);
      if (n <= 0) break;
      for (ssize_t i = 0; i < n; ++i) {
        if (protocol::decoder_push(decoder_, rx[i]) != protocol::kDecodeAccepted) continue;
        ++frames_;
        const protocol::Message& msg = decoder_.msg;
        if (msg.type == protocol::kMsgJointCommand) {
          ++commands_;
          last_mode_ = msg.body.joint_command.mode;
          last_command_ms_ = tick_ms_;
        }
        if (msg.type == protocol::kMsgArm) ++arms_;
        firmware::controller_handle(controller_, msg, tick_ms_, counts_.data());
      }
    }
    firmware::controller_cycle(controller_, counts_.data(), tick_ms_, 1, protocol::nan_f());
    if ((controller_.safety.fault & servo::kFaultWatchdog) && watchdog_ms_ < 0) {
      watchdog_ms_ = tick_ms_;
    }
    if (silent_) continue;
    if (options_.telemetry_every > 1 && ++cycles_ % options_.telemetry_every != 0) continue;
    protocol::TelemetryMsg t{};
    firmware::controller_telemetry(
        controller_, 50, static_cast<std::uint16_t>(protocol::rejected_total(decoder_.stats)), 0,
        t);
    const std::uint16_t seq = seq_++;
    ++telemetry_sent_;
    if (options_.drop_every > 0 && telemetry_sent_ % options_.drop_every == 0) continue;
    const std::uint16_t len = protocol::encode_telemetry(t, seq, tx, sizeof tx);
    if (options_.corrupt_every > 0 && telemetry_sent_ % options_.corrupt_every == 0) {
      tx[len / 2] ^= 0x5A;  // a payload byte: COBS still frames it, the CRC catches it
      if (tx[len / 2] == 0) tx[len / 2] = 0x01;
    }
    std::size_t off = 0;
    while (off < len) {
      const ssize_t w = ::write(master_, tx + off, len - off);
      if (w <= 0) break;  // host not reading: the pty buffer is full, drop like a UART would
      off += static_cast<std::size_t>(w);
    }
  }
}

}  // namespace stride::hw::testing
