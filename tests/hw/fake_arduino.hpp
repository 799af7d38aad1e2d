// A fake Arduino Mega on a pty: a thread that speaks the wire protocol like the firmware does,
// because it *is* the firmware's logic (firmware/motor_controller/controller.h: message handling,
// arming, command watchdog, servo, telemetry), driven by a host clock instead of Timer5. The host
// side opens `device()` (a symlink to the pty slave, like /dev/ttyACM0) with the real SerialPort.
//
// Test knobs: corrupt or drop every n-th telemetry frame, go silent, unplug/replug (new pty behind
// the same path: a USB glitch, the MCU keeps its state) and reset the MCU (state and seq lost).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include "motor_controller/controller.h"
#include "protocol/protocol.h"

namespace stride::hw::testing {

struct FakeArduinoOptions {
  int period_us = 1000;     ///< control cycle (the firmware logic assumes its 1 ms period)
  int telemetry_every = 1;  ///< one telemetry frame every this many cycles (the link rate)
  int corrupt_every = 0;    ///< flip one byte of every n-th telemetry frame (0: never)
  int drop_every = 0;       ///< do not send every n-th telemetry frame; its seq is used up
};

class FakeArduino {
 public:
  /// Creates the pty and the symlink `link` to its slave, starts the thread.
  explicit FakeArduino(std::filesystem::path link, FakeArduinoOptions options = {});
  ~FakeArduino();
  FakeArduino(const FakeArduino&) = delete;
  FakeArduino& operator=(const FakeArduino&) = delete;

  std::string device() const { return link_.string(); }

  void set_counts(int joint, std::int32_t counts);
  void set_silent(bool silent) { silent_ = silent; }
  /// Closes the pty (the host sees EIO); plug() makes a new one behind the same path.
  void unplug();
  void plug();
  /// Power-on reset: controller state, offsets and sequence lost (as a DTR reset would).
  void reset_mcu();

  // What the firmware saw and did (thread-safe snapshots).
  std::uint16_t status();
  long commands_received();
  long frames_received();
  long rejected();
  long arms_received();
  std::uint8_t last_mode();
  /// Tick (ms) at which the watchdog latched, -1 if it did not; and of the last JointCommand.
  long watchdog_fired_ms();
  long last_command_ms();
  std::array<std::int32_t, 4> offsets();

 private:
  void open_pty();
  void close_pty();
  void run();

  std::filesystem::path link_;
  FakeArduinoOptions options_;
  std::mutex mutex_;
  int master_ = -1, slave_ = -1;
  firmware::Controller controller_{};
  protocol::Decoder decoder_{};
  std::array<std::int32_t, 4> counts_{};
  std::uint16_t seq_ = 0;
  std::uint32_t tick_ms_ = 0;
  long commands_ = 0, frames_ = 0, arms_ = 0, telemetry_sent_ = 0, cycles_ = 0;
  long watchdog_ms_ = -1, last_command_ms_ = -1;
  std::uint8_t last_mode_ = 0;
  std::atomic<bool> silent_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace stride::hw::testing
