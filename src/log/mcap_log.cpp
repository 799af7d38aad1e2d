#include "log/mcap_log.hpp"

#include <algorithm>
#include <cmath>

namespace stride::log {

std::string sensor_data_qos_yaml() {
  // rmw enum values: history 1 = keep last, reliability 2 = best effort, durability 2 =
  // volatile, liveliness 1 = automatic; the 2147483647/4294967295 pair is "infinite".
  const std::string inf = "    sec: 2147483647\n    nsec: 4294967295\n";
  return "- history: 1\n  depth: 5\n  reliability: 2\n  durability: 2\n  deadline:\n" + inf +
         "  lifespan:\n" + inf + "  liveliness: 1\n  liveliness_lease_duration:\n" + inf +
         "  avoid_ros_namespace_conventions: false\n";
}

McapLog::McapLog(const std::string& path, const McapWriterOptions& options)
    : writer_(path, options) {
  for (const msg::TopicInfo& t : msg::kTopics) {
    if (!t.needs_diagnostics && !t.telemetry) channel(t.id);
  }
  writer_.flush();  // header, schemas and channels on disk before the first cycle
}

void McapLog::begin(const TelemetryNames& names) {
  const auto add = [&](msg::TopicId topic, std::span<const std::string_view> fields) {
    if (fields.empty()) return;
    const msg::TopicInfo& t = msg::kTopics[static_cast<int>(topic)];
    const msg::MessageTypeInfo& info = msg::message_type(t.type);
    const std::uint16_t schema =
        writer_.add_schema(info.ros_name, "ros2msg", msg::telemetry_schema(fields));
    schema_ids_[static_cast<int>(t.type)] = schema;
    channel_ids_[static_cast<int>(topic)] = writer_.add_channel(
        schema, t.name, "cdr", {{"offered_qos_profiles", sensor_data_qos_yaml()}});
  };
  add(msg::TopicId::kControllerTelemetry, names.controller);
  add(msg::TopicId::kBackendTelemetry, names.backend);
  writer_.flush();
}

McapLog::McapLog(const std::string& path, const McapWriterOptions& options,
                 std::span<const msg::TopicId> topics)
    : writer_(path, options) {
  for (msg::TopicId t : topics) channel(t);
  writer_.flush();
}

void McapLog::write_message(msg::TopicId topic, double time_s, std::span<const std::uint8_t> cdr) {
  if (cdr.empty() || cdr.size() > msg::kMaxMessageBytes) return;
  const auto time_ns = static_cast<std::uint64_t>(std::llround(std::max(0.0, time_s) * 1e9));
  const int i = static_cast<int>(topic);
  writer_.write(channel(topic), sequence_[i]++, time_ns, time_ns, cdr);
}

std::uint16_t McapLog::channel(msg::TopicId topic) {
  const msg::TopicInfo& t = msg::kTopics[static_cast<int>(topic)];
  std::uint16_t& id = channel_ids_[static_cast<int>(topic)];
  if (id != 0 || t.telemetry) return id;  // telemetry channels only from begin()
  std::uint16_t& schema = schema_ids_[static_cast<int>(t.type)];
  if (schema == 0) {
    const msg::MessageTypeInfo& info = msg::message_type(t.type);
    schema = writer_.add_schema(info.ros_name, "ros2msg", info.schema);
  }
  id = writer_.add_channel(schema, t.name, "cdr",
                           {{"offered_qos_profiles", sensor_data_qos_yaml()}});
  return id;
}

void McapLog::write(const CycleRecord& rec) {
  const double t = std::max(0.0, rec.obs.time_s);
  const auto time_ns = static_cast<std::uint64_t>(std::llround(t * 1e9));
  for (const msg::TopicInfo& topic : msg::kTopics) {
    if (topic.needs_diagnostics && !rec.has_diag) continue;
    if (topic.telemetry && channel_ids_[static_cast<int>(topic.id)] == 0) continue;
    const std::size_t n = msg::encode_topic(topic.id, rec, buffer_);
    if (n == 0) continue;
    const int i = static_cast<int>(topic.id);
    writer_.write(channel(topic.id), sequence_[i]++, time_ns, time_ns,
                  std::span<const std::uint8_t>(buffer_.data(), n));
  }
}

}  // namespace stride::log
