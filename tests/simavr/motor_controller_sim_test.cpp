// The real motor-controller ELF in simavr (atmega2560, 16 MHz), talked to over a pty with the
// project's protocol: boot state, arming, command/telemetry round trip with injected quadrature,
// watchdog, corrupt frames, motors off when disarmed or faulted, and the loop's cycle budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "fil_support.hpp"

namespace {

using stride::fil::decode_log;
using stride::fil::Host;
using stride::simavr::Pin;
using stride::simavr::SimBoard;
namespace proto = stride::protocol;

// firmware/motor_controller/main.cpp and docs/wiring.md.
const Pin kEncA[4] = {{'E', 4}, {'D', 3}, {'D', 1}, {'D', 0}};
const Pin kEncB[4] = {{'E', 5}, {'D', 2}, {'J', 1}, {'J', 0}};
const uint16_t kOcrAddr[4] = {0xAA, 0xAC, 0x88, 0x8A};  // OCR4B, OCR4C, OCR1A, OCR1B
const Pin kIna[4] = {{'A', 6}, {'C', 6}, {'C', 4}, {'C', 3}};
const Pin kInb[4] = {{'A', 7}, {'C', 7}, {'C', 5}, {'C', 2}};
const uint16_t kPwmTop = 799;
const uint16_t kPcifrAddr = 0x3B;  // PCIFR, data space (ATmega2560 register summary)

stride::simavr::SimBoardOptions options() {
  stride::simavr::SimBoardOptions o;
  o.elf_path = STRIDE_MC_ELF;
  return o;
}

bool pin(const SimBoard& b, Pin p) { return (b.port_reg(p.port) >> p.bit) & 1u; }

/// Every bridge braked: INA = INB = 0 and PWM held high (OCR = TOP), pwm_duty.h.
void expect_all_braked(const SimBoard& b) {
  for (int j = 0; j < 4; ++j) {
    EXPECT_FALSE(pin(b, kIna[j])) << "joint " << j;
    EXPECT_FALSE(pin(b, kInb[j])) << "joint " << j;
    EXPECT_EQ(b.data16(kOcrAddr[j]), kPwmTop) << "joint " << j;
  }
}

proto::Message config_message(uint16_t watchdog_ms = 50) {
  proto::Message m = {};
  m.type = proto::kMsgConfig;
  proto::ConfigMsg& c = m.body.config;
  c.watchdog_timeout_ms = watchdog_ms;
  c.velocity_window_samples = 10;
  c.velocity_cutoff_hz = 100.0f;
  c.encoder_counts_per_rev = 1993.6f;
  c.motor = {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f};
  for (auto& j : c.joint) j = {-1.7f, 2.2f, 5.0f, 1.0f, 0.2f};
  return m;
}

proto::Message set_zero_message() {
  proto::Message m = {};
  m.type = proto::kMsgSetZero;
  m.body.set_zero.joint_mask = 0x0F;
  return m;
}

/// Active command: hold q = 0 with kp, plus tau_ff (N m) per joint.
proto::Message command_message(const int16_t tau_ff_mNm[4]) {
  proto::Message m = {};
  m.type = proto::kMsgJointCommand;
  m.body.joint_command.mode = proto::kCommandActive;
  for (int j = 0; j < 4; ++j) {
    m.body.joint_command.joint[j] = {0, 0, 2000, 100, tau_ff_mNm[j]};  // kp 20, kd 0.1
  }
  return m;
}

void configure_zero_arm(Host& h, uint16_t watchdog_ms = 50) {
  h.send(config_message(watchdog_ms));
  h.run_ms(5);
  h.send(set_zero_message());
  h.run_ms(2);
  h.send_empty(proto::kMsgArm);
  h.run_ms(3);
}

TEST(MotorControllerSim, BootsDisarmedBrakedAndStreamsTelemetry) {
  SimBoard board(options());
  Host host(board);
  host.run_ms(30);
  expect_all_braked(board);
  int telemetry = 0;
  for (const auto& m : host.received) telemetry += proto::as_telemetry(m) != nullptr;
  // One frame per link period (the first one or two leave before the port is read).
  EXPECT_GE(telemetry, 30 * STRIDE_FW_LINK_HZ / 1000 - 3);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->status & proto::kStatusArmed, 0);
  EXPECT_EQ(t->status & (proto::kStatusConfigured | proto::kStatusZeroed), 0);
  EXPECT_EQ(t->bus_voltage_mV, proto::kInvalidU16);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(t->duty_e4[j], 0);
}

}  // namespace

namespace {

/// Streams one JointCommand per link period (the host's command rate) for ms milliseconds.
void stream_commands(Host& h, double ms, const int16_t tau_ff_mNm[4]) {
  const double period_ms = 1000.0 / STRIDE_FW_LINK_HZ;
  for (double t = 0; t < ms; t += period_ms) {
    h.send(command_message(tau_ff_mNm));
    h.run_ms(period_ms);
  }
}

const char* const kMarkerNames[] = {nullptr,          "control cycle", "4 x (estimator + servo)",
                                    "telemetry fill", "decode run",    "handle frame",
                                    "estimator",      "servo_update",  "telemetry encode"};

TEST(MotorControllerSim, CycleBudgetFitsTheControlPeriod) {
  SimBoard board(options());
  Host host(board);
  for (int j = 0; j < 4; ++j) board.set_quadrature(j, kEncA[j], kEncB[j], 500.0 * (j + 1));
  configure_zero_arm(host);
  const int16_t tau[4] = {500, -500, 1000, -1000};
  board.reset_markers();
  board.enable_profile(true);
  // Overruns are counted from the second frame of the stream on: the first may still report the
  // Config's handling (~2.6 ms of float validation and derivation, while disarmed).
  const size_t stream_start = host.received.size() + 1;
  stream_commands(host, 200, tau);
  uint64_t total = 0;
  const auto prof = board.profile();
  for (const auto& e : prof) total += e.cycles;
  std::printf("where the CPU time goes (flat profile, 200 ms armed at %d Hz):\n",
              STRIDE_FW_CONTROL_HZ);
  for (size_t i = 0; i < prof.size() && i < 25; ++i) {
    std::printf("  %5.1f %%  %s\n", 100.0 * prof[i].cycles / total, prof[i].function.c_str());
  }
  uint64_t soft_float = 0, isr = 0, idle = 0;
  for (const auto& e : prof) {
    const std::string& f = e.function;
    if (f.find("idle_wait") != std::string::npos) idle += e.cycles;
    if (f.rfind("__vector_", 0) == 0) {
      isr += e.cycles;
    } else if (f.rfind("__fp_", 0) == 0 || f.find("sf") != std::string::npos) {
      soft_float += e.cycles;
    }
  }
  const double periods = 0.2 * STRIDE_FW_CONTROL_HZ;
  std::printf(
      "  per period: soft-float library %.0f cycles, ISRs %.0f cycles (main's share "
      "includes the idle wait)\n",
      soft_float / periods, isr / periods);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->status & proto::kStatusArmed, 0) << "status 0x" << std::hex << t->status;
  const uint64_t budget = board.frequency_hz() / STRIDE_FW_CONTROL_HZ;
  std::printf("control rate %d Hz: %llu CPU cycles per period\n", STRIDE_FW_CONTROL_HZ,
              static_cast<unsigned long long>(budget));
  for (uint8_t id = 1; id < 9; ++id) {
    const auto& m = board.marker(id);
    std::printf("  %-24s n=%6llu  cycles min %6llu mean %8.0f max %6llu\n", kMarkerNames[id],
                static_cast<unsigned long long>(m.count),
                static_cast<unsigned long long>(m.count ? m.min_cycles : 0), m.mean(),
                static_cast<unsigned long long>(m.max_cycles));
  }
  uint16_t max_loop_us = 0;
  int overruns = 0;
  for (size_t i = stream_start; i < host.received.size(); ++i) {
    if (const auto* tm = proto::as_telemetry(host.received[i])) {
      if (tm->status & proto::kStatusArmed) {
        max_loop_us = std::max(max_loop_us, tm->loop_time_us);
        overruns += (tm->status & proto::kStatusLoopOverrun) != 0;
      }
    }
  }
  std::printf("  telemetry loop_time_us max %u, overrun flags %d\n", max_loop_us, overruns);
  // Everything the CPU does in one link period (its control cycles, one with telemetry, plus
  // decoding one command and encoding one telemetry frame between them) fits, with the ISRs' share
  // inside the markers.
  const auto& cycle = board.marker(1);
  const int cycles_per_link = STRIDE_FW_CONTROL_HZ / STRIDE_FW_LINK_HZ;
  const double link_periods = 0.2 * STRIDE_FW_LINK_HZ;
  const double per_link =
      cycle.mean() * cycles_per_link +
      static_cast<double>(board.marker(4).sum_cycles + board.marker(5).sum_cycles +
                          board.marker(8).sum_cycles) /
          link_periods;
  const double link_budget = static_cast<double>(budget) * cycles_per_link;
  std::printf(
      "  link period (%d Hz): %d cycles + one command decoded and handled + one telemetry "
      "encoded: %.0f of %.0f cycles (%.0f %%)\n",
      STRIDE_FW_LINK_HZ, cycles_per_link, per_link, link_budget, 100.0 * per_link / link_budget);
  // The whole CPU load: everything but the idle loop (ISRs between the markers included).
  const double load = 1.0 - static_cast<double>(idle) / static_cast<double>(total);
  std::printf("  CPU load (profile: all but idle_wait, every ISR included): %.1f %%\n",
              100.0 * load);
  EXPECT_LT(per_link, link_budget);
  EXPECT_LT(load, 1.0);
  EXPECT_EQ(overruns, 0);
  EXPECT_LT(cycle.max_cycles, budget);
  EXPECT_LT(max_loop_us, 1000000 / STRIDE_FW_CONTROL_HZ);
}

}  // namespace

namespace {

TEST(MotorControllerSim, ArmingCommandTelemetryRoundTripWithInjectedQuadrature) {
  SimBoard board(options());
  Host host(board);
  host.send_empty(proto::kMsgArm);  // refused: neither configured nor zeroed
  host.run_ms(10);
  ASSERT_NE(host.last_telemetry(), nullptr);
  EXPECT_EQ(host.last_telemetry()->status & proto::kStatusArmed, 0);
  configure_zero_arm(host);
  host.run_ms(10);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  const uint16_t want = proto::kStatusArmed | proto::kStatusConfigured | proto::kStatusZeroed;
  EXPECT_EQ(t->status & want, want) << std::hex << t->status;
  // Every joint turns one way, then the other, and its telemetry count must equal the edges
  // injected, exactly. Joints 2 and 3 take channel B through PCINT9/10 (PJ0/PJ1): the PCINT1
  // vector simavr 1.6 lacks is supplied by SimBoard (sim_board.cpp, kMega2560Pcint).
  const double rate[2][4] = {{1500, -800, 600, -300}, {-700, 1100, -900, 1300}};
  const int16_t tau[4] = {300, -300, 600, -600};
  int64_t before[4] = {0, 0, 0, 0};
  for (int phase = 0; phase < 2; ++phase) {
    for (int j = 0; j < 4; ++j) board.set_quadrature(j, kEncA[j], kEncB[j], rate[phase][j]);
    stream_commands(host, 80, tau);
    for (int j = 0; j < 4; ++j) board.set_quadrature(j, kEncA[j], kEncB[j], 0.0);
    stream_commands(host, 12, tau);  // the tick samples and a telemetry frame carries the counts
    t = host.last_telemetry();
    ASSERT_NE(t, nullptr);
    for (int j = 0; j < 4; ++j) {
      const int64_t injected = board.quadrature_count(j);
      EXPECT_EQ(t->encoder_counts[j], injected) << "joint " << j << ", phase " << phase;
      // It moved this phase, in the commanded direction (>= 20 counts at these rates).
      EXPECT_GE((injected - before[j]) * (rate[phase][j] > 0 ? 1 : -1), 20)
          << "joint " << j << ", phase " << phase;
      before[j] = injected;
    }
  }
  // The firmware cleared PCIFR.PCIF1 at start-up by writing a 1 (it stays clear in simavr only
  // with SimBoard's handler) and every PCINT1 request was taken, which clears it too.
  EXPECT_EQ(board.data8(kPcifrAddr) & 0x02, 0);
  uint16_t last = 0;
  stream_commands(host, 100, tau);  // the velocity estimate settles to 0: duty stops changing
  last = static_cast<uint16_t>(host.seq - 1);
  host.run_ms(8);
  t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->last_seq_received, last);
  EXPECT_EQ(t->rx_rejected, 0);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(t->encoder_counts[j], board.quadrature_count(j)) << "joint " << j;
    EXPECT_NE(board.quadrature_count(j), 0);
    // Applied duty in telemetry = the bridge registers: sign from INA/INB, magnitude OCR + 1.
    const bool ina = pin(board, kIna[j]), inb = pin(board, kInb[j]);
    ASSERT_NE(ina, inb) << "joint " << j << " driven";
    const int mag = (25 * (board.data16(kOcrAddr[j]) + 1) + 1) / 2;
    EXPECT_EQ(t->duty_e4[j], ina ? mag : -mag) << "joint " << j;
  }
  // Telemetry seq numbers count up by one (none lost on the pty).
  uint16_t prev = 0;
  bool first = true;
  for (const auto& m : host.received) {
    if (!proto::as_telemetry(m)) continue;
    if (!first) {
      EXPECT_EQ(static_cast<uint16_t>(prev + 1), m.seq);
    }
    prev = m.seq;
    first = false;
  }
  EXPECT_EQ(host.decoder.stats.seq_lost, 0u);
}

TEST(MotorControllerSim, WatchdogBrakesWithinItsBoundAfterCommandsStop) {
  SimBoard board(options());
  board.watch_pin(kIna[0]);
  Host host(board);
  configure_zero_arm(host, 50);
  const int16_t tau[4] = {500, 500, 500, 500};
  stream_commands(host, 60, tau);
  ASSERT_TRUE(pin(board, kIna[0]));
  host.run_ms(80);
  ASSERT_EQ(board.rx_pending(), 0u);
  // From the last command byte on the line to the brake (INA falls), in simulated time.
  const uint64_t last_cmd = board.rx_bytes().back().cycle;
  uint64_t brake = 0;
  for (const auto& e : board.pin_edges(kIna[0])) {
    if (e.cycle > last_cmd && e.level == 0) brake = e.cycle;
  }
  ASSERT_NE(brake, 0u) << "joint 0 was never braked";
  const double ms = static_cast<double>(brake - last_cmd) / 16e3;
  const double period_ms = 1000.0 / STRIDE_FW_CONTROL_HZ;  // the watchdog is checked per cycle
  std::printf("watchdog (50 ms): bridges braked %.2f ms (simulated) after the last command byte\n",
              ms);
  EXPECT_GE(ms, 50.0 - 1.0);
  EXPECT_LE(ms, 50.0 + period_ms + 1.0);
  expect_all_braked(board);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->status & (proto::kStatusWatchdog | proto::kStatusFaultLatched),
            proto::kStatusWatchdog | proto::kStatusFaultLatched);
  EXPECT_EQ(t->status & proto::kStatusArmed, 0);
  // Latched: commands alone do not restart the motors.
  stream_commands(host, 20, tau);
  expect_all_braked(board);
  // Disarm, Arm: running again; Disarm: braked.
  host.send_empty(proto::kMsgArm);
  host.run_ms(2);
  stream_commands(host, 20, tau);
  EXPECT_TRUE(pin(board, kIna[0]));
  host.send_empty(proto::kMsgDisarm);
  host.run_ms(10);
  expect_all_braked(board);
}

TEST(MotorControllerSim, CorruptFramesAreRejectedCountedAndNotApplied) {
  SimBoard board(options());
  Host host(board);
  configure_zero_arm(host);
  const int16_t tau[4] = {500, 500, 500, 500};
  stream_commands(host, 20, tau);
  host.run_ms(5);
  const auto* t0 = host.last_telemetry();
  ASSERT_NE(t0, nullptr);
  const uint16_t rejected0 = t0->rx_rejected;
  const uint16_t seq0 = t0->last_seq_received;
  // Three corrupt JointCommands: a flipped payload bit (CRC), a truncated frame, a bad mode
  // (valid CRC, rejected as bad_value); the last one asks for the opposite torque.
  const int16_t neg[4] = {-500, -500, -500, -500};
  proto::Message m = command_message(neg);
  m.seq = host.seq;
  uint8_t buf[proto::kMaxFrameBytes];
  const uint16_t n = proto::encode_message(m, buf, sizeof buf);
  std::vector<uint8_t> flipped(buf, buf + n);
  flipped[10] ^= flipped[10] == 0x04 ? 0x08 : 0x04;  // never 0x00: that would split the frame
  host.send_raw(flipped.data(), flipped.size());
  host.send_raw(buf, n / 2);
  const uint8_t zero = 0;
  host.send_raw(&zero, 1);
  proto::Message bad = m;
  bad.body.joint_command.mode = 7;
  proto::detail::Writer w = {proto::detail::payload_ptr(buf)};
  proto::detail::write_payload(bad.body.joint_command, w);
  const uint16_t nb =
      proto::detail::finish_frame(buf, proto::kProtocolVersion, proto::kMsgJointCommand, m.seq,
                                  proto::kJointCommandPayloadBytes);
  host.send_raw(buf, nb);
  host.run_ms(2);
  while (board.rx_pending() > 0) host.run_ms(1);  // simavr's UART takes bytes below line rate
  host.run_ms(10);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  std::printf("rejected frames counted by the firmware: %u (sent 3 corrupt)\n",
              t->rx_rejected - rejected0);
  EXPECT_EQ(t->rx_rejected - rejected0, 3);
  EXPECT_EQ(t->last_seq_received, seq0);
  for (int j = 0; j < 4; ++j) EXPECT_GT(t->duty_e4[j], 0) << "the corrupt command was not applied";
}

}  // namespace
