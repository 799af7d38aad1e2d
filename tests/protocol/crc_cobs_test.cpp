#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "protocol/crc16.h"
#include "protocol/frame.h"
#include "protocol_test_support.hpp"

namespace stride::protocol {
namespace {

using test::Bytes;

// MSB-first bitwise CRC-16, polynomial 0x1021: the textbook definition the fast form must match.
std::uint16_t crc16_bitwise(std::uint16_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint16_t>(crc ^ (byte << 8));
  for (int i = 0; i < 8; ++i) {
    crc = (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u)
                          : static_cast<std::uint16_t>(crc << 1);
  }
  return crc;
}

TEST(Crc16, CcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
}

TEST(Crc16, ShiftXorFormEqualsBitwiseForEveryRegisterAndByte) {
  for (std::uint32_t crc = 0; crc <= 0xFFFF; ++crc) {
    for (std::uint32_t b = 0; b <= 0xFF; ++b) {
      const auto c = static_cast<std::uint16_t>(crc);
      const auto v = static_cast<std::uint8_t>(b);
      ASSERT_EQ(crc16_update(c, v), crc16_bitwise(c, v)) << crc << " " << b;
    }
  }
}

// The AVR's table form (crc16_table.h, in flash there) for every register and byte.
TEST(Crc16, TableFormEqualsBitwiseForEveryRegisterAndByte) {
  for (std::uint32_t crc = 0; crc <= 0xFFFF; ++crc) {
    for (std::uint32_t b = 0; b <= 0xFF; ++b) {
      const auto c = static_cast<std::uint16_t>(crc);
      const auto v = static_cast<std::uint8_t>(b);
      ASSERT_EQ(crc16_update_table(c, v), crc16_bitwise(c, v)) << crc << " " << b;
    }
  }
}

// Wikipedia's COBS examples (data -> encoded, delimiter appended).
Bytes cobs(const Bytes& data) {
  Bytes buf(data.size() + 2);
  std::copy(data.begin(), data.end(), buf.begin() + 1);
  const std::uint16_t n =
      detail::cobs_encode_in_place(buf.data(), static_cast<std::uint8_t>(data.size()));
  buf.resize(n);
  return buf;
}

TEST(Cobs, ReferenceVectors) {
  EXPECT_EQ(cobs({0x00}), (Bytes{0x01, 0x01, 0x00}));
  EXPECT_EQ(cobs({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01, 0x00}));
  EXPECT_EQ(cobs({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01, 0x00}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33, 0x00}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44, 0x00}));
  EXPECT_EQ(cobs({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01, 0x00}));
  EXPECT_EQ(cobs({}), (Bytes{0x01, 0x00}));
}

TEST(Cobs, LongestRawFrameHasNoZerosAndOneCodeByte) {
  Bytes data(253);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i % 7 ? i : 0);
  const Bytes enc = cobs(data);
  ASSERT_EQ(enc.size(), data.size() + 2);
  for (std::size_t i = 0; i + 1 < enc.size(); ++i) EXPECT_NE(enc[i], 0x00) << i;
  EXPECT_EQ(enc.back(), 0x00);
}

TEST(Frame, SizesMatchTheByteBudgetInDocs) {
  // docs/protocol.md quotes these numbers; change both together.
  EXPECT_EQ(frame_size(kMsgJointCommand), 50);
  EXPECT_EQ(frame_size(kMsgTelemetry), 53);
  EXPECT_EQ(frame_size(kMsgSetZero), 18);
  EXPECT_EQ(frame_size(kMsgConfig), 122);
  EXPECT_EQ(frame_size(kMsgArm), 9);
  EXPECT_EQ(frame_size(kMsgDisarm), 9);
  EXPECT_EQ(frame_size(kMsgHeartbeat), 9);
  EXPECT_EQ(frame_size(0x42), 0);
  EXPECT_EQ(kMaxFrameBytes, 122);
  EXPECT_EQ(kMaxRawBytes, 120);
  // One 1 kHz cycle at 1 Mbaud 8N1 carries 100 bytes each way.
  EXPECT_LE(frame_size(kMsgJointCommand), 100);
  EXPECT_LE(frame_size(kMsgTelemetry), 100);
}

TEST(Frame, EveryEncoderReturnsItsFrameSizeAndOnlyTheLastByteIsZero) {
  for (const Message& m : test::all_samples()) {
    const Bytes f = test::frame_of(m);
    ASSERT_EQ(f.size(), frame_size(m.type)) << int(m.type);
    for (std::size_t i = 0; i + 1 < f.size(); ++i) EXPECT_NE(f[i], 0x00) << i;
    EXPECT_EQ(f.back(), 0x00);
  }
}

TEST(Frame, LayoutIsVersionTypeSeqLengthPayloadCrcLittleEndian) {
  std::uint8_t out[kMaxFrameBytes];
  const std::uint16_t n = encode_heartbeat(0x1234, out, sizeof out);
  ASSERT_EQ(n, 9);
  // Raw: 01 06 34 12 00 crc_lo crc_hi; no zero but the length byte, so the codes are 05 and 03.
  const std::uint8_t raw[] = {kProtocolVersion, kMsgHeartbeat, 0x34, 0x12, 0x00};
  const std::uint16_t crc = crc16(raw, sizeof raw);
  const Bytes expect = {0x05,
                        0x01,
                        0x06,
                        0x34,
                        0x12,
                        0x03,
                        static_cast<std::uint8_t>(crc & 0xFF),
                        static_cast<std::uint8_t>(crc >> 8),
                        0x00};
  EXPECT_EQ(Bytes(out, out + n), expect);
}

TEST(Frame, EncodersRefuseSmallBuffersAndNull) {
  std::uint8_t out[kMaxFrameBytes];
  const Message jc = test::joint_command_extreme(1, true);
  EXPECT_EQ(encode_joint_command(jc.body.joint_command, 1, out, 49), 0);
  EXPECT_EQ(encode_joint_command(jc.body.joint_command, 1, out, 50), 50);
  EXPECT_EQ(encode_joint_command(jc.body.joint_command, 1, nullptr, 50), 0);
  EXPECT_EQ(encode_arm(1, out, 8), 0);
  EXPECT_EQ(encode_config(test::config_sample(1, false).body.config, 1, out, 121), 0);
}

TEST(Frame, EncodersRefuseValuesTheDecoderWouldReject) {
  std::uint8_t out[kMaxFrameBytes];
  JointCommandMsg jc = test::joint_command_extreme(0, true).body.joint_command;
  jc.mode = 3;
  EXPECT_EQ(encode_joint_command(jc, 0, out, sizeof out), 0);
  SetZeroMsg sz = test::set_zero_extreme(0, true).body.set_zero;
  sz.joint_mask = 0x10;
  EXPECT_EQ(encode_set_zero(sz, 0, out, sizeof out), 0);
  ConfigMsg c = test::config_sample(0, false).body.config;
  c.watchdog_timeout_ms = 0;
  EXPECT_EQ(encode_config(c, 0, out, sizeof out), 0);
  c = test::config_sample(0, false).body.config;
  c.joint[3].limit_margin_rad = nan_f();
  EXPECT_EQ(encode_config(c, 0, out, sizeof out), 0);
  c = test::config_sample(0, false).body.config;
  c.motor.gear_ratio = float_from_bits(0x7F800000u);  // +inf
  EXPECT_EQ(encode_config(c, 0, out, sizeof out), 0);
  c = test::config_sample(0, false).body.config;
  c.motor_invert_mask = 0x80;
  EXPECT_EQ(encode_config(c, 0, out, sizeof out), 0);
  Message unknown = test::empty_message(0x42, 0);
  EXPECT_EQ(encode_message(unknown, out, sizeof out), 0);
}

}  // namespace
}  // namespace stride::protocol
