// CRC-32 as MCAP uses it (ISO-HDLC, as zlib: reflected polynomial 0xEDB88320, init and final XOR
// 0xFFFFFFFF), computed by zlib.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stride::log {

/// Continues a CRC: crc32_update(0, a) then crc32_update(that, b) equals the CRC of a + b.
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace stride::log
