#include "bus/topics.hpp"

namespace stride::bus {

Qos default_qos(msg::TopicId topic) {
  switch (topic) {
    case msg::TopicId::kObservation:
    case msg::TopicId::kJointCommand:
    case msg::TopicId::kWalkingState:
    case msg::TopicId::kControllerTelemetry:  // the robot node waits for it like the state
    case msg::TopicId::kPropellerCommand:     // a request: the propeller node reads it reliably
      return Qos::kReliable;
    default:
      return Qos::kSensorData;
  }
}

std::string_view dds_type(msg::TopicId topic) {
  return msg::message_type(msg::kTopics[static_cast<int>(topic)].type).dds_name;
}

TopicWriter::TopicWriter(Participant& participant, msg::TopicId topic)
    : topic_(topic),
      writer_(&participant.writer(msg::kTopics[static_cast<int>(topic)].name, dds_type(topic),
                                  default_qos(topic), msg::kMaxMessageBytes)),
      sample_(msg::kMaxMessageBytes) {}

bool TopicWriter::publish(const CycleRecord& record) {
  sample_.size = static_cast<std::uint32_t>(
      msg::encode_topic(topic_, record, {sample_.bytes.data(), sample_.bytes.size()}));
  if (sample_.size == 0) return false;
  return writer_->publish(sample_);
}

TopicReader::TopicReader(Participant& participant, msg::TopicId topic)
    : reader_(&participant.reader(msg::kTopics[static_cast<int>(topic)].name, dds_type(topic),
                                  default_qos(topic), msg::kMaxMessageBytes)),
      sample_(msg::kMaxMessageBytes) {}

BusPublisher::BusPublisher(Participant& participant, std::span<const msg::TopicId> topics) {
  writers_.reserve(topics.size());
  for (msg::TopicId t : topics) writers_.emplace_back(participant, t);
}

void BusPublisher::write(const CycleRecord& record) {
  for (TopicWriter& w : writers_) w.publish(record);
}

}  // namespace stride::bus
