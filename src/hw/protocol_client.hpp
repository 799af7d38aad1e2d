// The host end of the wire protocol (docs/protocol.md) over a SerialPort: encodes and sends
// JointCommand / Arm / Disarm / SetZero / Config / Heartbeat frames with one sequence counter,
// feeds received bytes to the streaming decoder, keeps the latest Telemetry, and counts what the
// link did: frames ok / corrupt / lost (telemetry sequence gaps), and the round-trip time of each
// frame the firmware acknowledged through Telemetry::last_seq_received.
//
// Nothing allocates after construction; all methods are noexcept.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/types.hpp"
#include "hw/serial_port.hpp"
#include "protocol/protocol.h"

namespace stride::hw {

/// Monotonic clock in nanoseconds (CLOCK_MONOTONIC).
std::int64_t monotonic_ns() noexcept;

/// Round-trip times in 10 us bins up to 50 ms (the last bin collects everything above).
class RttHistogram {
 public:
  static constexpr int kBinUs = 10;
  static constexpr int kBins = 5000;
  void add(double rtt_us) noexcept;
  long count() const { return count_; }
  double min_us() const { return count_ ? min_us_ : 0.0; }
  double max_us() const { return count_ ? max_us_ : 0.0; }
  double mean_us() const { return count_ ? sum_us_ / static_cast<double>(count_) : 0.0; }
  /// Upper edge of the bin holding the q-quantile (q in [0, 1]); 0 when empty.
  double quantile_us(double q) const noexcept;
  /// "n 9990, min 412 us, p50 520, p90 610, p99 780, p99.9 1210, max 1830 us"
  std::string summary() const;
  /// Non-empty bins as "upper_edge_us count" lines (for rtt.csv).
  std::string csv() const;
  void merge(const RttHistogram& other) noexcept;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  long count_ = 0;
  double min_us_ = 0.0, max_us_ = 0.0, sum_us_ = 0.0;
};

/// What the link did since the client was created (survives reconnects).
struct LinkStats {
  long frames_sent = 0;
  long send_failures = 0;     ///< write timed out or the port was lost
  long commands_invalid = 0;  ///< JointCommands refused before the wire (NaN, negative gain)
  long telemetry_ok = 0;      ///< accepted Telemetry frames
  long other_ok = 0;          ///< accepted frames of other types (ignored)
  long corrupt = 0;           ///< frames the decoder rejected (CRC, COBS, length, ...)
  long bad_version = 0;       ///< of those: intact frames of another protocol version
  long lost = 0;              ///< Telemetry frames missing from sequence gaps
  long seq_jumps = 0;         ///< Telemetry sequence restarted (firmware reset) or repeated
  long acked = 0;             ///< sent frames seen in last_seq_received (RTT samples)
  long reconnects = 0;
  long firmware_rx_rejected = 0;  ///< frames the firmware rejected since reset_stats()
  RttHistogram rtt;
  /// "telemetry 9998 ok, 0 corrupt, 0 lost, 0 seq jumps; sent 10000 (0 failed); ..."
  std::string summary() const;
};

class ProtocolClient {
 public:
  /// port must outlive the client. write_timeout_us bounds each frame's write.
  explicit ProtocolClient(SerialPort& port, int write_timeout_us = 2000);

  /// One 0x00 so the firmware's decoder drops any partial frame before ours (docs/protocol.md).
  bool send_delimiter() noexcept;
  /// Returns false (nothing sent, counted) if the command holds NaN/inf or a negative gain.
  bool send_joint_command(const JointCommand& cmd) noexcept;
  bool send_arm() noexcept;
  bool send_disarm() noexcept;
  bool send_heartbeat() noexcept;
  bool send_set_zero(const protocol::SetZeroSi& zero) noexcept;
  bool send_config(const protocol::ConfigMsg& config) noexcept;

  /// Reads and decodes what arrives within timeout_us (0: only what is buffered). Returns the
  /// number of Telemetry frames accepted; -1 if the port was lost.
  int poll(int timeout_us) noexcept;
  /// Polls until a Telemetry acknowledges seq (last_seq_received == seq, mod 2^16) or the timeout
  /// passes; true if acknowledged.
  bool wait_ack(std::uint16_t seq, int timeout_us) noexcept;
  /// Polls until a new Telemetry arrives or the timeout passes.
  bool wait_telemetry(int timeout_us) noexcept;

  /// After SerialPort::reconnect(): new decoder (its counters are folded into stats), delimiter.
  void on_reconnect() noexcept;

  bool has_telemetry() const { return telemetry_count_ > 0; }
  long telemetry_count() const { return telemetry_count_; }
  const protocol::TelemetryMsg& telemetry() const { return telemetry_; }
  std::uint16_t telemetry_seq() const { return telemetry_seq_; }
  std::int64_t telemetry_time_ns() const { return telemetry_time_ns_; }
  /// Seq the next frame will carry; the last sent one is next_seq() - 1.
  std::uint16_t next_seq() const { return seq_; }
  std::uint16_t last_sent_seq() const { return static_cast<std::uint16_t>(seq_ - 1); }
  /// Statistics, decoder counters included up to now.
  LinkStats stats() const noexcept;
  /// Starts the statistics afresh (e.g. once the link is synchronised, so the partial frame that
  /// was in flight when the port opened is not counted against the run).
  void reset_stats() noexcept;
  SerialPort& port() { return port_; }

 private:
  bool send_frame(std::uint16_t len) noexcept;
  void on_accepted(std::int64_t t_ns) noexcept;
  void fold_decoder() noexcept;

  SerialPort& port_;
  int write_timeout_us_;
  std::uint16_t seq_ = 0;
  protocol::Decoder decoder_{};
  std::array<std::uint8_t, protocol::kMaxFrameBytes> tx_{};
  std::array<std::uint8_t, 512> rx_{};
  // Send time of the last 256 frames by seq & 0xFF, for the round-trip time.
  struct Sent {
    std::uint16_t seq = 0;
    bool pending = false;
    std::int64_t t_ns = 0;
  };
  std::array<Sent, 256> sent_{};
  protocol::TelemetryMsg telemetry_{};
  std::uint16_t telemetry_seq_ = 0;
  std::int64_t telemetry_time_ns_ = 0;
  long telemetry_count_ = 0;
  LinkStats stats_;
  protocol::DecoderStats folded_{};  // counters of decoders replaced at reconnects
  long telemetry_seen_in_decoder_ = 0;
  bool have_telemetry_seq_ = false;
  std::uint16_t firmware_rejected_base_ = 0;  // firmware's rx_rejected at reset_stats()
};

}  // namespace stride::hw
