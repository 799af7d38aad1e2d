// Plain CDR (OMG XCDR version 1), little-endian, as ROS 2 (rmw_fastrtps, rosbag2) puts messages on
// the wire and into bags: a 4-byte encapsulation header 00 01 00 00, then the fields in order,
// each primitive aligned to its own size counted from the byte after the encapsulation header.
// Strings are a uint32 length (including the NUL), the bytes and a NUL; sequences a uint32 count
// and the elements; fixed arrays only the elements. Source: OMG DDS-XTypes 1.3 §7.4.1 (XCDR1).
//
// Writer and reader work on caller-provided bytes and never allocate. On overflow (writer) or a
// short/invalid buffer (reader) they stop and report !ok(); nothing is written past the end.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace stride::msg {

static_assert(std::endian::native == std::endian::little,
              "stride's CDR writer copies little-endian host values directly");

inline constexpr std::size_t kCdrHeaderBytes = 4;

class CdrWriter {
 public:
  /// Starts a message in `out` with the little-endian CDR encapsulation header.
  explicit CdrWriter(std::span<std::uint8_t> out) : data_(out.data()), capacity_(out.size()) {
    static constexpr std::uint8_t kHeader[kCdrHeaderBytes] = {0x00, 0x01, 0x00, 0x00};
    raw(kHeader, kCdrHeaderBytes);
  }

  void boolean(bool v) { u8(v ? 1 : 0); }
  void u8(std::uint8_t v) { raw(&v, 1); }
  void i32(std::int32_t v) { primitive(v); }
  void u32(std::uint32_t v) { primitive(v); }
  void f64(double v) { primitive(v); }
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    raw(s.data(), s.size());
    u8(0);
  }
  /// A sequence's element count; the caller writes the elements next.
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  template <std::size_t N>
  void f64_array(const std::array<double, N>& a) {
    align(8);
    raw(a.data(), N * sizeof(double));
  }
  template <std::size_t N>
  void i32_array(const std::array<int, N>& a) {
    for (int v : a) i32(static_cast<std::int32_t>(v));
  }
  void f64_sequence(std::span<const double> v) {
    count(v.size());
    if (!v.empty()) align(8);
    raw(v.data(), v.size() * sizeof(double));
  }

  /// Pads with zeros so the next byte is at a multiple of n past the encapsulation header.
  void align(std::size_t n) {
    static constexpr std::uint8_t kZeros[8] = {};
    const std::size_t rem = (pos_ - kCdrHeaderBytes) % n;
    if (rem != 0) raw(kZeros, n - rem);
  }
  bool ok() const { return ok_; }
  /// Bytes written including the header, or 0 if the buffer was too small.
  std::size_t size() const { return ok_ ? pos_ : 0; }

 private:
  template <typename T>
  void primitive(T v) {
    align(sizeof(T));
    raw(&v, sizeof(T));
  }
  void raw(const void* p, std::size_t n) {
    if (!ok_ || n > capacity_ - pos_) {
      ok_ = false;
      return;
    }
    if (n != 0) std::memcpy(data_ + pos_, p, n);
    pos_ += n;
  }

  std::uint8_t* data_;
  std::size_t capacity_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class CdrReader {
 public:
  /// Checks the encapsulation header (little-endian plain CDR only); !ok() otherwise.
  explicit CdrReader(std::span<const std::uint8_t> in) : data_(in.data()), size_(in.size()) {
    if (size_ < kCdrHeaderBytes || data_[0] != 0x00 || data_[1] != 0x01) {
      ok_ = false;
      return;
    }
    pos_ = kCdrHeaderBytes;
  }

  bool boolean() { return u8() != 0; }
  std::uint8_t u8() {
    std::uint8_t v = 0;
    raw(&v, 1);
    return v;
  }
  std::int32_t i32() { return primitive<std::int32_t>(); }
  std::uint32_t u32() { return primitive<std::uint32_t>(); }
  double f64() { return primitive<double>(); }
  /// Any fixed-size primitive (int8 .. float64), aligned to its size.
  template <typename T>
  T value() {
    return primitive<T>();
  }
  /// The string's bytes without the NUL, pointing into the input buffer.
  std::string_view string() {
    const std::uint32_t n = u32();
    if (!ok_ || n == 0 || n > size_ - pos_ || data_[pos_ + n - 1] != 0) {
      ok_ = false;
      return {};
    }
    std::string_view s(reinterpret_cast<const char*>(data_ + pos_), n - 1);
    pos_ += n;
    return s;
  }
  /// A sequence's element count, checked against `max` (the caller's capacity).
  std::size_t count(std::size_t max) {
    const std::uint32_t n = u32();
    if (n > max) ok_ = false;
    return ok_ ? n : 0;
  }
  template <std::size_t N>
  void f64_array(std::array<double, N>& a) {
    align(8);
    raw(a.data(), N * sizeof(double));
  }
  template <std::size_t N>
  void i32_array(std::array<int, N>& a) {
    for (int& v : a) v = i32();
  }
  /// Reads a float64 sequence of at most out.size() elements; returns the count.
  std::size_t f64_sequence(std::span<double> out) {
    const std::size_t n = count(out.size());
    if (n != 0) align(8);
    raw(out.data(), n * sizeof(double));
    return n;
  }

  void align(std::size_t n) {
    const std::size_t rem = (pos_ - kCdrHeaderBytes) % n;
    if (rem != 0) skip(n - rem);
  }
  void skip(std::size_t n) {
    if (!ok_ || n > size_ - pos_) {
      ok_ = false;
      return;
    }
    pos_ += n;
  }
  bool ok() const { return ok_; }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return ok_ ? size_ - pos_ : 0; }

 private:
  template <typename T>
  T primitive() {
    align(sizeof(T));
    T v{};
    raw(&v, sizeof(T));
    return v;
  }
  void raw(void* p, std::size_t n) {
    if (!ok_ || n > size_ - pos_) {
      ok_ = false;
      return;
    }
    if (n != 0) std::memcpy(p, data_ + pos_, n);
    pos_ += n;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace stride::msg
