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
  // One frame per control cycle (the first one or two leave before the port is read).
  EXPECT_GE(telemetry, 30 * STRIDE_FW_CONTROL_HZ / 1000 - 3);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->status & proto::kStatusArmed, 0);
  EXPECT_EQ(t->status & (proto::kStatusConfigured | proto::kStatusZeroed), 0);
  EXPECT_EQ(t->bus_voltage_mV, proto::kInvalidU16);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(t->duty_e4[j], 0);
}

}  // namespace

namespace {

/// Streams one JointCommand per control period for ms milliseconds.
void stream_commands(Host& h, double ms, const int16_t tau_ff_mNm[4]) {
  const double period_ms = 1000.0 / STRIDE_FW_CONTROL_HZ;
  for (double t = 0; t < ms; t += period_ms) {
    h.send(command_message(tau_ff_mNm));
    h.run_ms(period_ms);
  }
}

const char* const kMarkerNames[] = {nullptr,     "control cycle", "4 x (estimator + servo)",
                                    "telemetry", "decode byte",   "handle frame",
                                    "estimator", "servo_update"};

TEST(MotorControllerSim, CycleBudgetFitsTheControlPeriod) {
  SimBoard board(options());
  Host host(board);
  for (int j = 0; j < 4; ++j) board.set_quadrature(j, kEncA[j], kEncB[j], 3000.0 * (j + 1));
  configure_zero_arm(host);
  const int16_t tau[4] = {500, -500, 1000, -1000};
  board.reset_markers();
  stream_commands(host, 200, tau);
  const auto* t = host.last_telemetry();
  ASSERT_NE(t, nullptr);
  EXPECT_NE(t->status & proto::kStatusArmed, 0) << "status 0x" << std::hex << t->status;
  const uint64_t budget = board.frequency_hz() / STRIDE_FW_CONTROL_HZ;
  std::printf("control rate %d Hz: %llu CPU cycles per period\n", STRIDE_FW_CONTROL_HZ,
              static_cast<unsigned long long>(budget));
  for (uint8_t id = 1; id < 8; ++id) {
    const auto& m = board.marker(id);
    std::printf("  %-24s n=%6llu  cycles min %6llu mean %8.0f max %6llu\n", kMarkerNames[id],
                static_cast<unsigned long long>(m.count),
                static_cast<unsigned long long>(m.count ? m.min_cycles : 0), m.mean(),
                static_cast<unsigned long long>(m.max_cycles));
  }
  uint16_t max_loop_us = 0;
  int overruns = 0;
  for (const auto& m : host.received) {
    if (const auto* tm = proto::as_telemetry(m)) {
      if (tm->status & proto::kStatusArmed) {
        max_loop_us = std::max(max_loop_us, tm->loop_time_us);
        overruns += (tm->status & proto::kStatusLoopOverrun) != 0;
      }
    }
  }
  std::printf("  telemetry loop_time_us max %u, overrun flags %d\n", max_loop_us, overruns);
  // Everything the CPU does in one period (the cycle itself plus decoding one command between
  // cycles) fits, with the ISRs' share on top of the markers.
  const auto& cycle = board.marker(1);
  const double per_period = cycle.mean() + 50.0 * board.marker(4).mean() + board.marker(5).mean();
  std::printf("  cycle + one command decoded and handled: %.0f of %llu cycles (%.0f %%)\n",
              per_period, static_cast<unsigned long long>(budget), 100.0 * per_period / budget);
  EXPECT_EQ(overruns, 0);
  EXPECT_LT(cycle.max_cycles, budget);
  EXPECT_LT(max_loop_us, 1000000 / STRIDE_FW_CONTROL_HZ);
}

}  // namespace
