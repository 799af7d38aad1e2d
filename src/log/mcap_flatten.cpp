#include "log/mcap_flatten.hpp"

namespace stride::log {

FlattenedLog flatten_mcap(const std::string& path, const std::set<std::string>& topics,
                          const FlattenedRow& on_row) {
  FlattenedLog out;
  std::vector<std::string> names, values;
  out.scan = scan_mcap(
      path,
      [&](const McapChannelInfo& ch, const McapMessageView& m) {
        if (!topics.empty() && topics.count(ch.topic) == 0) return;
        FlattenedTopic& t = out.topics[ch.id];
        if (!t.error.empty()) return;
        if (!t.flattener) {
          // Schemas precede their channels in the file, so the scan has seen this one.
          t.error = "no schema";
          return;
        }
        if (!t.flattener->flatten(m.data, names, values)) {
          ++t.bad;
          return;
        }
        if (t.rows == 0) t.header = names;
        on_row(t, m.log_time_ns, names, values);
        ++t.rows;
      },
      [&](const McapChannelInfo& ch, const McapSchemaInfo* schema) {
        if (!topics.empty() && topics.count(ch.topic) == 0) return;
        FlattenedTopic& t = out.topics[ch.id];
        t.topic = ch.topic;
        if (t.flattener || !t.error.empty()) return;
        if (schema == nullptr || schema->encoding != "ros2msg" || ch.message_encoding != "cdr") {
          t.error = "not a ros2msg/cdr channel";
          return;
        }
        try {
          t.flattener = std::make_unique<msg::MessageFlattener>(schema->name, schema->data);
        } catch (const std::exception& e) {
          t.error = e.what();
        }
      });
  return out;
}

}  // namespace stride::log
