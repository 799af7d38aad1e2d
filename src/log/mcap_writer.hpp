// A writer of MCAP files (https://mcap.dev/spec, format version 0), written from the public
// specification: magic, Header, Chunks of Schema/Channel/Message records (zstd-compressed or not)
// each followed by its Message Index records, Data End, then a summary section (Schema, Channel,
// Chunk Index, Statistics groups), Summary Offset records and the Footer, with the CRC-32 of every
// chunk and of the summary (the optional data-section CRC is left 0, "not available").
//
// Durability: each closed chunk (and its message indexes) is written and fflush'ed, so a process
// killed at any time leaves a file whose complete chunks a streaming reader can read. Chunks close
// when they reach chunk_bytes or span chunk_max_s of log time.
//
// Steady state (write()) does not allocate: the chunk buffer, the per-channel index buffers, the
// compressed-chunk buffer and the zstd context's workspace are sized up front (the constructor
// compresses one chunk_bytes-sized dummy so zstd sizes its workspace once); the chunk index list
// grows by doubling only. Compression runs when a chunk closes, not per message.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

struct ZSTD_CCtx_s;
using ZSTD_CCtx = ZSTD_CCtx_s;

namespace stride::log {

/// Chunk compression. MCAP's compression strings: "zstd" (a Zstandard frame) and "" (none).
enum class McapCompression { kNone, kZstd };

struct McapWriterOptions {
  std::string profile = "ros2";
  std::string library = "stride";
  std::size_t chunk_bytes = 262144;  ///< close a chunk once its records reach this size
  double chunk_max_s = 0.5;          ///< ... or once they span this much log time
  McapCompression compression = McapCompression::kZstd;
  int zstd_level = 1;  ///< -7 (fastest) .. 19 (smallest)
};

class McapWriter {
 public:
  /// Creates `path` and writes magic + Header; throws std::runtime_error naming the path.
  McapWriter(const std::string& path, McapWriterOptions options);
  /// Finishes the file (close()); errors are swallowed here, call close() to see them.
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema (written into the current chunk and the summary); returns its id (>= 1).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Registers a channel on `schema_id`; `metadata` is the channel's key/value map.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            std::vector<std::pair<std::string, std::string>> metadata = {});

  /// Appends one message; times in ns. May close (write + flush) the current chunk.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, std::span<const std::uint8_t> data);

  /// Writes the open chunk now (if any) and flushes the file.
  void flush();
  /// Writes the last chunk, Data End, summary, summary offsets, footer and magic; closes the
  /// file. Throws std::runtime_error on a write error. Idempotent.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t chunk_count() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }
  /// Bytes written to the file so far.
  std::uint64_t bytes_written() const { return file_offset_; }
  /// Sum of the chunks' records before / after compression (equal when uncompressed).
  std::uint64_t records_bytes() const { return records_bytes_; }
  std::uint64_t stored_records_bytes() const { return stored_records_bytes_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::vector<std::pair<std::string, std::string>> metadata;
    std::uint64_t message_count = 0;
    std::vector<std::uint8_t> index;  // this chunk's (log_time, offset) pairs, serialized
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, chunk_offset, chunk_length, index_length, records_size,
        stored_size;
    std::size_t first_index_offset, index_offset_count;  // into index_offsets_
  };

  void close_chunk();
  // Compresses `chunk_` into `compressed_`; returns the compressed size.
  std::size_t compress_chunk();
  void write_file(const void* data, std::size_t size);
  // Serializes one record (opcode + length + body) and writes it to the file.
  void write_record_to_file(std::uint8_t opcode, const std::vector<std::uint8_t>& body);
  static std::vector<std::uint8_t> schema_body(const Schema& s);
  static std::vector<std::uint8_t> channel_body(const Channel& c);

  std::string path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> file_buffer_;
  std::uint64_t file_offset_ = 0;
  bool summary_crc_on_ = false;
  std::uint32_t summary_crc_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::uint8_t> chunk_;       // records of the open chunk
  std::vector<std::uint8_t> compressed_;  // the closing chunk's compressed records
  std::unique_ptr<ZSTD_CCtx, std::size_t (*)(ZSTD_CCtx*)> zstd_{nullptr, nullptr};
  std::uint64_t records_bytes_ = 0, stored_records_bytes_ = 0;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets_;
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ns_ = 0, last_time_ns_ = 0;
  bool closed_ = false;
};

}  // namespace stride::log
