#include "log/crc32.hpp"

#include <zlib.h>

#include <algorithm>
#include <limits>

namespace stride::log {

// zlib's crc32 is the same CRC (ISO-HDLC) and, with its braided loop, about 2.5x faster here than
// a table-per-byte-position loop of our own: it is computed over every byte of every chunk.
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size) {
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (size > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    c = ::crc32(c, p, n);
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

}  // namespace stride::log
