// The real robot as a stride::Backend: one synchronous cycle per control period (the loop's
// real-time pacer holds it) -- read() drains the firmware's telemetry, reads both IMUs and the
// foot switches and builds the Observation; write() sends the JointCommand. Anything missing,
// stale, NaN or implausible latches a fault: link_ok goes false (the controller falls to its safe
// state) and every later command is replaced by the stop command (damping; disabled in dry-run).
//
// Dry-run: the firmware is never armed and every command goes out with mode disabled, so the
// motors cannot be driven; devices that are absent are replaced by stand-ins (reported), so the
// whole stack can be exercised against a bare Arduino or the simulated firmware.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/interfaces.hpp"
#include "hw/gpio_input.hpp"
#include "hw/hw_params.hpp"
#include "hw/i2c_bus.hpp"
#include "hw/icm20948.hpp"
#include "hw/protocol_client.hpp"
#include "hw/realtime.hpp"
#include "hw/serial_port.hpp"
#include "model/robot_description.hpp"
#include "protocol/host_convert.hpp"
#include "sensing/estimators.hpp"
#include "sensing/host_checks.hpp"

namespace stride::hw {

/// How devices are opened (Linux by default; tests substitute fakes).
struct DeviceFactory {
  std::function<std::unique_ptr<I2cBus>(const std::string& path)> i2c;
  std::function<std::unique_ptr<GpioInput>(const GpioLineOptions&)> gpio;
  static DeviceFactory linux_devices();
};

/// The sensors that could be opened; null = absent (why in the matching *_error).
struct Sensors {
  std::unique_ptr<I2cBus> i2c;
  std::unique_ptr<Icm20948> pelvis_imu, boom_imu;
  std::unique_ptr<GpioInput> right_foot, left_foot;
  std::string i2c_error, pelvis_error, boom_error, right_error, left_error;
};

/// Opens and initialises every sensor, recording why each absent one is absent. Never throws.
Sensors open_sensors(const HwParams& hw, const DeviceFactory& factory);

/// Firmware state words for messages (protocol's, which the simulation's host shares).
using protocol::describe_status;

/// Opens the serial port and waits for the firmware's first telemetry; throws DeviceError with
/// the device and the reason (no device, no telemetry: not flashed / wrong baud / other protocol).
void connect_firmware(const HwParams& hw, SerialPort& port, ProtocolClient& client);

/// connect_firmware, then Disarm (a previous session may have left it armed) and Config, checked
/// through the acknowledging telemetry. Throws DeviceError with the reason.
void handshake(const HwParams& hw, const model::RobotDescription& robot, SerialPort& port,
               ProtocolClient& client);

/// `stride hw calibrate`'s encoder part, robot held still in hw.calibration_pose_rad: SetZero of
/// all four joints (firmware offsets) and the same offsets for the host, computed from the counts
/// the firmware zeroed at. Retries when the robot moved meanwhile; throws when it keeps moving.
std::array<std::int32_t, 4> zero_encoders(const HwParams& hw, const model::RobotDescription& robot,
                                          ProtocolClient& client);

struct HardwareOptions {
  bool dry_run = true;
  double rate_hz = 1000.0;
};

/// The robot's lifecycle. Transitions happen only in start(), write() (the first command arms)
/// and stop(); all but start() are noexcept. A fault is a latch on top of it: from then on every
/// command is replaced by the stop command.
enum class HwState : std::uint8_t {
  kIdle,     ///< constructed: the firmware has not been spoken to
  kStarted,  ///< handshake, zero and calibration done; the firmware is disarmed
  kArmed,    ///< armed at the first command (never in dry-run)
  kStopped,  ///< stop() ran: stop commands sent, firmware disarmed; nothing more is sent
};
std::string_view name(HwState state);

class HardwareRobot final : public Backend {
 public:
  HardwareRobot(const HwParams& hw, const model::RobotDescription& robot,
                const HardwareOptions& options, Sensors sensors);
  ~HardwareRobot() override;

  /// Handshake before the loop: connect, Disarm, Config (checked), encoder zero (checked unless
  /// dry-run), gyro-bias calibration. Throws DeviceError / runtime_error with the reason; the
  /// motors are never enabled when it throws. It does not arm: the first write() does (unless
  /// dry-run), so the firmware's command watchdog never runs before there is a command.
  void start(const Calibration& calibration);
  /// start() with the calibration file of hw.calibration_file.
  void start() override;

  Observation read() override;
  /// Sends the command (once per link period: hw.serial.link_rate_hz). The first valid one, without
  /// a fault latched before it, first arms the firmware (Arm, acknowledged, status armed; one
  /// ack round trip) and goes out right after the acknowledgement.
  void write(const JointCommand& command) override;
  /// stop_cycles stop commands at the link rate, then Disarm; idempotent.
  void stop() noexcept override;
  const Diagnostics* diagnostics() const override { return &diag_; }

  /// Why the run's first fault happened ("" if none).
  const std::string& fault() const { return fault_; }
  /// Stand-ins used (dry-run) and other notes for the operator, one per line.
  const std::vector<std::string>& notes() const { return notes_; }
  LinkStats link_stats() const { return client_.stats(); }
  HwState state() const { return state_; }
  long stop_commands_sent() const { return stop_commands_sent_; }
  /// Whether the firmware was armed during this run (false in dry-run, and when no command came).
  bool was_armed() const { return was_armed_; }
  /// Control cycles per link period (control rate / hw.serial.link_rate_hz).
  int link_period_cycles() const { return link_period_cycles_; }
  ProtocolClient& client() { return client_; }
  SerialPort& port() { return port_; }
  long imu_failed_reads() const { return imu_failed_reads_; }

 private:
  void latch_fault(const std::string& why) noexcept;
  bool arm() noexcept;
  JointCommand stop_command() const;
  bool poll_link(double now_s) noexcept;
  void read_imus(Observation& obs, double dt_s) noexcept;
  void read_switches(Observation& obs, double now_s) noexcept;

  HwParams hw_;
  model::RobotDescription robot_;
  HardwareOptions options_;
  Sensors sensors_;
  SerialPort port_;
  ProtocolClient client_;
  sensing::PitchFilter pitch_filter_;
  sensing::BoomSpeed boom_speed_;
  sensing::Debouncer right_debounce_, left_debounce_;
  std::array<std::int32_t, 4> offsets_{};
  double counts_per_rad_ = 0.0;
  HwState state_ = HwState::kIdle;
  bool was_armed_ = false;  // for the report: state_ ends in kStopped either way
  int link_period_cycles_ = 1;
  double period_s_ = 1e-3;
  std::int64_t start_ns_ = 0;  // monotonic time of the first read(): the observation clock
  long reads_ = 0;
  std::string fault_;
  std::vector<std::string> notes_;
  Diagnostics diag_;
  Observation last_{};
  long last_telemetry_count_ = 0;
  double last_telemetry_s_ = 0.0;
  double last_reconnect_try_s_ = -1e9;
  sensing::FailedReads pelvis_failures_, boom_failures_;
  sensing::PlausibilityLimits plausibility_;
  long imu_failed_reads_ = 0;
  long stop_commands_sent_ = 0;
  long writes_ = 0;
  bool pitch_started_ = false;
};

}  // namespace stride::hw
