// The real propeller firmware ELF in simavr (atmega328p, 16 MHz): DShot300 frames decoded from the
// ESC pins' edges (bit timing, checksum, throttle), thrust -> throttle through the configured
// curve with the ramp limit, full-rate command streaming during DShot without a UART overrun, and
// the link-loss failsafe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fil_support.hpp"

namespace {

using stride::fil::Host;
using stride::simavr::Pin;
using stride::simavr::PinEdge;
using stride::simavr::SimBoard;
namespace proto = stride::protocol;

const Pin kEsc[2] = {{'B', 0}, {'B', 1}};
constexpr double kMaxThrustN = 1271.51 * 9.80665e-3;  // config/rig: 1271.51 gf at throttle 2047

stride::simavr::SimBoardOptions options() {
  stride::simavr::SimBoardOptions o;
  o.elf_path = STRIDE_DIST_ELF;
  o.mmcu = "atmega328p";
  o.uart_baud = 250000;
  return o;
}

struct DshotFrame {
  uint64_t start_cycle;
  uint16_t bits;
  bool crc_ok;
  uint16_t throttle;
  uint64_t min_high_0, max_high_0, min_high_1, max_high_1;  // high times of '0' / '1' bits
  uint64_t min_period, max_period;                          // rising edge to rising edge
};

/// Frames from one pin's edges: 16 pulses, a gap of > 4 bit times between frames.
std::vector<DshotFrame> decode_dshot(const std::vector<PinEdge>& edges) {
  std::vector<DshotFrame> out;
  std::vector<std::pair<uint64_t, uint64_t>> pulses;  // rise, fall
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    if (edges[i].level == 1 && edges[i + 1].level == 0) {
      pulses.push_back({edges[i].cycle, edges[i + 1].cycle});
    }
  }
  size_t i = 0;
  while (i < pulses.size()) {
    size_t j = i + 1;
    while (j < pulses.size() && pulses[j].first - pulses[j - 1].first < 4 * 53) ++j;
    if (j - i == 16) {
      DshotFrame f{pulses[i].first, 0, false, 0, UINT64_MAX, 0, UINT64_MAX, 0, UINT64_MAX, 0};
      for (size_t k = i; k < j; ++k) {
        const uint64_t high = pulses[k].second - pulses[k].first;
        const bool one = high > 30;  // 40 vs 20 cycles
        f.bits = static_cast<uint16_t>((f.bits << 1) | (one ? 1 : 0));
        auto& lo = one ? f.min_high_1 : f.min_high_0;
        auto& hi = one ? f.max_high_1 : f.max_high_0;
        lo = std::min(lo, high);
        hi = std::max(hi, high);
        if (k > i) {
          const uint64_t period = pulses[k].first - pulses[k - 1].first;
          f.min_period = std::min(f.min_period, period);
          f.max_period = std::max(f.max_period, period);
        }
      }
      // Checksum from the DShot definition, independent of the firmware's dshot.h.
      const uint16_t v = f.bits >> 4;
      f.crc_ok = ((v ^ (v >> 4) ^ (v >> 8)) & 0xF) == (f.bits & 0xF);
      f.throttle = v >> 1;
      out.push_back(f);
    }
    i = j;
  }
  return out;
}

proto::Message config_message(float ramp_N_per_s = 100.0f, uint16_t failsafe_ms = 100) {
  proto::Message m = {};
  m.type = proto::kMsgPropellerConfig;
  auto& c = m.body.propeller_config;
  c.points = 2;
  c.throttle[0] = 48;
  c.throttle[1] = 2047;
  c.thrust_N[0] = 0.0f;
  c.thrust_N[1] = static_cast<float>(kMaxThrustN);
  c.ramp_N_per_s = ramp_N_per_s;
  c.failsafe_ms = failsafe_ms;
  return m;
}

proto::Message thrust_message(double t0_N, double t1_N) {
  proto::Message m = {};
  m.type = proto::kMsgPropellerCommand;
  m.body.propeller_command.thrust_mN[0] = static_cast<int16_t>(std::lround(t0_N * 1e3));
  m.body.propeller_command.thrust_mN[1] = static_cast<int16_t>(std::lround(t1_N * 1e3));
  return m;
}

/// The throttle the linear curve needs for a thrust, rounded up (independent of the firmware).
uint16_t expected_throttle(double thrust_N) {
  return static_cast<uint16_t>(std::ceil(48.0 + 1999.0 * thrust_N / kMaxThrustN - 1e-3));
}

const proto::PropellerTelemetryMsg* last_prop_telemetry(const Host& h) {
  for (auto it = h.received.rbegin(); it != h.received.rend(); ++it) {
    if (const auto* t = proto::as_propeller_telemetry(*it)) return t;
  }
  return nullptr;
}

void configure_and_arm(Host& h, float ramp = 100.0f) {
  h.send(config_message(ramp));
  h.run_ms(5);
  h.send_empty(proto::kMsgArm);
  h.run_ms(2);
}

TEST(DisturbanceSim, DshotFramesHaveExactTimingAndValidChecksums) {
  SimBoard board(options());
  for (const Pin& p : kEsc) board.watch_pin(p);
  Host host(board);
  host.run_ms(20);
  for (int ch = 0; ch < 2; ++ch) {
    const auto frames = decode_dshot(board.pin_edges(kEsc[ch]));
    ASSERT_GE(frames.size(), 18u) << "channel " << ch;  // one per 1 ms tick
    for (const auto& f : frames) {
      EXPECT_TRUE(f.crc_ok);
      EXPECT_EQ(f.throttle, 0) << "disarmed: motor stop";
      EXPECT_EQ(f.min_period, 53u);
      EXPECT_EQ(f.max_period, 53u);
      EXPECT_EQ(f.min_high_0, 20u);  // 1.25 us = 37.5 % of a 3.33 us DShot300 bit
      EXPECT_EQ(f.max_high_0, 20u);
    }
    std::printf("channel %d: %zu frames, bit %llu cycles (%.4f us), '0' high %llu cycles\n", ch,
                frames.size(), static_cast<unsigned long long>(frames[0].min_period),
                frames[0].min_period / 16.0, static_cast<unsigned long long>(frames[0].min_high_0));
  }
  const auto& m = board.marker(10);
  std::printf("DShot frame, interrupts off: %llu..%llu cycles = %.1f us\n",
              static_cast<unsigned long long>(m.min_cycles),
              static_cast<unsigned long long>(m.max_cycles), m.max_cycles / 16.0);
  EXPECT_LT(m.max_cycles, 60u * 16u);  // < 60 us
}

TEST(DisturbanceSim, ThrottleFollowsThrustThroughCurveAndRamp) {
  SimBoard board(options());
  for (const Pin& p : kEsc) board.watch_pin(p);
  Host host(board);
  // Not armed: a command is ignored.
  host.send(thrust_message(3.0, 6.0));
  host.run_ms(5);
  configure_and_arm(host, 100.0f);
  board.clear_pin_edges();
  const uint64_t t_cmd = board.cycle();
  for (int i = 0; i < 100; ++i) {  // 100 ms of commands at 1 kHz
    host.send(thrust_message(3.0, 6.0));
    host.run_ms(1);
  }
  for (int ch = 0; ch < 2; ++ch) {
    const auto frames = decode_dshot(board.pin_edges(kEsc[ch]));
    ASSERT_GT(frames.size(), 90u);
    const double want_N = ch == 0 ? 3.0 : 6.0;
    // Ramp: at 100 N/s the thrust needs want/100 s; 10 ms after the first command it is <= 1 N.
    for (const auto& f : frames) {
      ASSERT_TRUE(f.crc_ok);
      const double t_s = static_cast<double>(f.start_cycle - t_cmd) / 16e6;
      if (t_s < 0.010) {
        EXPECT_LE(f.throttle, expected_throttle(1.0 + 0.2)) << "t " << t_s;
      }
    }
    EXPECT_EQ(frames.back().throttle, expected_throttle(want_N)) << "channel " << ch;
    std::printf("channel %d: %.1f N -> throttle %u (curve: %u)\n", ch, want_N,
                frames.back().throttle, expected_throttle(want_N));
  }
  const auto* t = last_prop_telemetry(host);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->status & proto::kPropArmed, proto::kPropArmed);
  EXPECT_EQ(t->thrust_mN[0], 3000);
  EXPECT_EQ(t->thrust_mN[1], 6000);
}

TEST(DisturbanceSim, FullRateCommandStreamDuringDshotHasNoOverruns) {
  SimBoard board(options());
  Host host(board);
  configure_and_arm(host);
  board.clear_byte_logs();
  // Back to back: the bridge's queue never runs dry for 300 ms, so a byte is on the line at every
  // moment, DShot frames (interrupts off) included.
  uint16_t last = 0;
  while (board.sim_time_s() < 0.3) {
    if (board.rx_pending() < 200) last = host.send(thrust_message(1.0, 2.0));
    host.run_ms(0.25);
  }
  while (board.rx_pending() > 0) host.run_ms(1);
  host.run_ms(20);
  EXPECT_EQ(board.rx_isr_cycles().size(), board.rx_bytes().size())
      << "every byte on the line was read by the RX ISR";
  // No overrun by construction, checked with the measured window: the USART holds two received
  // bytes and a third completing byte overruns, so interrupts may stay off for < 2 byte times.
  const uint64_t byte = board.byte_cycles();
  const auto& dshot = board.marker(10);
  std::printf(
      "%zu bytes streamed; longest interrupts-off window (DShot) %llu cycles = %.2f byte "
      "times at 250 kbaud (overrun at 2; at 1 Mbaud it would be %.1f)\n",
      board.rx_bytes().size(), static_cast<unsigned long long>(dshot.max_cycles),
      static_cast<double>(dshot.max_cycles) / byte,
      static_cast<double>(dshot.max_cycles) / (byte / 4.0));
  EXPECT_GT(dshot.count, 250u);
  EXPECT_LT(dshot.max_cycles, 2 * byte);
  const auto* t = last_prop_telemetry(host);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->rx_rejected, 0);
  EXPECT_EQ(t->status & proto::kPropRxOverflow, 0);
  EXPECT_EQ(t->last_seq_received, last);
  EXPECT_EQ(t->status & proto::kPropArmed, proto::kPropArmed);
}

TEST(DisturbanceSim, LinkLossFailsafeStopsThePropellersWithin100ms) {
  SimBoard board(options());
  for (const Pin& p : kEsc) board.watch_pin(p);
  Host host(board);
  configure_and_arm(host, 1000.0f);
  for (int i = 0; i < 50; ++i) {
    host.send(thrust_message(4.0, 4.0));
    host.run_ms(1);
  }
  board.clear_pin_edges();
  host.run_ms(150);
  // simavr paces UART input slower than the line rate (commands queue in the bridge and in its
  // UART model), so the reference is the RX ISR's read of the last command's last byte.
  ASSERT_EQ(board.rx_pending(), 0u);
  const uint64_t last_cmd = board.rx_isr_cycles().back();
  const auto frames = decode_dshot(board.pin_edges(kEsc[0]));
  ASSERT_FALSE(frames.empty());
  uint64_t stop = 0;
  for (const auto& f : frames) {
    if (f.throttle == 0) {
      stop = f.start_cycle;
      break;
    }
  }
  ASSERT_NE(stop, 0u) << "throttle never went to 0";
  const double ms = static_cast<double>(stop - last_cmd) / 16e3;
  std::printf(
      "failsafe: motor stop %.2f ms (simulated) after the firmware read the last command byte\n",
      ms);
  EXPECT_LE(ms, 100.0 + 1.5);
  EXPECT_GE(ms, 99.0);
  EXPECT_EQ(frames.back().throttle, 0);
  const auto* t = last_prop_telemetry(host);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->status & proto::kPropFailsafe, proto::kPropFailsafe);
  EXPECT_EQ(t->status & proto::kPropArmed, 0);
}

}  // namespace
