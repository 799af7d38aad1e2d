#include "log/mcap_reader.hpp"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "log/crc32.hpp"
#include "log/mcap_format.hpp"

namespace stride::log {
namespace {

using namespace mcap;  // NOLINT: opcodes

// Bounds-checked little-endian reads from one record's content.
struct Cursor {
  std::span<const std::uint8_t> b;
  std::size_t pos = 0;
  bool ok = true;

  bool need(std::size_t n) {
    if (!ok || n > b.size() - pos) ok = false;
    return ok;
  }
  template <typename T>
  T le() {
    T v{};
    if (need(sizeof(T))) {
      std::memcpy(&v, b.data() + pos, sizeof(T));
      pos += sizeof(T);
    }
    return v;
  }
  std::uint8_t u8() { return le<std::uint8_t>(); }
  std::uint16_t u16() { return le<std::uint16_t>(); }
  std::uint32_t u32() { return le<std::uint32_t>(); }
  std::uint64_t u64() { return le<std::uint64_t>(); }
  std::span<const std::uint8_t> bytes(std::size_t n) {
    if (!need(n)) return {};
    auto s = b.subspan(pos, n);
    pos += n;
    return s;
  }
  std::string string() {
    const std::uint32_t n = u32();
    auto s = bytes(n);
    return std::string(s.begin(), s.end());
  }
  std::vector<std::pair<std::string, std::string>> string_map() {
    const std::uint32_t n = u32();
    Cursor m{bytes(n)};
    std::vector<std::pair<std::string, std::string>> out;
    while (ok && m.ok && m.pos < m.b.size()) {
      std::string k = m.string();
      std::string v = m.string();
      if (m.ok) out.emplace_back(std::move(k), std::move(v));
    }
    ok = ok && m.ok;
    return out;
  }
  std::map<std::uint16_t, std::uint64_t> u16_u64_map() {
    const std::uint32_t n = u32();
    Cursor m{bytes(n)};
    std::map<std::uint16_t, std::uint64_t> out;
    while (ok && m.ok && m.pos < m.b.size()) {
      const std::uint16_t k = m.u16();
      const std::uint64_t v = m.u64();
      if (m.ok) out[k] = v;
    }
    ok = ok && m.ok;
    return out;
  }
};

class Scanner {
 public:
  Scanner(McapScan& scan, const McapMessageCallback& on_message,
          const McapChannelCallback& on_channel)
      : scan_(scan), on_message_(on_message), on_channel_(on_channel) {}

  // Handles one record, in the data section or inside a chunk.
  void record(std::uint8_t op, std::span<const std::uint8_t> body, bool in_chunk) {
    Cursor c{body};
    switch (op) {
      case kOpHeader:
        scan_.profile = c.string();
        scan_.library = c.string();
        break;
      case kOpSchema: {
        McapSchemaInfo s;
        s.id = c.u16();
        s.name = c.string();
        s.encoding = c.string();
        const std::uint32_t n = c.u32();
        auto d = c.bytes(n);
        s.data.assign(d.begin(), d.end());
        if (c.ok && s.id != 0) {
          auto it = scan_.schemas.find(s.id);
          if (it != scan_.schemas.end() && it->second.data != s.data) {
            problem("schema " + std::to_string(s.id) + " redefined differently");
          }
          scan_.schemas[s.id] = std::move(s);
        }
        break;
      }
      case kOpChannel: {
        McapChannelInfo ch;
        ch.id = c.u16();
        ch.schema_id = c.u16();
        ch.topic = c.string();
        ch.message_encoding = c.string();
        ch.metadata = c.string_map();
        if (!c.ok) break;
        const bool is_new = scan_.channels.count(ch.id) == 0;
        const McapChannelInfo& stored = scan_.channels[ch.id] = std::move(ch);
        if (is_new && on_channel_) {
          auto sc = scan_.schemas.find(stored.schema_id);
          on_channel_(stored, sc != scan_.schemas.end() ? &sc->second : nullptr);
        }
        break;
      }
      case kOpMessage: {
        McapMessageView m;
        m.channel_id = c.u16();
        m.sequence = c.u32();
        m.log_time_ns = c.u64();
        m.publish_time_ns = c.u64();
        if (!c.ok) break;
        m.data = body.subspan(c.pos);
        auto it = scan_.channels.find(m.channel_id);
        if (it == scan_.channels.end()) {
          problem("message on unknown channel " + std::to_string(m.channel_id));
          break;
        }
        if (scan_.message_count == 0) scan_.start_time_ns = scan_.end_time_ns = m.log_time_ns;
        scan_.start_time_ns = std::min(scan_.start_time_ns, m.log_time_ns);
        scan_.end_time_ns = std::max(scan_.end_time_ns, m.log_time_ns);
        ++scan_.message_count;
        ++scan_.message_counts[m.channel_id];
        if (on_message_) on_message_(it->second, m);
        break;
      }
      case kOpChunk:
        if (in_chunk) {
          problem("chunk inside a chunk");
        } else {
          chunk(c);
        }
        break;
      case kOpMessageIndex:
        ++scan_.message_index_count;
        break;
      case kOpChunkIndex:
        ++scan_.summary_chunk_indexes;
        break;
      case kOpStatistics:
        scan_.has_statistics = true;
        scan_.statistics_message_count = c.u64();
        c.u16();  // schema count
        c.u32();  // channel count
        c.u32();  // attachments
        c.u32();  // metadata
        scan_.statistics_chunk_count = c.u32();
        c.u64();
        c.u64();
        scan_.statistics_channel_counts = c.u16_u64_map();
        break;
      default:  // attachments, metadata, indexes of those, summary offsets: nothing to collect
        break;
    }
    if (!c.ok) problem("record with opcode " + std::to_string(op) + " is too short");
  }

  void problem(std::string what) { scan_.problems.push_back(std::move(what)); }

 private:
  void chunk(Cursor& c) {
    c.u64();  // start time
    c.u64();  // end time
    const std::uint64_t uncompressed_size = c.u64();
    const std::uint32_t crc = c.u32();
    const std::string compression = c.string();
    std::uint64_t n = c.u64();
    std::span<const std::uint8_t> records = c.bytes(n);
    if (!c.ok) return;
    if (compression == "zstd") {
      // A corrupt size must not make us allocate gigabytes: the chunk's field must match the
      // content size in the zstd frame header.
      const unsigned long long frame_size = ZSTD_getFrameContentSize(records.data(), n);
      if (frame_size == ZSTD_CONTENTSIZE_ERROR) {
        problem("chunk marked zstd is not a zstd frame: skipped");
        return;
      }
      if (uncompressed_size > (std::uint64_t{1} << 32) ||
          (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size)) {
        problem("zstd chunk claims " + std::to_string(uncompressed_size) + " bytes: skipped");
        return;
      }
      if (!dctx_) dctx_ = {ZSTD_createDCtx(), &ZSTD_freeDCtx};
      unpacked_.resize(uncompressed_size);
      const std::size_t got = ZSTD_decompressDCtx(dctx_.get(), unpacked_.data(), unpacked_.size(),
                                                  records.data(), records.size());
      if (ZSTD_isError(got) || got != uncompressed_size) {
        problem(std::string("zstd chunk does not decompress to its size") +
                (ZSTD_isError(got) ? std::string(": ") + ZSTD_getErrorName(got) : "") +
                ": skipped");
        return;
      }
      scan_.compressions.insert("zstd");
      scan_.stored_chunk_bytes += n;
      records = unpacked_;
      n = uncompressed_size;
    } else if (!compression.empty()) {
      problem("chunk compressed with '" + compression + "' (not supported): skipped");
      return;
    } else {
      scan_.stored_chunk_bytes += n;
    }
    if (n != uncompressed_size) problem("chunk size fields disagree");
    if (crc != 0 && crc32_update(0, records.data(), records.size()) != crc) {
      problem("chunk CRC mismatch: skipped");
      return;
    }
    ++scan_.chunk_count;
    scan_.chunk_bytes += n;
    Cursor r{records};
    while (r.pos < records.size()) {
      const std::uint8_t op = r.u8();
      const std::uint64_t len = r.u64();
      auto body = r.bytes(len);
      if (!r.ok) {
        problem("chunk ends inside a record");
        return;
      }
      record(op, body, true);
    }
  }

  std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> dctx_{nullptr, nullptr};
  std::vector<std::uint8_t> unpacked_;  // the current chunk's records, decompressed
  McapScan& scan_;
  const McapMessageCallback& on_message_;
  const McapChannelCallback& on_channel_;
};

}  // namespace

McapScan scan_mcap(const std::string& path, const McapMessageCallback& on_message,
                   const McapChannelCallback& on_channel) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  McapScan scan;
  std::fseek(f.get(), 0, SEEK_END);
  scan.file_size = static_cast<std::uint64_t>(std::ftell(f.get()));
  std::fseek(f.get(), 0, SEEK_SET);

  std::uint8_t magic[8];
  if (std::fread(magic, 1, 8, f.get()) != 8 || std::memcmp(magic, kMagic.data(), 8) != 0) {
    throw std::runtime_error(path + ": not an MCAP file (no MCAP magic at the start)");
  }
  Scanner scanner(scan, on_message, on_channel);
  std::uint64_t offset = 8;
  scan.valid_bytes = offset;
  std::uint32_t data_crc = crc32_update(0, magic, 8);
  std::uint32_t summary_crc = 0;
  std::uint64_t summary_start = 0;
  std::vector<std::uint8_t> body;
  while (true) {
    std::uint8_t head[9];
    const std::size_t got = std::fread(head, 1, 9, f.get());
    if (got == 0) {
      scan.stopped = "file ends after " + std::to_string(offset) + " bytes without a footer";
      break;
    }
    if (got < 9) {
      scan.stopped = "truncated record header at byte " + std::to_string(offset);
      break;
    }
    const std::uint8_t op = head[0];
    std::uint64_t len = 0;
    std::memcpy(&len, head + 1, 8);
    if (len > scan.file_size - std::min(scan.file_size, offset + 9)) {
      scan.stopped =
          "truncated record (opcode " + std::to_string(op) + ") at byte " + std::to_string(offset);
      break;
    }
    body.resize(len);
    if (std::fread(body.data(), 1, len, f.get()) != len) {
      scan.stopped = "read error at byte " + std::to_string(offset);
      break;
    }
    if (op == kOpDataEnd) {
      Cursor c{body};
      const std::uint32_t crc = c.u32();
      if (crc != 0 && crc != data_crc) scanner.problem("data section CRC mismatch");
      scan.data_end = true;
      summary_start = offset + 9 + len;
    } else if (scan.data_end && op != kOpFooter) {
      summary_crc = crc32_update(summary_crc, head, 9);
      summary_crc = crc32_update(summary_crc, body.data(), len);
    }
    if (!scan.data_end) {
      data_crc = crc32_update(data_crc, head, 9);
      data_crc = crc32_update(data_crc, body.data(), len);
    }
    offset += 9 + len;
    if (op == kOpFooter) {
      Cursor c{body};
      const std::uint64_t footer_summary_start = c.u64();
      c.u64();
      const std::uint32_t crc = c.u32();
      summary_crc = crc32_update(summary_crc, head, 9);
      summary_crc = crc32_update(summary_crc, body.data(), std::min<std::size_t>(len, 16));
      if (crc != 0 && crc != summary_crc) scanner.problem("summary CRC mismatch");
      if (footer_summary_start != 0 && footer_summary_start != summary_start) {
        scanner.problem("footer's summary_start does not point after Data End");
      }
      std::uint8_t tail[8];
      if (std::fread(tail, 1, 8, f.get()) == 8 && std::memcmp(tail, kMagic.data(), 8) == 0) {
        scan.complete = true;
        offset += 8;
      } else {
        scan.stopped = "no magic after the footer";
      }
      scan.valid_bytes = offset;
      break;
    }
    scanner.record(op, body, false);
    scan.valid_bytes = offset;
  }
  return scan;
}

}  // namespace stride::log
