#include "protocol/decoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>

#include "protocol_test_support.hpp"

namespace stride::protocol {
namespace {

using test::Bytes;
using test::feed;
using test::frame_of;
using test::same_message;

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Builds a frame from raw (pre-COBS) bytes with a correct CRC appended: for forging headers.
Bytes forge(Bytes raw_without_crc) {
  const std::uint16_t crc =
      crc16(raw_without_crc.data(), static_cast<std::uint16_t>(raw_without_crc.size()));
  raw_without_crc.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  raw_without_crc.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes buf(raw_without_crc.size() + 2);
  std::copy(raw_without_crc.begin(), raw_without_crc.end(), buf.begin() + 1);
  buf.resize(
      detail::cobs_encode_in_place(buf.data(), static_cast<std::uint8_t>(raw_without_crc.size())));
  return buf;
}

// The raw (pre-COBS, pre-CRC) bytes of a valid message: header + payload.
Bytes raw_of(const Message& m) {
  Bytes raw = {kProtocolVersion, m.type, static_cast<std::uint8_t>(m.seq & 0xFF),
               static_cast<std::uint8_t>(m.seq >> 8),
               static_cast<std::uint8_t>(payload_size(m.type))};
  const Bytes p = test::payload_of(m);
  raw.insert(raw.end(), p.begin(), p.end());
  return raw;
}

TEST(Decoder, RoundTripsEveryMessageTypeAtExtremeValues) {
  for (const Message& m : test::all_samples()) {
    Decoder d{};
    const auto got = feed(d, frame_of(m));
    ASSERT_EQ(got.size(), 1u) << int(m.type);
    EXPECT_TRUE(same_message(got[0], m)) << int(m.type);
    EXPECT_EQ(d.stats.accepted, 1u);
    EXPECT_EQ(rejected_total(d.stats), 0u);
  }
}

TEST(Decoder, ParsedFieldsEqualTheOriginal) {
  Decoder d{};
  const Message tm = test::telemetry_extreme(77, false);
  ASSERT_EQ(feed(d, frame_of(tm)).size(), 1u);
  const TelemetryMsg* t = as_telemetry(d.msg);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(as_joint_command(d.msg), nullptr);
  EXPECT_EQ(as_config(d.msg), nullptr);
  EXPECT_EQ(as_set_zero(d.msg), nullptr);
  EXPECT_EQ(d.msg.seq, 77);
  EXPECT_EQ(t->encoder_counts[3], INT32_MIN);
  EXPECT_EQ(t->velocity_mradps[0], INT16_MIN);

  const Message cm = test::config_sample(78, true);
  ASSERT_EQ(feed(d, frame_of(cm)).size(), 1u);
  const ConfigMsg* c = as_config(d.msg);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->watchdog_timeout_ms, 0xFFFF);
  EXPECT_EQ(c->motor.gear_ratio, cm.body.config.motor.gear_ratio);
  EXPECT_EQ(float_bits(c->motor.back_emf_constant_Vs_per_rad), 0x80000000u);  // -0.0 kept
  EXPECT_EQ(c->joint[2].q_max_rad, cm.body.config.joint[2].q_max_rad);

  const Message jm = test::joint_command_extreme(79, true);
  ASSERT_EQ(feed(d, frame_of(jm)).size(), 1u);
  const JointCommandMsg* j = as_joint_command(d.msg);
  ASSERT_NE(j, nullptr);
  EXPECT_EQ(j->mode, kCommandActive);
  EXPECT_EQ(j->joint[1].kd_mNms_per_rad, 0xFFFF);
  EXPECT_EQ(j->joint[3].tau_ff_mNm, 32767);
}

// Payload bytes 0x00 (what COBS must remove), 0x65 ('e', upstream's terminator) and 0xFF.
TEST(Decoder, PayloadBytesZeroEAndFFSurvive) {
  for (std::uint8_t v : {std::uint8_t{0x00}, std::uint8_t{0x65}, std::uint8_t{0xFF}}) {
    Message m{};
    m.type = kMsgTelemetry;
    m.seq = static_cast<std::uint16_t>(v | (v << 8));
    TelemetryMsg& t = m.body.telemetry;
    const std::uint16_t u16 = static_cast<std::uint16_t>(v | (v << 8));
    for (int j = 0; j < kNumJoints; ++j) {
      t.encoder_counts[j] = static_cast<std::int32_t>(0x01010101u * v);
      t.velocity_mradps[j] = static_cast<std::int16_t>(u16);
      t.duty_e4[j] = static_cast<std::int16_t>(u16);
    }
    t.bus_voltage_mV = t.status = t.joint_flags = t.last_seq_received = t.loop_time_us =
        t.rx_rejected = u16;
    Message c{};  // a command whose every field byte is v (raw values, not SI)
    c.type = kMsgJointCommand;
    c.seq = u16;
    c.body.joint_command.mode = kCommandDamping;
    for (int j = 0; j < kNumJoints; ++j) {
      c.body.joint_command.joint[j] = {static_cast<std::int16_t>(u16), static_cast<std::int16_t>(v),
                                       u16, v, static_cast<std::int16_t>(u16)};
    }
    Decoder d{};
    const auto got = feed(d, concat({frame_of(m), frame_of(c)}));
    ASSERT_EQ(got.size(), 2u) << int(v);
    EXPECT_TRUE(same_message(got[0], m));
    EXPECT_TRUE(same_message(got[1], c));
  }
}

// Every single-byte substitution (all 255 other values at every position, the delimiter
// included) is rejected and counted, and the next frame decodes.
TEST(Decoder, EverySingleByteCorruptionIsRejectedAndCounted) {
  for (const Message& m : test::all_samples()) {
    const Bytes good = frame_of(m);
    const Message next = test::empty_message(kMsgHeartbeat, 999);
    const Bytes next_frame = frame_of(next);
    for (std::size_t pos = 0; pos < good.size(); ++pos) {
      for (int v = 0; v < 256; ++v) {
        if (v == good[pos]) continue;
        Bytes bad = good;
        bad[pos] = static_cast<std::uint8_t>(v);
        Decoder d{};
        // The trailing 0x00 ends a frame whose own delimiter was corrupted.
        const auto got = feed(d, concat({bad, {0x00}}));
        ASSERT_TRUE(got.empty()) << "type " << int(m.type) << " pos " << pos << " value " << v;
        ASSERT_GE(rejected_total(d.stats), 1u) << "type " << int(m.type) << " pos " << pos;
        ASSERT_EQ(d.stats.accepted, 0u);
        const auto after = feed(d, next_frame);
        ASSERT_EQ(after.size(), 1u) << "no resync after pos " << pos << " value " << v;
        EXPECT_EQ(after[0].seq, 999);
      }
    }
  }
}

TEST(Decoder, EveryTruncationIsRejectedAndCounted) {
  for (const Message& m : test::all_samples()) {
    const Bytes good = frame_of(m);
    // Keep k encoded bytes (k = 1 .. all but the delimiter and at least one more), then end it.
    for (std::size_t k = 1; k + 1 < good.size(); ++k) {
      Bytes cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(k));
      cut.push_back(0x00);
      Decoder d{};
      ASSERT_TRUE(feed(d, cut).empty()) << "type " << int(m.type) << " k " << k;
      ASSERT_EQ(rejected_total(d.stats), 1u) << "type " << int(m.type) << " k " << k;
    }
    // k = 0 leaves a bare delimiter: an idle line, ignored and not a rejection.
    Decoder d{};
    EXPECT_EQ(decoder_push(d, 0x00), kDecodeEmpty);
    EXPECT_EQ(rejected_total(d.stats), 0u);
  }
}

TEST(Decoder, GarbageBetweenFramesResynchronisesOnTheDelimiter) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> nonzero(1, 255);
  const auto samples = test::all_samples();
  Decoder d{};
  std::vector<Message> expected;
  Bytes stream;
  for (int round = 0; round < 200; ++round) {
    const Message& m = samples[static_cast<std::size_t>(round) % samples.size()];
    const Bytes f = frame_of(m);
    stream.insert(stream.end(), f.begin(), f.end());
    expected.push_back(m);
    // Random garbage (zeros included), always ended by a delimiter so the next frame is clean.
    const int n = round % 40;
    for (int i = 0; i < n; ++i) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
    stream.push_back(0x00);
  }
  const auto got = feed(d, stream);
  // Random garbage could in principle form a valid frame; it must then still be a real message,
  // so compare the frames we sent as a subsequence.
  std::size_t k = 0;
  for (const Message& g : got) {
    if (k < expected.size() && same_message(g, expected[k])) ++k;
  }
  EXPECT_EQ(k, expected.size());
  EXPECT_GT(rejected_total(d.stats), 100u);

  // Garbage with no zero in it merges with the next frame: both are lost, the one after is not.
  Decoder d2{};
  Bytes junk(17);
  for (auto& b : junk) b = static_cast<std::uint8_t>(nonzero(rng));
  const auto got2 =
      feed(d2, concat({junk, frame_of(samples[0]), frame_of(samples[2]), frame_of(samples[3])}));
  ASSERT_EQ(got2.size(), 2u);
  EXPECT_TRUE(same_message(got2[0], samples[2]));
  EXPECT_EQ(rejected_total(d2.stats), 1u);
  // A leading 0x00 (what the host sends after opening the port) protects the first frame.
  Decoder d3{};
  EXPECT_EQ(feed(d3, concat({junk, {0x00}, frame_of(samples[0])})).size(), 1u);
}

TEST(Decoder, BackToBackFramesOfEveryType) {
  Bytes stream;
  const auto samples = test::all_samples();
  for (int rep = 0; rep < 3; ++rep) {
    for (const Message& m : samples) {
      const Bytes f = frame_of(m);
      stream.insert(stream.end(), f.begin(), f.end());
    }
  }
  Decoder d{};
  const auto got = feed(d, stream);
  ASSERT_EQ(got.size(), 3 * samples.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(same_message(got[i], samples[i % samples.size()])) << i;
  }
  EXPECT_EQ(rejected_total(d.stats), 0u);
}

TEST(Decoder, SequenceWrapsWithoutLossAndCountsGapsAndJumps) {
  Decoder d{};
  for (std::uint32_t s = 65530; s < 65536 + 6; ++s) {
    feed(d, frame_of(test::empty_message(kMsgHeartbeat, static_cast<std::uint16_t>(s))));
  }
  EXPECT_EQ(d.stats.accepted, 12u);
  EXPECT_EQ(d.stats.seq_lost, 0u);
  EXPECT_EQ(d.stats.seq_jumps, 0u);
  EXPECT_EQ(d.last_seq, 5);
  // 5 -> 9: frames 6, 7, 8 were lost.
  feed(d, frame_of(test::empty_message(kMsgHeartbeat, 9)));
  EXPECT_EQ(d.stats.seq_lost, 3u);
  // Lost across the wrap: 65534 -> 2 would be a gap of 3 lost (65535, 0, 1).
  feed(d, frame_of(test::empty_message(kMsgHeartbeat, 65534)));  // backwards: sender restarted
  EXPECT_EQ(d.stats.seq_jumps, 1u);
  feed(d, frame_of(test::empty_message(kMsgHeartbeat, 2)));
  EXPECT_EQ(d.stats.seq_lost, 6u);
  feed(d, frame_of(test::empty_message(kMsgHeartbeat, 2)));  // duplicate
  EXPECT_EQ(d.stats.seq_jumps, 2u);
  EXPECT_EQ(seq_delta(65535, 0), 1);
  EXPECT_EQ(seq_delta(10, 9), 65535);
}

TEST(Decoder, RejectsOtherVersionsUnknownTypesBadLengthsAndValues) {
  const Message hb = test::empty_message(kMsgHeartbeat, 5);
  Decoder d{};

  Bytes raw = raw_of(hb);
  raw[0] = kProtocolVersion + 1;
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_version, 1u);
  raw[0] = 0;
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_version, 2u);

  raw = raw_of(hb);
  raw[1] = 0x42;
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_type, 1u);

  // Header length disagrees with the bytes that follow.
  raw = raw_of(hb);
  raw[4] = 1;
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_length, 1u);
  // Header and bytes agree, but not with the type's size.
  raw = raw_of(test::joint_command_extreme(5, true));
  raw.pop_back();
  raw[4] = static_cast<std::uint8_t>(raw[4] - 1);
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_length, 2u);

  raw = raw_of(test::joint_command_extreme(5, true));
  raw[kHeaderBytes] = 3;  // mode
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  raw = raw_of(test::set_zero_extreme(5, true));
  raw[kHeaderBytes] = 0x1F;  // mask
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  raw = raw_of(test::config_sample(5, false));
  raw[kHeaderBytes] = raw[kHeaderBytes + 1] = 0;  // watchdog 0
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  raw = raw_of(test::config_sample(5, false));
  const std::size_t last_float = raw.size() - 4;  // joint[3].limit_margin_rad
  raw[last_float + 2] = 0xC0;
  raw[last_float + 3] = 0x7F;  // NaN
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  raw = raw_of(test::config_sample(5, false));
  raw[kHeaderBytes + 3] = 0x10;  // encoder_invert_mask
  EXPECT_TRUE(feed(d, forge(raw)).empty());
  EXPECT_EQ(d.stats.bad_value, 5u);

  EXPECT_EQ(d.stats.accepted, 0u);
  EXPECT_EQ(rejected_total(d.stats), 10u);
  // A well-formed frame still decodes after all that.
  EXPECT_EQ(feed(d, frame_of(hb)).size(), 1u);
}

TEST(Decoder, RejectsTooShortTooLongAndBadCobs) {
  Decoder d{};
  EXPECT_TRUE(feed(d, {0x01, 0x00}).empty());  // zero decoded bytes
  EXPECT_TRUE(feed(d, {0x04, 0x01, 0x02, 0x03, 0x00}).empty());
  EXPECT_EQ(d.stats.too_short, 2u);
  EXPECT_TRUE(feed(d, {0x09, 0x01, 0x02, 0x00}).empty());  // code points past the delimiter
  EXPECT_EQ(d.stats.bad_cobs, 1u);
  Bytes longer(kMaxRawBytes + 5, 0x11);  // no zeros: codes of 0x11 and data
  longer.push_back(0x00);
  EXPECT_TRUE(feed(d, longer).empty());
  EXPECT_EQ(d.stats.too_long, 1u);
  Bytes huge(5000, 0xFF);  // 0xFF codes: the longest COBS blocks
  huge.push_back(0x00);
  EXPECT_TRUE(feed(d, huge).empty());
  EXPECT_EQ(d.stats.too_long, 2u);
  EXPECT_EQ(rejected_total(d.stats), 5u);
  const Message m = test::config_sample(1, false);
  const auto got = feed(d, frame_of(m));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(same_message(got[0], m));
}

TEST(Decoder, RejectionKeepsTheLastGoodMessageAndResetClearsAll) {
  Decoder d{};
  const Message m = test::set_zero_extreme(11, true);
  ASSERT_EQ(feed(d, frame_of(m)).size(), 1u);
  Bytes bad = frame_of(test::joint_command_extreme(12, true));
  bad[10] ^= 0x01;
  EXPECT_TRUE(feed(d, bad).empty());
  EXPECT_TRUE(same_message(d.msg, m));
  decoder_reset(d);
  EXPECT_EQ(d.stats.accepted, 0u);
  EXPECT_EQ(d.stats.bad_crc, 0u);
  EXPECT_EQ(d.have_seq, 0);
  EXPECT_EQ(d.msg.type, 0);
}

TEST(Decoder, OnePushPerByteReportsTheOutcomeAtTheDelimiter) {
  Decoder d{};
  const Bytes f = frame_of(test::empty_message(kMsgArm, 3));
  for (std::size_t i = 0; i + 1 < f.size(); ++i) EXPECT_EQ(decoder_push(d, f[i]), kDecodePending);
  EXPECT_EQ(decoder_push(d, f.back()), kDecodeAccepted);
  EXPECT_EQ(d.msg.type, kMsgArm);
  EXPECT_EQ(decoder_push(d, 0x00), kDecodeEmpty);
  Bytes bad = f;
  bad[3] ^= 0x40;
  for (std::size_t i = 0; i + 1 < bad.size(); ++i) decoder_push(d, bad[i]);
  EXPECT_EQ(decoder_push(d, 0x00), kRejectCrc);
}

// The disturbance rig's messages (firmware/disturbance): round trips at extreme values, sizes,
// and a NaN in the PropellerConfig refused by the encoder and rejected by the decoder.
TEST(Decoder, PropellerMessagesRoundTrip) {
  Message cmd{};
  cmd.type = kMsgPropellerCommand;
  cmd.seq = 65535;
  cmd.body.propeller_command.thrust_mN[0] = -32768;
  cmd.body.propeller_command.thrust_mN[1] = 32767;
  Message cfg{};
  cfg.type = kMsgPropellerConfig;
  cfg.seq = 7;
  auto& c = cfg.body.propeller_config;
  c.points = 8;
  for (int i = 0; i < 8; ++i) {
    c.throttle[i] = static_cast<std::uint16_t>(48 + 250 * i);
    c.thrust_N[i] = 1.5f * static_cast<float>(i);
  }
  c.ramp_N_per_s = 20.0f;
  c.failsafe_ms = 100;
  Message tel{};
  tel.type = kMsgPropellerTelemetry;
  tel.seq = 0;
  auto& t = tel.body.propeller_telemetry;
  t.throttle[0] = 2047;
  t.throttle[1] = 0;
  t.thrust_mN[0] = 12469;
  t.thrust_mN[1] = -1;
  t.status = 0xFFFF;
  t.last_seq_received = 0x00FF;
  t.rx_rejected = 0xFF00;
  t.dshot_frames = 0x1234;
  t.loop_time_us = 999;
  EXPECT_EQ(frame_size(kMsgPropellerCommand), 13);
  EXPECT_EQ(frame_size(kMsgPropellerConfig), 64);
  EXPECT_EQ(frame_size(kMsgPropellerTelemetry), 27);
  for (const Message& m : {cmd, cfg, tel}) {
    Bytes buf(kMaxFrameBytes);
    const std::uint16_t n = encode_message(m, buf.data(), static_cast<std::uint16_t>(buf.size()));
    ASSERT_EQ(n, frame_size(m.type));
    buf.resize(n);
    Decoder d{};
    const auto got = feed(d, buf);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_TRUE(same_message(got[0], m)) << int(m.type);
  }
  Message bad = cfg;
  bad.body.propeller_config.thrust_N[3] = std::numeric_limits<float>::quiet_NaN();
  Bytes buf(kMaxFrameBytes);
  EXPECT_EQ(encode_message(bad, buf.data(), static_cast<std::uint16_t>(buf.size())), 0);
  // Forged on the wire with a valid CRC: rejected as bad_value.
  detail::Writer w{detail::payload_ptr(buf.data())};
  detail::write_payload(bad.body.propeller_config, w);
  const std::uint16_t n = detail::finish_frame(buf.data(), kProtocolVersion, kMsgPropellerConfig, 8,
                                               kPropellerConfigPayloadBytes);
  buf.resize(n);
  Decoder d{};
  EXPECT_TRUE(feed(d, buf).empty());
  EXPECT_EQ(d.stats.bad_value, 1u);
}

}  // namespace
}  // namespace stride::protocol

namespace stride::protocol {
namespace {

bool same_stats(const DecoderStats& a, const DecoderStats& b) {
  return a.accepted == b.accepted && a.too_long == b.too_long && a.bad_cobs == b.bad_cobs &&
         a.too_short == b.too_short && a.bad_crc == b.bad_crc && a.bad_version == b.bad_version &&
         a.bad_type == b.bad_type && a.bad_length == b.bad_length && a.bad_value == b.bad_value &&
         a.seq_lost == b.seq_lost && a.seq_jumps == b.seq_jumps;
}

// decoder_push_bytes (the firmware's bulk path) against decoder_push byte by byte: the same
// results at every delimiter, the same counters, message and frame state, on streams of valid
// frames, truncations, bit flips, runs of random garbage and over-long frames, cut into random
// chunks.
TEST(Decoder, BulkPushMatchesBytewisePush) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  const auto samples = test::all_samples();
  for (int trial = 0; trial < 300; ++trial) {
    Bytes stream;
    for (int k = 0; k < 12; ++k) {
      Bytes f = frame_of(samples[static_cast<std::size_t>(byte(rng)) % samples.size()]);
      switch (byte(rng) % 6) {
        case 0:  // truncated
          f.resize(1 + static_cast<std::size_t>(byte(rng)) % (f.size() - 1));
          f.push_back(0x00);
          break;
        case 1:  // one flipped bit (may create or remove a 0x00)
          f[static_cast<std::size_t>(byte(rng)) % f.size()] ^=
              static_cast<std::uint8_t>(1u << (byte(rng) % 8));
          break;
        case 2: {  // random garbage, sometimes longer than any frame
          const int n = byte(rng) % 2 ? byte(rng) % 16 : 130 + byte(rng) % 200;
          for (int i = 0; i < n; ++i) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
          break;
        }
        default:
          break;
      }
      stream.insert(stream.end(), f.begin(), f.end());
    }
    Decoder a{}, b{};
    std::vector<int> ra, rb;
    for (std::uint8_t x : stream) {
      const DecodeResult r = decoder_push(a, x);
      if (x == 0x00) ra.push_back(r);
    }
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t left = stream.size() - pos;
      const auto n = static_cast<std::uint8_t>(std::min<std::size_t>(
          left, 1 + static_cast<std::size_t>(byte(rng)) % 255));  // chunks of 1 .. 255 bytes
      std::uint8_t used = 0;
      const DecodeResult r = decoder_push_bytes(b, stream.data() + pos, n, used);
      ASSERT_GE(used, 1u);
      ASSERT_LE(used, n);
      if (stream[pos + used - 1] == 0x00) {
        rb.push_back(r);
      } else {
        ASSERT_EQ(used, n) << "stopped before a delimiter";
        ASSERT_EQ(r, kDecodePending);
      }
      pos += used;
    }
    ASSERT_EQ(ra, rb) << "trial " << trial;
    ASSERT_TRUE(same_stats(a.stats, b.stats)) << "trial " << trial;
    ASSERT_EQ(a.len, b.len);
    ASSERT_EQ(a.block_left, b.block_left);
    ASSERT_EQ(a.block_code, b.block_code);
    ASSERT_EQ(a.overflow, b.overflow);
    ASSERT_EQ(a.crc, b.crc);
    ASSERT_TRUE(std::equal(a.buf, a.buf + a.len, b.buf));
    if (a.stats.accepted > 0) {
      ASSERT_TRUE(same_message(a.msg, b.msg));
    }
  }
}

}  // namespace
}  // namespace stride::protocol
