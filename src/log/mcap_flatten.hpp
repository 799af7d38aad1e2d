// A log's ROS 2 messages flattened into named columns, topic by topic: what `stride log
// export-csv` writes as CSV and the Python module's read_log() returns as arrays. One pass over
// the file (log/mcap_reader.hpp); a topic's decoder is made from its schema when its Channel
// record is read.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "log/mcap_reader.hpp"
#include "msg/msg_flatten.hpp"

namespace stride::log {

/// One channel's state during and after the pass.
struct FlattenedTopic {
  std::string topic;
  std::unique_ptr<msg::MessageFlattener> flattener;
  std::vector<std::string> header;  ///< the first message's column names
  std::uint64_t rows = 0;           ///< messages handed to the row callback
  std::uint64_t bad = 0;            ///< malformed messages, skipped
  std::string error;                ///< why the topic is not decoded ("" : decoded)
};

/// Called once per decoded message; `names` may differ from topic.header when a message has
/// other sequence lengths.
using FlattenedRow = std::function<void(FlattenedTopic& topic, std::uint64_t log_time_ns,
                                        const std::vector<std::string>& names,
                                        const std::vector<std::string>& values)>;

struct FlattenedLog {
  McapScan scan;
  std::map<std::uint16_t, FlattenedTopic> topics;  ///< by channel id, the chosen topics only
};

/// Flattens the messages of `topics` (empty: all) of `path`. Throws std::runtime_error if the
/// file cannot be opened or is not MCAP.
FlattenedLog flatten_mcap(const std::string& path, const std::set<std::string>& topics,
                          const FlattenedRow& on_row);

}  // namespace stride::log
