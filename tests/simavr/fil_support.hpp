// Firmware-in-the-loop rig: the real firmware ELF in simavr (SimBoard), a host side that talks to
// it over the pty with the project's protocol encoder/decoder, and helpers to find frames in the
// cycle-stamped UART logs.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "protocol/protocol.h"
#include "sim_board.hpp"

namespace stride::fil {

namespace proto = stride::protocol;

/// The host end of the pty, opened as a serial port would be (raw, non-blocking).
class PtyPort {
 public:
  explicit PtyPort(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw std::runtime_error("cannot open " + path);
    termios t{};
    tcgetattr(fd_, &t);
    cfmakeraw(&t);
    tcsetattr(fd_, TCSANOW, &t);  // not TCSAFLUSH: that drops what the firmware already sent
  }
  ~PtyPort() {
    if (fd_ >= 0) ::close(fd_);
  }
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;
  void write_all(const uint8_t* p, size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w <= 0) throw std::runtime_error("pty write failed");
      p += w;
      n -= static_cast<size_t>(w);
    }
  }
  std::vector<uint8_t> read_available() {
    std::vector<uint8_t> out;
    uint8_t buf[512];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) break;
      out.insert(out.end(), buf, buf + n);
    }
    return out;
  }

 private:
  int fd_ = -1;
};

/// A frame the firmware sent, decoded from SimBoard's TX log: the message and the cycles of its
/// first and last byte.
struct TimedMessage {
  proto::Message msg;
  uint64_t first_cycle;
  uint64_t last_cycle;
};

/// Decodes a cycle-stamped byte log (all accepted frames, in order).
inline std::vector<TimedMessage> decode_log(const std::vector<simavr::TimedByte>& log,
                                            proto::DecoderStats* stats = nullptr) {
  std::vector<TimedMessage> out;
  proto::Decoder d = {};
  bool in_frame = false;
  uint64_t first = 0;
  for (const auto& b : log) {
    if (!in_frame && b.value != 0) {
      in_frame = true;
      first = b.cycle;
    }
    if (b.value == 0) in_frame = false;
    if (proto::decoder_push(d, b.value) == proto::kDecodeAccepted) {
      out.push_back({d.msg, first, b.cycle});
    }
  }
  if (stats) *stats = d.stats;
  return out;
}

/// The host side of one firmware-in-the-loop session.
struct Host {
  simavr::SimBoard& board;
  PtyPort port;
  proto::Decoder decoder = {};
  uint16_t seq = 0;
  std::vector<proto::Message> received;  // accepted frames read from the pty, in order

  explicit Host(simavr::SimBoard& b) : board(b), port(b.pty_path()) {
    // Bytes that arrive before the firmware has enabled its UART are lost (as on hardware after
    // a reset): let it boot first.
    if (!board.run_ms(2)) throw std::runtime_error("AVR crashed while booting");
    const uint8_t zero = 0;  // ends any garbage before our first frame (protocol.md)
    port.write_all(&zero, 1);
  }
  void send_raw(const uint8_t* p, size_t n) { port.write_all(p, n); }
  uint16_t send(const proto::Message& m) {
    proto::Message copy = m;
    copy.seq = seq;
    uint8_t buf[proto::kMaxFrameBytes];
    const uint16_t n = proto::encode_message(copy, buf, sizeof buf);
    if (n == 0) throw std::runtime_error("encode_message refused the message");
    send_raw(buf, n);
    return seq++;
  }
  uint16_t send_empty(uint8_t type) {
    proto::Message m = {};
    m.type = type;
    return send(m);
  }
  /// Simulated time passes; what arrived on the pty is decoded into `received`.
  void run_ms(double ms) {
    ASSERT_TRUE(board.run_ms(ms)) << "AVR crashed";
    for (uint8_t b : port.read_available()) {
      if (proto::decoder_push(decoder, b) == proto::kDecodeAccepted)
        received.push_back(decoder.msg);
    }
  }
  const proto::TelemetryMsg* last_telemetry() const {
    for (auto it = received.rbegin(); it != received.rend(); ++it) {
      if (const auto* t = proto::as_telemetry(*it)) return t;
    }
    return nullptr;
  }
};

}  // namespace stride::fil
