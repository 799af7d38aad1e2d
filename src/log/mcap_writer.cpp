#include "log/mcap_writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "log/crc32.hpp"
#include "log/mcap_format.hpp"

namespace stride::log {

using namespace mcap;  // NOLINT: opcodes and byte appenders of the format

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)) {
  chunk_.reserve(options_.chunk_bytes + 4096);
  if (options_.compression == McapCompression::kZstd) {
    zstd_ = {ZSTD_createCCtx(), &ZSTD_freeCCtx};
    if (!zstd_ ||
        ZSTD_isError(
            ZSTD_CCtx_setParameter(zstd_.get(), ZSTD_c_compressionLevel, options_.zstd_level)) ||
        ZSTD_isError(ZSTD_CCtx_setParameter(zstd_.get(), ZSTD_c_checksumFlag, 0))) {
      throw std::runtime_error(path + ": cannot set up zstd (level " +
                               std::to_string(options_.zstd_level) + ")");
    }
    // Sizes the output buffer and zstd's workspace for the largest chunk now, not mid-run; the
    // dummy is random-looking bytes so zstd cannot take a shortcut on it.
    chunk_.resize(options_.chunk_bytes + 4096);
    std::uint32_t x = 2463534242u;
    for (std::uint8_t& b : chunk_) {
      x ^= x << 13;
      x ^= x >> 17;
      x ^= x << 5;
      b = static_cast<std::uint8_t>(x);
    }
    compress_chunk();
    chunk_.clear();
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  }
  // Larger than a chunk is pointless: every chunk is flushed as soon as it is complete.
  constexpr std::size_t kFileBufferBytes = 1 << 16;
  file_buffer_ = std::make_unique<char[]>(kFileBufferBytes);
  std::setvbuf(file_, file_buffer_.get(), _IOFBF, kFileBufferBytes);
  chunk_indexes_.reserve(1024);
  index_offsets_.reserve(8192);

  write_file(kMagic.data(), kMagic.size());
  std::vector<std::uint8_t> header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  write_record_to_file(kOpHeader, header);
  std::fflush(file_);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
  if (file_ != nullptr) std::fclose(file_);
}

std::vector<std::uint8_t> McapWriter::schema_body(const Schema& s) {
  std::vector<std::uint8_t> b;
  put_u16(b, s.id);
  put_string(b, s.name);
  put_string(b, s.encoding);
  put_u32(b, static_cast<std::uint32_t>(s.data.size()));
  b.insert(b.end(), s.data.begin(), s.data.end());
  return b;
}

std::vector<std::uint8_t> McapWriter::channel_body(const Channel& c) {
  std::vector<std::uint8_t> b;
  put_u16(b, c.id);
  put_u16(b, c.schema_id);
  put_string(b, c.topic);
  put_string(b, c.message_encoding);
  std::vector<std::uint8_t> map;
  for (const auto& [k, v] : c.metadata) {
    put_string(map, k);
    put_string(map, v);
  }
  put_u32(b, static_cast<std::uint32_t>(map.size()));
  b.insert(b.end(), map.begin(), map.end());
  return b;
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name),
           std::string(encoding), std::string(data)};
  put_record(chunk_, kOpSchema, schema_body(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      std::vector<std::pair<std::string, std::string>> metadata) {
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument(path_ + ": channel " + std::string(topic) + ": unknown schema id");
  }
  Channel c;
  c.id = static_cast<std::uint16_t>(channels_.size() + 1);
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = std::move(metadata);
  c.index.reserve(4096);
  put_record(chunk_, kOpChannel, channel_body(c));
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::span<const std::uint8_t> data) {
  if (closed_ || channel_id == 0 || channel_id > channels_.size()) return;
  Channel& c = channels_[channel_id - 1];
  if (!chunk_has_messages_) {
    chunk_start_ns_ = log_time_ns;
    chunk_end_ns_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) {
    first_time_ns_ = log_time_ns;
    last_time_ns_ = log_time_ns;
  }
  first_time_ns_ = std::min(first_time_ns_, log_time_ns);
  last_time_ns_ = std::max(last_time_ns_, log_time_ns);

  const std::uint64_t offset = chunk_.size();
  put_u64(c.index, log_time_ns);
  put_u64(c.index, offset);
  put_u8(chunk_, kOpMessage);
  put_u64(chunk_, 2 + 4 + 8 + 8 + data.size());
  put_u16(chunk_, channel_id);
  put_u32(chunk_, sequence);
  put_u64(chunk_, log_time_ns);
  put_u64(chunk_, publish_time_ns);
  chunk_.insert(chunk_.end(), data.begin(), data.end());
  ++c.message_count;
  ++message_count_;

  const auto span_ns = static_cast<double>(chunk_end_ns_ - chunk_start_ns_);
  if (chunk_.size() >= options_.chunk_bytes || span_ns >= options_.chunk_max_s * 1e9) {
    close_chunk();
  }
}

std::size_t McapWriter::compress_chunk() {
  const std::size_t bound = ZSTD_compressBound(chunk_.size());
  if (compressed_.size() < bound) compressed_.resize(bound);  // only for an oversized message
  const std::size_t n = ZSTD_compress2(zstd_.get(), compressed_.data(), compressed_.size(),
                                       chunk_.data(), chunk_.size());
  if (ZSTD_isError(n)) {
    throw std::runtime_error(path_ + ": zstd compression failed: " + ZSTD_getErrorName(n));
  }
  return n;
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  const std::uint64_t chunk_offset = file_offset_;
  const std::uint32_t crc = crc32_update(0, chunk_.data(), chunk_.size());
  const std::uint64_t start = chunk_has_messages_ ? chunk_start_ns_ : 0;
  const std::uint64_t end = chunk_has_messages_ ? chunk_end_ns_ : 0;
  const bool zstd = options_.compression == McapCompression::kZstd;
  const std::string_view compression = zstd ? "zstd" : "";
  const std::uint64_t records = chunk_.size();
  const std::uint64_t stored = zstd ? compress_chunk() : records;
  const std::uint8_t* stored_data = zstd ? compressed_.data() : chunk_.data();
  // Opcode, length and the fixed fields before `records`.
  std::uint8_t head[1 + 8 + 8 + 8 + 8 + 4 + 4 + 4 + 8];
  std::size_t n = 0;
  auto put = [&](const void* p, std::size_t k) {
    std::memcpy(head + n, p, k);
    n += k;
  };
  const std::uint8_t op = kOpChunk;
  const auto compression_len = static_cast<std::uint32_t>(compression.size());
  const std::uint64_t body = 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + stored;
  put(&op, 1);
  put(&body, 8);
  put(&start, 8);
  put(&end, 8);
  put(&records, 8);
  put(&crc, 4);
  put(&compression_len, 4);
  put(compression.data(), compression.size());
  put(&stored, 8);
  write_file(head, n);
  write_file(stored_data, stored);
  const std::uint64_t chunk_length = file_offset_ - chunk_offset;
  records_bytes_ += records;
  stored_records_bytes_ += stored;

  ChunkIndex ci{start, end, chunk_offset, chunk_length, 0, records, stored, index_offsets_.size(),
                0};
  const std::uint64_t index_start = file_offset_;
  for (Channel& c : channels_) {
    if (c.index.empty()) continue;
    index_offsets_.emplace_back(c.id, file_offset_);
    ++ci.index_offset_count;
    std::uint8_t ih[1 + 8 + 2 + 4];
    const std::uint8_t iop = kOpMessageIndex;
    const std::uint64_t ibody = 2 + 4 + c.index.size();
    const auto ilen = static_cast<std::uint32_t>(c.index.size());
    ih[0] = iop;
    std::memcpy(ih + 1, &ibody, 8);
    std::memcpy(ih + 9, &c.id, 2);
    std::memcpy(ih + 11, &ilen, 4);
    write_file(ih, sizeof(ih));
    write_file(c.index.data(), c.index.size());
    c.index.clear();
  }
  ci.index_length = file_offset_ - index_start;
  chunk_indexes_.push_back(ci);
  chunk_.clear();
  chunk_has_messages_ = false;
  std::fflush(file_);
}

void McapWriter::flush() {
  if (closed_) return;
  close_chunk();
  std::fflush(file_);
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  close_chunk();

  // 0 = "not available" (spec): every chunk already carries the CRC of its records, and a second
  // pass over all data would double the checksum cost per cycle. The summary keeps its CRC.
  std::vector<std::uint8_t> data_end;
  put_u32(data_end, 0);
  write_record_to_file(kOpDataEnd, data_end);

  const std::uint64_t summary_start = file_offset_;
  summary_crc_on_ = true;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, auto&& write_all) {
    const std::uint64_t start = file_offset_;
    write_all();
    if (file_offset_ > start) groups.push_back({opcode, start, file_offset_ - start});
  };
  group(kOpSchema, [&] {
    for (const Schema& s : schemas_) write_record_to_file(kOpSchema, schema_body(s));
  });
  group(kOpChannel, [&] {
    for (const Channel& c : channels_) write_record_to_file(kOpChannel, channel_body(c));
  });
  group(kOpChunkIndex, [&] {
    for (const ChunkIndex& ci : chunk_indexes_) {
      std::vector<std::uint8_t> b;
      put_u64(b, ci.start_ns);
      put_u64(b, ci.end_ns);
      put_u64(b, ci.chunk_offset);
      put_u64(b, ci.chunk_length);
      put_u32(b, static_cast<std::uint32_t>(ci.index_offset_count * 10));
      for (std::size_t i = 0; i < ci.index_offset_count; ++i) {
        put_u16(b, index_offsets_[ci.first_index_offset + i].first);
        put_u64(b, index_offsets_[ci.first_index_offset + i].second);
      }
      put_u64(b, ci.index_length);
      put_string(b, options_.compression == McapCompression::kZstd ? "zstd" : "");
      put_u64(b, ci.stored_size);
      put_u64(b, ci.records_size);
      write_record_to_file(kOpChunkIndex, b);
    }
  });
  group(kOpStatistics, [&] {
    std::vector<std::uint8_t> b;
    put_u64(b, message_count_);
    put_u16(b, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(b, static_cast<std::uint32_t>(channels_.size()));
    put_u32(b, 0);  // attachments
    put_u32(b, 0);  // metadata
    put_u32(b, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(b, message_count_ > 0 ? first_time_ns_ : 0);
    put_u64(b, message_count_ > 0 ? last_time_ns_ : 0);
    put_u32(b, static_cast<std::uint32_t>(channels_.size() * 10));
    for (const Channel& c : channels_) {
      put_u16(b, c.id);
      put_u64(b, c.message_count);
    }
    write_record_to_file(kOpStatistics, b);
  });

  const std::uint64_t summary_offset_start = file_offset_;
  for (const Group& g : groups) {
    std::vector<std::uint8_t> b;
    put_u8(b, g.opcode);
    put_u64(b, g.start);
    put_u64(b, g.length);
    write_record_to_file(kOpSummaryOffset, b);
  }
  // The footer's CRC covers the summary up to and including its own summary_offset_start field.
  std::uint8_t footer[1 + 8 + 8 + 8 + 4];
  const std::uint8_t fop = kOpFooter;
  const std::uint64_t flen = 8 + 8 + 4;
  footer[0] = fop;
  std::memcpy(footer + 1, &flen, 8);
  std::memcpy(footer + 9, &summary_start, 8);
  std::memcpy(footer + 17, &summary_offset_start, 8);
  const std::uint32_t crc = crc32_update(summary_crc_, footer, 25);
  std::memcpy(footer + 25, &crc, 4);
  summary_crc_on_ = false;
  write_file(footer, sizeof(footer));
  write_file(kMagic.data(), kMagic.size());

  const bool failed = std::ferror(file_) != 0;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (failed || rc != 0) throw std::runtime_error(path_ + ": write error (disk full?)");
}

void McapWriter::write_file(const void* data, std::size_t size) {
  std::fwrite(data, 1, size, file_);
  if (summary_crc_on_) summary_crc_ = crc32_update(summary_crc_, data, size);
  file_offset_ += size;
}

void McapWriter::write_record_to_file(std::uint8_t opcode, const std::vector<std::uint8_t>& body) {
  std::uint8_t head[9];
  head[0] = opcode;
  const std::uint64_t len = body.size();
  std::memcpy(head + 1, &len, 8);
  write_file(head, sizeof(head));
  write_file(body.data(), body.size());
}

}  // namespace stride::log
