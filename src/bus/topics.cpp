#include "bus/topics.hpp"

namespace stride::bus {

Qos default_qos(log::TopicId topic) {
  switch (topic) {
    case log::TopicId::kObservation:
    case log::TopicId::kJointCommand:
    case log::TopicId::kWalkingState:
    case log::TopicId::kPropellerCommand:  // a request: the propeller node reads it reliably
      return Qos::kReliable;
    default:
      return Qos::kSensorData;
  }
}

std::string_view dds_type(log::TopicId topic) {
  return log::message_type(log::kTopics[static_cast<int>(topic)].type).dds_name;
}

TopicWriter::TopicWriter(Participant& participant, log::TopicId topic)
    : topic_(topic),
      writer_(&participant.writer(log::kTopics[static_cast<int>(topic)].name, dds_type(topic),
                                  default_qos(topic), log::kMaxMessageBytes)),
      sample_(log::kMaxMessageBytes) {}

bool TopicWriter::publish(const Observation& obs, const JointCommand& cmd,
                          const ControllerState& st, const Diagnostics* diag) {
  sample_.size = static_cast<std::uint32_t>(
      log::encode_topic(topic_, obs, cmd, st, diag, {sample_.bytes.data(), sample_.bytes.size()}));
  if (sample_.size == 0) return false;
  return writer_->publish(sample_);
}

TopicReader::TopicReader(Participant& participant, log::TopicId topic)
    : reader_(&participant.reader(log::kTopics[static_cast<int>(topic)].name, dds_type(topic),
                                  default_qos(topic), log::kMaxMessageBytes)),
      sample_(log::kMaxMessageBytes) {}

BusCycleLog::BusCycleLog(Participant& participant, std::span<const log::TopicId> topics) {
  writers_.reserve(topics.size());
  for (log::TopicId t : topics) writers_.emplace_back(participant, t);
}

void BusCycleLog::write(const Observation& obs, const JointCommand& cmd, const ControllerState& st,
                        const Diagnostics* diag) {
  for (TopicWriter& w : writers_) w.publish(obs, cmd, st, diag);
}

}  // namespace stride::bus
