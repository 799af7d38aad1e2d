// Host driver of the disturbance rig's firmware (firmware/disturbance on the Arduino Uno): the
// same framing as the motor controller's link (src/protocol) on its own serial port, at the
// firmware's baud. PropellerConfig carries the rig description's thrust curve (hw/hw_params: one
// curve for the simulated and the real rig), Arm/Disarm, PropellerCommand thrust per propeller in
// N, and PropellerTelemetry (DShot throttle sent, thrust after the ramp, status) with link
// statistics.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "hw/hw_params.hpp"
#include "hw/serial_port.hpp"
#include "protocol/protocol.h"

namespace stride::hw {

struct PropellerStats {
  long telemetry_ok = 0;
  long corrupt = 0;  ///< frames the decoder rejected (CRC, COBS, length, version, type)
  long lost = 0;     ///< telemetry sequence gaps
  long frames_sent = 0;
  long send_failures = 0;
  long commands_invalid = 0;      ///< NaN / out-of-range thrust withheld
  long firmware_rx_rejected = 0;  ///< frames the firmware rejected since the first telemetry
  std::string summary() const;
};

class PropellerClient {
 public:
  explicit PropellerClient(SerialPort& port, int write_timeout_us = 2000);

  bool send_config(const protocol::PropellerConfigMsg& config) noexcept;
  bool send_arm() noexcept;
  bool send_disarm() noexcept;
  /// Thrust per propeller (0 horizontal, 1 vertical), N >= 0; NaN/inf/negative/too large
  /// -> not sent (counted as invalid).
  bool send_thrust(double horizontal_N, double vertical_N) noexcept;
  /// Reads and decodes what arrived within timeout_us; PropellerTelemetry frames accepted, or -1
  /// when the port went away.
  int poll(int timeout_us) noexcept;
  /// Polls until a telemetry acknowledges frame `seq` (its last_seq_received); false on timeout.
  bool wait_ack(std::uint16_t seq, int timeout_us) noexcept;
  bool wait_telemetry(int timeout_us) noexcept;

  std::uint16_t next_seq() const { return seq_; }
  const protocol::PropellerTelemetryMsg& telemetry() const { return telemetry_; }
  long telemetry_count() const { return stats_.telemetry_ok; }
  std::int64_t telemetry_time_ns() const { return telemetry_time_ns_; }
  PropellerStats stats() const;

 private:
  bool send_frame(std::uint16_t len) noexcept;
  SerialPort& port_;
  int write_timeout_us_;
  std::uint16_t seq_ = 0;
  protocol::Decoder decoder_{};
  std::array<std::uint8_t, protocol::kMaxFrameBytes> tx_{};
  std::array<std::uint8_t, 256> rx_{};
  protocol::PropellerTelemetryMsg telemetry_{};
  std::int64_t telemetry_time_ns_ = 0;
  bool have_seq_ = false, have_rejected_base_ = false;
  std::uint16_t telemetry_seq_ = 0, rejected_base_ = 0;
  PropellerStats stats_;
};

/// Opens the port, waits for the first telemetry, Disarm, PropellerConfig (checked: configured,
/// not rejected), Arm (checked: armed). Throws DeviceError naming the device and the reason.
void propeller_handshake(const PropellerLinkParams& link,
                         const protocol::PropellerConfigMsg& config, SerialPort& port,
                         PropellerClient& client);

/// Failsafe: zero thrust and Disarm, until a telemetry confirms disarmed at throttle 0 (three
/// tries: the link may be dropping frames). Never throws.
void propeller_safe_stop(PropellerClient& client, int ack_timeout_us) noexcept;

/// "armed configured failsafe ..." for messages.
std::string describe_propeller_status(std::uint16_t status);

}  // namespace stride::hw
