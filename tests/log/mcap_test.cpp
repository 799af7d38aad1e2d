// MCAP writer and reader: CRC-32, record structure (magic, summary offsets, footer), read-back of
// every message, files cut at any point (a killed writer), and McapLog's topics.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "log/crc32.hpp"
#include "log/mcap_format.hpp"
#include "log/mcap_log.hpp"
#include "log/mcap_reader.hpp"
#include "log/mcap_writer.hpp"
#include "msg/ros_messages.hpp"

namespace stride::log {
namespace {

namespace fs = std::filesystem;
using namespace stride::msg;  // the messages McapLog writes

// A scratch folder per test process, removed when the process exits.
struct ScratchDir {
  fs::path dir = fs::temp_directory_path() / ("stride_log_test_" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(dir); }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

fs::path temp_path(const std::string& name) {
  static ScratchDir scratch;
  return scratch.dir / name;
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::vector<std::uint8_t>& b, std::size_t n) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

template <typename T>
T le(const std::vector<std::uint8_t>& b, std::size_t at) {
  T v{};
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

TEST(Crc32, KnownValuesAndIncremental) {
  const char* check = "123456789";  // the CRC catalogue's check input for CRC-32/ISO-HDLC
  EXPECT_EQ(crc32_update(0, check, 9), 0xCBF43926u);
  EXPECT_EQ(crc32_update(0, "", 0), 0u);
  std::vector<std::uint8_t> data(1000);
  std::mt19937 rng(3);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  // Bitwise reference (no tables) against the sliced implementation, all split points of a prefix.
  std::uint32_t ref = 0xFFFFFFFFu;
  for (std::uint8_t b : data) {
    ref ^= b;
    for (int k = 0; k < 8; ++k) ref = (ref & 1u) != 0 ? 0xEDB88320u ^ (ref >> 1) : ref >> 1;
  }
  ref = ~ref;
  EXPECT_EQ(crc32_update(0, data.data(), data.size()), ref);
  for (std::size_t split : {1u, 7u, 8u, 9u, 500u, 999u}) {
    EXPECT_EQ(
        crc32_update(crc32_update(0, data.data(), split), data.data() + split, data.size() - split),
        ref)
        << split;
  }
}

// Writes `n` messages on two channels, small chunks so there are several.
void write_test_file(const fs::path& p, int n, McapWriter** keep_open = nullptr,
                     McapCompression compression = McapCompression::kZstd) {
  McapWriterOptions o;
  o.chunk_bytes = 1000;
  o.compression = compression;
  auto* w = new McapWriter(p.string(), o);
  const auto s = w->add_schema("test_msgs/msg/A", "ros2msg", "int32 a\n");
  const auto a = w->add_channel(s, "/a", "cdr", {{"k", "v"}});
  const auto b = w->add_channel(s, "/b", "cdr");
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint8_t> data(20 + i % 7, static_cast<std::uint8_t>(i));
    w->write(i % 3 == 0 ? b : a, static_cast<std::uint32_t>(i), 1000000ull * i, 1000000ull * i,
             data);
  }
  if (keep_open != nullptr) {
    w->flush();
    *keep_open = w;
  } else {
    delete w;
  }
}

TEST(Mcap, WritesAFileTheReaderReadsBackCompletely) {
  const fs::path p = temp_path("complete.mcap");
  write_test_file(p, 200);
  std::vector<std::uint64_t> times;
  std::vector<int> first_bytes;
  const McapScan s =
      scan_mcap(p.string(), [&](const McapChannelInfo& ch, const McapMessageView& m) {
        times.push_back(m.log_time_ns);
        first_bytes.push_back(m.data[0]);
        EXPECT_EQ(ch.topic, (m.sequence % 3 == 0) ? "/b" : "/a");
        EXPECT_EQ(m.data.size(), 20u + m.sequence % 7);
      });
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.data_end);
  EXPECT_TRUE(s.problems.empty()) << s.problems.front();
  EXPECT_EQ(s.stopped, "");
  EXPECT_EQ(s.profile, "ros2");
  EXPECT_EQ(s.message_count, 200u);
  ASSERT_EQ(times.size(), 200u);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(times[i], 1000000ull * i);
    EXPECT_EQ(first_bytes[i], i);
  }
  EXPECT_GT(s.chunk_count, 3u);
  EXPECT_EQ(s.summary_chunk_indexes, s.chunk_count);
  ASSERT_TRUE(s.has_statistics);
  EXPECT_EQ(s.statistics_message_count, 200u);
  EXPECT_EQ(s.statistics_chunk_count, s.chunk_count);
  EXPECT_EQ(s.statistics_channel_counts.at(2), 67u);  // i % 3 == 0 for i < 200
  EXPECT_EQ(s.statistics_channel_counts.at(1), 133u);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channels.at(1).metadata.at(0).second, "v");
  EXPECT_EQ(s.schemas.at(1).data, "int32 a\n");
  EXPECT_EQ(s.valid_bytes, s.file_size);
}

TEST(Mcap, FooterAndSummaryOffsetsPointAtTheirRecords) {
  const fs::path p = temp_path("layout.mcap");
  write_test_file(p, 50);
  const auto b = read_bytes(p);
  ASSERT_GT(b.size(), 64u);
  EXPECT_EQ(std::memcmp(b.data(), mcap::kMagic.data(), 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, mcap::kMagic.data(), 8), 0);
  EXPECT_EQ(b[8], mcap::kOpHeader);
  const std::size_t footer = b.size() - 8 - 29;
  ASSERT_EQ(b[footer], mcap::kOpFooter);
  EXPECT_EQ(le<std::uint64_t>(b, footer + 1), 20u);
  const auto summary_start = le<std::uint64_t>(b, footer + 9);
  const auto summary_offset_start = le<std::uint64_t>(b, footer + 17);
  EXPECT_EQ(b[summary_start], mcap::kOpSchema);
  // The record before the summary is Data End.
  EXPECT_EQ(b[summary_start - 13], mcap::kOpDataEnd);
  EXPECT_EQ(le<std::uint32_t>(b, summary_start - 4), 0u);  // data CRC "not available"
  EXPECT_EQ(le<std::uint32_t>(b, footer + 25),
            crc32_update(0, b.data() + summary_start, footer + 25 - summary_start));
  // Each Summary Offset names a group whose first record has that opcode.
  std::set<int> groups;
  for (std::size_t at = summary_offset_start; at < footer;) {
    ASSERT_EQ(b[at], mcap::kOpSummaryOffset);
    const std::uint8_t op = b[at + 9];
    const auto start = le<std::uint64_t>(b, at + 10);
    const auto length = le<std::uint64_t>(b, at + 18);
    EXPECT_EQ(b[start], op);
    EXPECT_LE(start + length, summary_offset_start);
    groups.insert(op);
    at += 9 + le<std::uint64_t>(b, at + 1);
  }
  EXPECT_EQ(groups, (std::set<int>{mcap::kOpSchema, mcap::kOpChannel, mcap::kOpChunkIndex,
                                   mcap::kOpStatistics}));
}

TEST(Mcap, ChunkIndexesLeadToMessageIndexesAndMessages) {
  const fs::path p = temp_path("index.mcap");
  write_test_file(p, 120, nullptr, McapCompression::kNone);  // offsets into the stored records
  const auto b = read_bytes(p);
  const std::size_t footer = b.size() - 8 - 29;
  const auto summary_offset_start = le<std::uint64_t>(b, footer + 17);
  std::size_t checked = 0;
  for (std::size_t at = summary_offset_start; at < footer; at += 9 + le<std::uint64_t>(b, at + 1)) {
    if (b[at + 9] != mcap::kOpChunkIndex) continue;
    for (std::size_t ci = le<std::uint64_t>(b, at + 10), end = ci + le<std::uint64_t>(b, at + 18);
         ci < end; ci += 9 + le<std::uint64_t>(b, ci + 1)) {
      ASSERT_EQ(b[ci], mcap::kOpChunkIndex);
      const auto chunk_start = le<std::uint64_t>(b, ci + 9 + 16);
      ASSERT_EQ(b[chunk_start], mcap::kOpChunk);
      // Chunk records begin after opcode+len (9), 3 u64, crc, empty compression, records length.
      const std::size_t records = chunk_start + 9 + 24 + 4 + 4 + 8;
      const auto map_len = le<std::uint32_t>(b, ci + 9 + 32);
      for (std::size_t e = 0; e < map_len; e += 10) {
        const auto channel = le<std::uint16_t>(b, ci + 9 + 36 + e);
        const auto mi = le<std::uint64_t>(b, ci + 9 + 36 + e + 2);
        ASSERT_EQ(b[mi], mcap::kOpMessageIndex);
        EXPECT_EQ(le<std::uint16_t>(b, mi + 9), channel);
        const auto n = le<std::uint32_t>(b, mi + 11);
        for (std::size_t k = 0; k < n; k += 16) {
          const auto time = le<std::uint64_t>(b, mi + 15 + k);
          const auto off = le<std::uint64_t>(b, mi + 15 + k + 8);
          ASSERT_EQ(b[records + off], mcap::kOpMessage);
          EXPECT_EQ(le<std::uint16_t>(b, records + off + 9), channel);
          EXPECT_EQ(le<std::uint64_t>(b, records + off + 15), time);
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 120u);
}

TEST(Mcap, ZstdAndUncompressedFilesHoldTheSameMessages) {
  const fs::path pz = temp_path("zstd.mcap");
  const fs::path pn = temp_path("none.mcap");
  write_test_file(pz, 300, nullptr, McapCompression::kZstd);
  write_test_file(pn, 300, nullptr, McapCompression::kNone);
  auto read_all = [](const fs::path& p, McapScan* scan) {
    std::vector<std::vector<std::uint8_t>> out;
    *scan = scan_mcap(p.string(), [&](const McapChannelInfo&, const McapMessageView& m) {
      out.emplace_back(m.data.begin(), m.data.end());
    });
    return out;
  };
  McapScan z, n;
  const auto mz = read_all(pz, &z);
  const auto mn = read_all(pn, &n);
  EXPECT_TRUE(z.complete);
  EXPECT_TRUE(z.problems.empty()) << z.problems.front();
  EXPECT_EQ(z.compressions, (std::set<std::string>{"zstd"}));
  EXPECT_TRUE(n.compressions.empty());
  EXPECT_EQ(mz.size(), 300u);
  EXPECT_EQ(mz, mn);
  EXPECT_EQ(z.chunk_bytes, n.chunk_bytes);
  EXPECT_EQ(n.stored_chunk_bytes, n.chunk_bytes);
  EXPECT_LT(z.stored_chunk_bytes, z.chunk_bytes / 2);  // runs of equal bytes compress well
  EXPECT_LT(fs::file_size(pz), fs::file_size(pn));
  // The chunk indexes in the summary name the compression and both sizes.
  const auto b = read_bytes(pz);
  const std::size_t footer = b.size() - 8 - 29;
  const auto summary_offset_start = le<std::uint64_t>(b, footer + 17);
  int indexes = 0;
  for (std::size_t at = summary_offset_start; at < footer; at += 9 + le<std::uint64_t>(b, at + 1)) {
    if (b[at + 9] != mcap::kOpChunkIndex) continue;
    for (std::size_t ci = le<std::uint64_t>(b, at + 10), end = ci + le<std::uint64_t>(b, at + 18);
         ci < end; ci += 9 + le<std::uint64_t>(b, ci + 1), ++indexes) {
      const auto chunk = le<std::uint64_t>(b, ci + 9 + 16);
      std::size_t f = ci + 9 + 32;
      f += 4 + le<std::uint32_t>(b, f) + 8;  // message index offsets, message index length
      ASSERT_EQ(le<std::uint32_t>(b, f), 4u);
      EXPECT_EQ(std::string(b.begin() + f + 4, b.begin() + f + 8), "zstd");
      const auto compressed = le<std::uint64_t>(b, f + 8);
      const auto uncompressed = le<std::uint64_t>(b, f + 16);
      // Chunk: op, len, start, end, uncompressed size, crc, "zstd", records length.
      EXPECT_EQ(le<std::uint64_t>(b, chunk + 9 + 16), uncompressed);
      EXPECT_EQ(le<std::uint64_t>(b, chunk + 9 + 24 + 4 + 8), compressed);
    }
  }
  EXPECT_EQ(indexes, static_cast<int>(z.chunk_count));
}

TEST(Mcap, ACutFileReadsUpToItsLastCompleteChunk) {
  for (const auto compression : {McapCompression::kZstd, McapCompression::kNone}) {
    const fs::path p = temp_path("full.mcap");
    write_test_file(p, 150, nullptr, compression);
    const auto b = read_bytes(p);
    const McapScan full = scan_mcap(p.string());
    const fs::path cut = temp_path("cut.mcap");
    std::uint64_t previous = 0;
    for (std::size_t n = 8; n < b.size(); n += 37) {
      write_bytes(cut, b, n);
      McapScan s;
      ASSERT_NO_THROW(s = scan_mcap(cut.string())) << n;
      EXPECT_FALSE(s.complete);
      EXPECT_NE(s.stopped, "");
      EXPECT_TRUE(s.problems.empty()) << n << ": " << s.problems.front();
      EXPECT_LE(s.valid_bytes, n);
      EXPECT_GE(s.message_count, previous);  // more file, never fewer messages
      previous = s.message_count;
    }
    EXPECT_EQ(previous, full.message_count);
    EXPECT_GT(full.chunk_count, 3u);
    write_bytes(cut, b, 5);
    EXPECT_THROW(scan_mcap(cut.string()), std::runtime_error);
  }
}

TEST(Mcap, AnUnclosedWriterLeavesItsFlushedChunksReadable) {
  const fs::path p = temp_path("open.mcap");
  McapWriter* w = nullptr;
  write_test_file(p, 100, &w);
  const McapScan s = scan_mcap(p.string());
  EXPECT_FALSE(s.complete);
  EXPECT_TRUE(s.problems.empty());
  EXPECT_EQ(s.chunk_count, w->chunk_count());
  EXPECT_EQ(s.message_count, 100u);  // flush() wrote the open chunk too
  delete w;
  EXPECT_TRUE(scan_mcap(p.string()).complete);
}

TEST(Mcap, CorruptedChunkIsReportedNotDecoded) {
  for (const auto compression : {McapCompression::kZstd, McapCompression::kNone}) {
    const fs::path p = temp_path("corrupt.mcap");
    write_test_file(p, 60, nullptr, compression);
    const McapScan good = scan_mcap(p.string());
    auto b = read_bytes(p);
    b[200] ^= 0xFF;  // inside the first chunk's (compressed or not) records
    const fs::path q = temp_path("corrupt2.mcap");
    write_bytes(q, b, b.size());
    const McapScan s = scan_mcap(q.string());
    EXPECT_FALSE(s.problems.empty());
    EXPECT_LT(s.chunk_count, good.chunk_count);  // the broken chunk was skipped
  }
}

TEST(McapLog, WritesEveryTopicEachCycle) {
  const fs::path p = temp_path("cycles.mcap");
  constexpr int kCycles = 300;
  {
    McapWriterOptions o;
    o.chunk_bytes = 20000;
    McapLog log(p.string(), o);
    const std::array<std::string_view, 2> controller_names = {"hlip_p_m", "ik_ok"};
    const std::array<std::string_view, 1> backend_names = {"terrain_right"};
    log.begin({controller_names, backend_names});
    CycleRecord rec;
    rec.controller_count = 2;
    rec.backend_count = 1;
    for (int i = 0; i < kCycles; ++i) {
      rec.obs.time_s = 0.001 * i;
      rec.obs.joint_position_rad[1] = 0.01 * i;
      rec.state.steps = i / 100;
      rec.diag.push_force_N[0] = i;
      rec.has_diag = i >= 10;  // diagnostics from cycle 10 on
      rec.controller_telemetry[0] = 0.5 * i;
      log.write(rec);
    }
  }
  std::map<std::string, int> counts;
  int bad = 0;
  const McapScan s =
      scan_mcap(p.string(), [&](const McapChannelInfo& ch, const McapMessageView& m) {
        const int i = counts[ch.topic]++ + (ch.topic == "/stride/push_force" ? 10 : 0);
        if (ch.topic == "/stride/observation") {
          Observation o;
          HeaderData h;
          if (!decode_observation(m.data, o, &h) || o.joint_position_rad[1] != 0.01 * i ||
              m.log_time_ns != static_cast<std::uint64_t>(i) * 1000000u ||
              to_stamp(o.time_s).nanosec != h.stamp.nanosec) {
            ++bad;
          }
        } else if (ch.topic == "/stride/push_force") {
          WrenchData w;
          if (!decode_wrench_stamped(m.data, w) || w.force[0] != i) ++bad;
        } else if (ch.topic == "/stride/controller_telemetry") {
          std::array<double, 2> v{};
          if (!decode_telemetry(m.data, v) || v[0] != 0.5 * i) ++bad;
        }
      });
  EXPECT_TRUE(s.complete);
  EXPECT_TRUE(s.problems.empty());
  EXPECT_EQ(bad, 0);
  for (const TopicInfo& t : kTopics) {
    EXPECT_EQ(counts[std::string(t.name)], t.needs_diagnostics ? kCycles - 10 : kCycles) << t.name;
  }
  for (const auto& [id, ch] : s.channels) {
    const McapSchemaInfo& schema = s.schemas.at(ch.schema_id);
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(schema.encoding, "ros2msg");
    ASSERT_NE(find_message_type(schema.name), nullptr) << schema.name;
    if (ch.topic == "/stride/controller_telemetry") {
      EXPECT_EQ(schema.data,
                telemetry_schema(std::array<std::string_view, 2>{"hlip_p_m", "ik_ok"}));
    } else if (ch.topic == "/stride/backend_telemetry") {
      EXPECT_EQ(schema.data, telemetry_schema(std::array<std::string_view, 1>{"terrain_right"}));
    } else {
      EXPECT_EQ(find_message_type(schema.name)->schema, schema.data);
    }
    EXPECT_EQ(ch.metadata.at(0).first, "offered_qos_profiles");
  }
  EXPECT_EQ(s.schemas.size(), 10u);  // JointState shared by two topics
}

}  // namespace
}  // namespace stride::log
