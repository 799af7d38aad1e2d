// libFuzzer target for the frame decoder (clang++ -fsanitize=fuzzer,address,undefined). Two
// passes per input:
//  1. the input as a raw byte stream;
//  2. the input as a script that interleaves valid frames (of fuzzer-chosen content), garbage,
//     delimiters and single-byte corruptions, so that the accept paths are exercised too (random
//     bytes alone almost never pass a CRC).
// Properties checked (abort on violation):
//  - no crash, no UB, no out-of-bounds access (the sanitizers);
//  - every 0x00 ends exactly one decode outcome, so the counters add up;
//  - every accepted frame is exactly the canonical encoding of the message it decoded to, and that
//    encoding decodes to the same message: the decoder accepts nothing a correct encoder would not
//    have produced, i.e. no corrupt frame is ever accepted as a different message;
//  - every intact valid frame that follows a delimiter is accepted (pass 2).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "protocol/protocol.h"

namespace {

using namespace stride::protocol;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_decoder: property violated: %s\n", what);
    std::abort();
  }
}

// Feeds stream; checks the per-frame properties; returns the end offsets (index of the delimiter)
// of accepted frames.
std::vector<std::size_t> decode_and_check(const std::uint8_t* data, std::size_t size) {
  Decoder d{};
  std::vector<std::size_t> accepted_ends;
  std::size_t frame_start = 0;
  std::uint32_t delimiters = 0;
  std::uint32_t empties = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const DecodeResult r = decoder_push(d, data[i]);
    if (data[i] == 0x00) {
      ++delimiters;
      if (r == kDecodeEmpty) ++empties;
      check(r != kDecodePending, "a delimiter must end a decode attempt");
    } else {
      check(r == kDecodePending, "only a delimiter may end a frame");
    }
    if (r == kDecodeAccepted) {
      std::uint8_t frame[kMaxFrameBytes];
      const std::uint16_t n = encode_message(d.msg, frame, sizeof frame);
      check(n != 0, "an accepted message must be encodable");
      check(n == i + 1 - frame_start, "accepted frame length differs from its canonical encoding");
      check(std::memcmp(frame, data + frame_start, n) == 0,
            "accepted frame differs from the canonical encoding of its message");
      Decoder again{};
      DecodeResult last = kDecodePending;
      for (std::uint16_t k = 0; k < n; ++k) last = decoder_push(again, frame[k]);
      check(last == kDecodeAccepted, "re-encoded frame must decode");
      std::uint8_t frame2[kMaxFrameBytes];
      check(encode_message(again.msg, frame2, sizeof frame2) == n &&
                std::memcmp(frame, frame2, n) == 0,
            "re-decoded message differs");
      accepted_ends.push_back(i);
    }
    if (data[i] == 0x00) frame_start = i + 1;
  }
  check(d.stats.accepted + rejected_total(d.stats) + empties == delimiters,
        "counters must add up to the number of delimiters");
  return accepted_ends;
}

// Pulls bytes from the fuzz input; zeros once exhausted.
struct Source {
  const std::uint8_t* p;
  std::size_t left;
  std::uint8_t u8() {
    if (left == 0) return 0;
    --left;
    return *p++;
  }
};

// A valid message of a fuzzer-chosen type and content.
Message make_message(Source& src) {
  static const std::uint8_t kTypes[] = {kMsgJointCommand,
                                        kMsgTelemetry,
                                        kMsgSetZero,
                                        kMsgConfig,
                                        kMsgArm,
                                        kMsgDisarm,
                                        kMsgHeartbeat,
                                        kMsgPropellerCommand,
                                        kMsgPropellerConfig,
                                        kMsgPropellerTelemetry};
  Message m{};
  m.type = kTypes[src.u8() % sizeof kTypes];
  const std::uint16_t seq_lo = src.u8();
  m.seq = static_cast<std::uint16_t>(seq_lo | (src.u8() << 8));
  std::uint8_t payload[kMaxPayloadBytes];
  const int n = payload_size(m.type);
  for (int i = 0; i < n; ++i) payload[i] = src.u8();
  // Make the values acceptable (the encoder refuses the others).
  if (m.type == kMsgJointCommand) payload[0] %= 3;
  if (m.type == kMsgSetZero) payload[0] &= 0x0F;
  if (m.type == kMsgConfig) {
    if (payload[0] == 0 && payload[1] == 0) payload[0] = 1;
    payload[3] &= 0x0F;
    payload[4] &= 0x0F;
    for (int f = 0; f < detail::kConfigFloatCount; ++f) {
      std::uint8_t* hi = payload + detail::kConfigFirstFloatOffset + 4 * f + 3;
      if ((*hi & 0x7F) == 0x7F && (hi[-1] & 0x80)) *hi &= 0xFE;  // exponent all ones: clear one
    }
  }
  if (m.type == kMsgPropellerConfig) {
    for (int f = 0; f < kThrustCurveMaxPoints + 1; ++f) {
      std::uint8_t* hi = payload + 1 + 2 * kThrustCurveMaxPoints + 4 * f + 3;
      if ((*hi & 0x7F) == 0x7F && (hi[-1] & 0x80)) *hi &= 0xFE;
    }
  }
  detail::Reader r{payload};
  switch (m.type) {
    case kMsgPropellerCommand:
      detail::read_payload(r, m.body.propeller_command);
      break;
    case kMsgPropellerConfig:
      detail::read_payload(r, m.body.propeller_config);
      break;
    case kMsgPropellerTelemetry:
      detail::read_payload(r, m.body.propeller_telemetry);
      break;
    case kMsgJointCommand:
      detail::read_payload(r, m.body.joint_command);
      break;
    case kMsgTelemetry:
      detail::read_payload(r, m.body.telemetry);
      break;
    case kMsgSetZero:
      detail::read_payload(r, m.body.set_zero);
      break;
    case kMsgConfig:
      detail::read_payload(r, m.body.config);
      break;
    default:
      break;
  }
  return m;
}

struct Span {
  std::size_t start, end;  // [start, end), end - 1 is the frame's delimiter
};

void scripted_pass(const std::uint8_t* data, std::size_t size) {
  static std::vector<std::uint8_t> stream;
  static std::vector<Span> intact;
  stream.clear();
  intact.clear();
  Source src{data, size};
  while (src.left > 0 && stream.size() < 16384) {
    const std::uint8_t op = src.u8();
    switch (op % 4) {
      case 0:
      case 1: {  // a valid frame
        std::uint8_t frame[kMaxFrameBytes];
        const std::uint16_t n = encode_message(make_message(src), frame, sizeof frame);
        check(n != 0, "a sanitised message must encode");
        // Accepted only if it starts the stream or follows a delimiter.
        const bool clean_start = stream.empty() || stream.back() == 0x00;
        if (clean_start) intact.push_back({stream.size(), stream.size() + n});
        stream.insert(stream.end(), frame, frame + n);
        break;
      }
      case 2: {  // garbage
        const std::uint8_t n = static_cast<std::uint8_t>(src.u8() % 64);
        for (std::uint8_t i = 0; i < n; ++i) stream.push_back(src.u8());
        break;
      }
      case 3: {  // corrupt one byte of the stream so far (and forget the frames it hit)
        if (stream.empty()) break;
        const std::size_t hi = src.u8();
        const std::size_t pos = (hi << 8 | src.u8()) % stream.size();
        const std::uint8_t x = src.u8();
        if (x == 0) break;
        stream[pos] ^= x;
        std::vector<Span> kept;
        for (const Span& s : intact) {
          // Hit inside the frame, or on the delimiter before it (which glues it to its neighbour).
          if (pos >= s.start && pos < s.end) continue;
          if (s.start > 0 && pos == s.start - 1) continue;
          kept.push_back(s);
        }
        intact.swap(kept);
        break;
      }
    }
  }
  const std::vector<std::size_t> ends = decode_and_check(stream.data(), stream.size());
  std::size_t k = 0;
  for (const Span& s : intact) {
    while (k < ends.size() && ends[k] < s.end - 1) ++k;
    check(k < ends.size() && ends[k] == s.end - 1, "an intact valid frame was not accepted");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  decode_and_check(data, size);
  scripted_pass(data, size);
  return 0;
}
