// stride's topics on DDS: one writer/reader per msg::TopicId, encoding with the same functions as
// log.mcap (src/log/ros_messages.hpp), so a message on the wire is byte-for-byte the one logged.
#pragma once

#include <span>
#include <vector>

#include "bus/participant.hpp"
#include "core/interfaces.hpp"
#include "msg/ros_messages.hpp"

namespace stride::bus {

/// The lockstep topics (observation, joint command, walking state, controller telemetry) are
/// reliable: the robot node waits for each cycle's command, state and telemetry. Everything else is
/// ROS 2 sensor data (best effort, keep last).
Qos default_qos(msg::TopicId topic);

/// DDS type name of a topic's message.
std::string_view dds_type(msg::TopicId topic);

/// A topic's writer with its encode buffer (nothing allocates per message).
class TopicWriter {
 public:
  TopicWriter(Participant& participant, msg::TopicId topic);
  /// Encodes the topic's message for one cycle and sends it; false if not sent (the topic needs
  /// Diagnostics or telemetry the record lacks, or DDS refused it).
  bool publish(const CycleRecord& record);
  /// Sends an already-encoded sample.
  bool publish_sample() { return writer_->publish(sample_); }
  CdrSample& sample() { return sample_; }
  Writer& writer() { return *writer_; }
  msg::TopicId topic() const { return topic_; }

 private:
  msg::TopicId topic_;
  Writer* writer_;
  CdrSample sample_;
};

/// A topic's reader with its receive buffer.
class TopicReader {
 public:
  TopicReader(Participant& participant, msg::TopicId topic);
  /// Takes the next message; its bytes are in bytes() until the next take().
  bool take() { return reader_->take(sample_); }
  std::span<const std::uint8_t> bytes() const { return {sample_.bytes.data(), sample_.size}; }
  const CdrSample& sample() const { return sample_; }
  Reader& reader() { return *reader_; }

 private:
  Reader* reader_;
  CdrSample sample_;
};

/// A sink that publishes a set of topics every cycle (the robot node's standard topics, the
/// controller node's walking state and telemetry, a live view of an in-process run).
class BusPublisher final : public CycleSink {
 public:
  BusPublisher(Participant& participant, std::span<const msg::TopicId> topics);
  void write(const CycleRecord& record) override;
  std::vector<TopicWriter>& writers() { return writers_; }

 private:
  std::vector<TopicWriter> writers_;
};

}  // namespace stride::bus
