// A streaming MCAP reader (https://mcap.dev/spec) for stride's logs and any MCAP file whose chunks
// are uncompressed or zstd-compressed (lz4 chunks are reported and skipped):
// reads records front to back, the records inside chunks included, and stops cleanly at the first
// incomplete record, so a file cut short by a killed writer reads up to its last complete chunk.
// Checks the CRC-32s the writer left (chunks, data section, summary) and reports mismatches.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace stride::log {

struct McapSchemaInfo {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannelInfo {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::vector<std::pair<std::string, std::string>> metadata;
};

struct McapMessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::span<const std::uint8_t> data;  ///< valid during the callback only
};

/// What a front-to-back read found.
struct McapScan {
  std::string profile, library;
  std::map<std::uint16_t, McapSchemaInfo> schemas;
  std::map<std::uint16_t, McapChannelInfo> channels;
  std::map<std::uint16_t, std::uint64_t> message_counts;  ///< per channel id
  std::uint64_t message_count = 0;
  std::uint64_t start_time_ns = 0, end_time_ns = 0;  ///< log time range of the messages read
  std::uint32_t chunk_count = 0;
  std::uint64_t chunk_bytes = 0;         ///< total size of the chunks' records (uncompressed)
  std::uint64_t stored_chunk_bytes = 0;  ///< ... as stored in the file (compressed)
  std::set<std::string> compressions;    ///< chunk compressions seen ("zstd"; none: empty)
  std::uint32_t message_index_count = 0;
  bool data_end = false;  ///< the Data End record was reached
  bool complete = false;  ///< footer and trailing magic were read: the writer finished
  // From the summary section (if any).
  std::uint32_t summary_chunk_indexes = 0;
  bool has_statistics = false;
  std::uint64_t statistics_message_count = 0;
  std::uint32_t statistics_chunk_count = 0;
  std::map<std::uint16_t, std::uint64_t> statistics_channel_counts;
  std::uint64_t file_size = 0;
  std::uint64_t valid_bytes = 0;      ///< offset after the last complete record
  std::string stopped;                ///< why the read ended early ("" if it reached the end)
  std::vector<std::string> problems;  ///< CRC mismatches and other inconsistencies
};

using McapMessageCallback =
    std::function<void(const McapChannelInfo& channel, const McapMessageView& message)>;

/// Called once per channel, when its Channel record is first read (schema null if unknown).
using McapChannelCallback =
    std::function<void(const McapChannelInfo& channel, const McapSchemaInfo* schema)>;

/// Reads `path`; calls `on_message` (if set) for each message, in file order, the messages of a
/// chunk only once the whole chunk is read and its CRC checks. Throws std::runtime_error if the
/// file cannot be opened or does not start with the MCAP magic.
McapScan scan_mcap(const std::string& path, const McapMessageCallback& on_message = {},
                   const McapChannelCallback& on_channel = {});

}  // namespace stride::log
