// McapLog: the per-cycle sink that writes every stride topic (see msg::kTopics) into an MCAP file
// with ROS 2 conventions (profile "ros2", ros2msg schemas, CDR messages), for any back-end.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "core/interfaces.hpp"
#include "log/mcap_writer.hpp"
#include "msg/ros_messages.hpp"

namespace stride::log {

/// ROS 2's "sensor data" QoS (best effort, keep last 5, volatile) in rosbag2's
/// offered_qos_profiles YAML, which `ros2 bag play` uses to create its publishers.
std::string sensor_data_qos_yaml();

class McapLog final : public CycleSink {
 public:
  /// Creates `path`; throws std::runtime_error naming it on failure.
  McapLog(const std::string& path, const McapWriterOptions& options);
  /// Only `topics` get their channel up front; any other appears on its first message (a node
  /// that logs a few topics, e.g. the propeller node).
  McapLog(const std::string& path, const McapWriterOptions& options,
          std::span<const msg::TopicId> topics);
  /// The telemetry topics' schemas from the run's names (a component without telemetry has no
  /// channel).
  void begin(const TelemetryNames& names) override;
  /// Writes one message per topic, log time = publish time = header.stamp = obs.time_s. Topics
  /// that need Diagnostics get their channel on the first cycle that has them.
  void write(const CycleRecord& record) override;
  /// Finishes the file (summary, footer).
  void end() override { close(); }
  /// One already-encoded message of `topic` (a complete CDR message as on the bus, e.g. as
  /// received), log time = publish time = time_s (clamped at 0). Empty or oversized -> ignored.
  void write_message(msg::TopicId topic, double time_s, std::span<const std::uint8_t> cdr);
  /// Finishes the file (summary, footer); throws on a write error. Also done by the destructor.
  void close() { writer_.close(); }
  const McapWriter& writer() const { return writer_; }

 private:
  std::uint16_t channel(msg::TopicId topic);

  McapWriter writer_;
  std::array<std::uint16_t, msg::kNumMessageTypes> schema_ids_{};
  std::array<std::uint16_t, msg::kNumTopics> channel_ids_{};
  std::array<std::uint32_t, msg::kNumTopics> sequence_{};
  std::array<std::uint8_t, msg::kMaxMessageBytes> buffer_{};
};

}  // namespace stride::log
