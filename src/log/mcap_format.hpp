// Constants and little-endian byte appenders of the MCAP format (https://mcap.dev/spec), shared by
// the writer and the reader.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace stride::log::mcap {

/// 0x89 "MCAP" '0' "\r\n": major version 0.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

inline constexpr std::uint8_t kOpHeader = 0x01;
inline constexpr std::uint8_t kOpFooter = 0x02;
inline constexpr std::uint8_t kOpSchema = 0x03;
inline constexpr std::uint8_t kOpChannel = 0x04;
inline constexpr std::uint8_t kOpMessage = 0x05;
inline constexpr std::uint8_t kOpChunk = 0x06;
inline constexpr std::uint8_t kOpMessageIndex = 0x07;
inline constexpr std::uint8_t kOpChunkIndex = 0x08;
inline constexpr std::uint8_t kOpAttachment = 0x09;
inline constexpr std::uint8_t kOpAttachmentIndex = 0x0A;
inline constexpr std::uint8_t kOpStatistics = 0x0B;
inline constexpr std::uint8_t kOpMetadata = 0x0C;
inline constexpr std::uint8_t kOpMetadataIndex = 0x0D;
inline constexpr std::uint8_t kOpSummaryOffset = 0x0E;
inline constexpr std::uint8_t kOpDataEnd = 0x0F;

template <typename T>
inline void put_le(std::vector<std::uint8_t>& b, T v) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));  // little-endian host (see cdr.hpp)
  b.insert(b.end(), bytes, bytes + sizeof(T));
}
inline void put_u8(std::vector<std::uint8_t>& b, std::uint8_t v) { b.push_back(v); }
inline void put_u16(std::vector<std::uint8_t>& b, std::uint16_t v) { put_le(b, v); }
inline void put_u32(std::vector<std::uint8_t>& b, std::uint32_t v) { put_le(b, v); }
inline void put_u64(std::vector<std::uint8_t>& b, std::uint64_t v) { put_le(b, v); }
/// MCAP String: uint32 byte length + UTF-8 bytes (no NUL, unlike CDR).
inline void put_string(std::vector<std::uint8_t>& b, std::string_view s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b.insert(b.end(), s.begin(), s.end());
}
/// A whole record: opcode, uint64 content length, content.
inline void put_record(std::vector<std::uint8_t>& b, std::uint8_t opcode,
                       const std::vector<std::uint8_t>& body) {
  put_u8(b, opcode);
  put_u64(b, body.size());
  b.insert(b.end(), body.begin(), body.end());
}

}  // namespace stride::log::mcap
