// Host tests of the motor-controller firmware's freestanding logic: the same headers main.cpp
// compiles for the ATmega2560.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "control/servo/safety.h"
#include "disturbance/dshot.h"
#include "disturbance/propeller.h"
#include "motor_controller/controller.h"
#include "motor_controller/pwm_duty.h"
#include "motor_controller/quadrature.h"
#include "motor_controller/ring_buffer.h"

namespace fw = stride::firmware;
namespace servo = stride::servo;
namespace proto = stride::protocol;

namespace {

// ---- Quadrature ----------------------------------------------------------------------------

// Forward Gray sequence AB: 00 -> 01 -> 11 -> 10.
const uint8_t kForward[4] = {0, 1, 3, 2};

TEST(Quadrature, FourCountsPerLineCycleBothDirections) {
  fw::QuadratureDecoder d;
  fw::quadrature_reset(d, 0);
  for (int cycle = 0; cycle < 10; ++cycle) {
    for (int i = 1; i <= 4; ++i) fw::quadrature_update(d, kForward[i % 4]);
  }
  EXPECT_EQ(d.count, 40);
  for (int cycle = 0; cycle < 15; ++cycle) {
    for (int i = 3; i >= 0; --i) fw::quadrature_update(d, kForward[i]);
  }
  EXPECT_EQ(d.count, 40 - 60);
  EXPECT_EQ(d.errors, 0);
}

TEST(Quadrature, NoChangeCountsZeroAndDoubleTransitionIsAnError) {
  fw::QuadratureDecoder d;
  fw::quadrature_reset(d, 1);
  fw::quadrature_update(d, 1);  // another pin on the same interrupt changed
  EXPECT_EQ(d.count, 0);
  fw::quadrature_update(d, 2);  // 01 -> 10: both channels changed, a missed edge
  EXPECT_EQ(d.count, 0);
  EXPECT_EQ(d.errors, 1);
  for (uint8_t prev = 0; prev < 4; ++prev) {
    for (uint8_t cur = 0; cur < 4; ++cur) {
      const int8_t inc = fw::kQuadratureTable[(prev << 2) | cur];
      const int8_t back = fw::kQuadratureTable[(cur << 2) | prev];
      EXPECT_EQ(inc, -back) << int(prev) << "->" << int(cur);  // reversing undoes a step
      if (prev == cur || fw::quadrature_is_error(prev, cur)) {
        EXPECT_EQ(inc, 0);
      }
    }
  }
}

TEST(Quadrature, OutputRevolutionIs1993Point6Counts) {
  // 28 counts per motor revolution (7 lines x 4 edges) x 71.2 gear ratio.
  fw::QuadratureDecoder d;
  fw::quadrature_reset(d, 0);
  for (int edge = 1; edge <= 28 * 712; ++edge) fw::quadrature_update(d, kForward[edge % 4]);
  EXPECT_EQ(d.count, 19936);  // ten output revolutions
  EXPECT_FLOAT_EQ(fw::default_config().encoder.counts_per_rev, 1993.6f);
}

// ---- PWM -------------------------------------------------------------------------------------

TEST(Pwm, TwentyKilohertzAndExactDutyScaling) {
  EXPECT_EQ(16000000 / (fw::kPwmTop + 1), 20000);
  fw::BridgeCommand c = fw::bridge_from_duty_e4(5000);
  EXPECT_EQ(c.high_clocks, 400);  // upstream's scaling would have asked for 2.55x this
  EXPECT_EQ(c.direction, 1);
  EXPECT_EQ(fw::pwm_compare_value(c.high_clocks), 399);  // high for OCR + 1 clocks
  c = fw::bridge_from_duty_e4(10000);
  EXPECT_EQ(c.high_clocks, 800);
  EXPECT_EQ(fw::pwm_compare_value(c.high_clocks), fw::kPwmTop);  // OCR = TOP: high all period
  c = fw::bridge_from_duty_e4(-2500);
  EXPECT_EQ(c.high_clocks, 200);
  EXPECT_EQ(c.direction, -1);
  EXPECT_EQ(fw::duty_e4(c), -2500);
  EXPECT_EQ(fw::bridge_from_duty_e4(-32768).high_clocks, 800);
  EXPECT_EQ(fw::bridge_from_duty_e4(32767).high_clocks, 800);
}

TEST(Pwm, ZeroDutyIsBrakeWithPwmHigh) {
  for (int16_t d : {0, 6, -6}) {  // below half a clock (6.25 units)
    const fw::BridgeCommand c = fw::bridge_from_duty_e4(d);
    EXPECT_EQ(c.direction, 0) << d;
    EXPECT_EQ(c.high_clocks, fw::kPwmPeriodClocks) << d;
    EXPECT_EQ(fw::duty_e4(c), 0);
  }
}

TEST(Pwm, IntegerDutyScalingIsRoundToNearestForEveryDuty) {
  for (int d = -10000; d <= 10000; ++d) {
    const fw::BridgeCommand c = fw::bridge_from_duty_e4(static_cast<int16_t>(d));
    const long want = std::lround(std::abs(d) * 800.0 / 10000.0);
    if (want == 0) {
      ASSERT_EQ(c.direction, 0) << d;
    } else {
      ASSERT_EQ(c.high_clocks, want) << d;
      ASSERT_EQ(c.direction, d < 0 ? -1 : 1) << d;
    }
  }
}

TEST(Pwm, TelemetryDutyIsTheAppliedDutyForEveryHighTime) {
  for (uint16_t h = 1; h <= fw::kPwmPeriodClocks; ++h) {
    for (int8_t dir : {-1, 1}) {
      const fw::BridgeCommand c = {h, dir};
      // The exact value 12.5 h rounded half away from zero (float h / 800 * 1e4 can miss ties).
      EXPECT_EQ(fw::duty_e4(c), dir * ((25 * h + 1) / 2)) << h;
      // Quantisation: the reported duty maps back to the same high time.
      EXPECT_EQ(fw::bridge_from_duty_e4(fw::duty_e4(c)).high_clocks, h);
    }
  }
}

// ---- Ring buffer -----------------------------------------------------------------------------

TEST(Ring, HoldsTwoHundredFiftyFiveBytesAndWraps) {
  static fw::ByteRing r = {};
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 255; ++i) EXPECT_TRUE(fw::ring_push(r, static_cast<uint8_t>(i + round)));
    EXPECT_FALSE(fw::ring_push(r, 0xAA));  // full: dropped (the ISR flags an overflow)
    EXPECT_EQ(fw::ring_size(r), 255);
    uint8_t b = 0;
    for (int i = 0; i < 255; ++i) {
      ASSERT_TRUE(fw::ring_pop(r, b));
      EXPECT_EQ(b, static_cast<uint8_t>(i + round));
    }
    EXPECT_FALSE(fw::ring_pop(r, b));
  }
}

// ---- Safety ----------------------------------------------------------------------------------

TEST(Safety, StartsDisarmedAndArmNeedsPermission) {
  servo::Safety s;
  servo::safety_init(s);
  EXPECT_FALSE(servo::safety_enabled(s));
  EXPECT_FALSE(servo::safety_arm(s, 5, false));
  EXPECT_FALSE(servo::safety_enabled(s));
  EXPECT_TRUE(servo::safety_arm(s, 5, true));
  EXPECT_TRUE(servo::safety_enabled(s));
  servo::safety_disarm(s);
  EXPECT_FALSE(servo::safety_enabled(s));
  EXPECT_EQ(s.fault, 0);
}

TEST(Safety, WatchdogFiresExactlyAtTheTimeout) {
  servo::Safety s;
  servo::safety_init(s);
  EXPECT_EQ(s.timeout_ms, 50);
  servo::safety_arm(s, 1000, true);
  servo::safety_command(s, 1010);
  servo::safety_tick(s, 1059);  // 49 ms without a command
  EXPECT_TRUE(servo::safety_enabled(s));
  servo::safety_tick(s, 1060);  // 50 ms
  EXPECT_FALSE(servo::safety_enabled(s));
  EXPECT_EQ(s.fault, servo::kFaultWatchdog);
  // Latched: a command alone does not clear it, only Arm does.
  servo::safety_command(s, 1061);
  servo::safety_tick(s, 1061);
  EXPECT_FALSE(servo::safety_enabled(s));
  servo::safety_arm(s, 1062, true);
  EXPECT_TRUE(servo::safety_enabled(s));
  EXPECT_EQ(s.fault, 0);
}

TEST(Safety, ArmStartsAFreshWatchdogWindow) {
  servo::Safety s;
  servo::safety_init(s);
  s.timeout_ms = 20;
  servo::safety_command(s, 0);  // before arming
  servo::safety_arm(s, 500, true);
  servo::safety_tick(s, 519);
  EXPECT_TRUE(servo::safety_enabled(s));
  servo::safety_tick(s, 520);  // no command since the Arm
  EXPECT_FALSE(servo::safety_enabled(s));
}

TEST(Safety, WatchdogIdleWhileDisarmedAndSurvivesTickWrap) {
  servo::Safety s;
  servo::safety_init(s);
  servo::safety_tick(s, 1000000);
  EXPECT_EQ(s.fault, 0);
  servo::safety_fault(s, servo::kFaultInvalidCommand);  // disarmed: nothing to latch
  EXPECT_EQ(s.fault, 0);
  servo::safety_arm(s, 0xFFFFFFF0u, true);
  servo::safety_tick(s, 0x0000001Fu);  // 47 ms later, across the wrap
  EXPECT_TRUE(servo::safety_enabled(s));
  servo::safety_tick(s, 0x00000022u);  // 50 ms
  EXPECT_FALSE(servo::safety_enabled(s));
}

// ---- Controller: the firmware's cycle ----------------------------------------------------------

proto::ConfigMsg valid_config() {
  proto::ConfigMsg m = {};
  m.watchdog_timeout_ms = 50;
  m.velocity_window_samples = 2;
  m.velocity_cutoff_hz = 100.0f;
  m.encoder_counts_per_rev = 1993.6f;
  m.motor = {1.3043f, 0.99772f / 71.2f, 1.3271f / 71.2f, 71.2f, 12.0f};
  for (auto& j : m.joint) j = {-1.7f, 2.2f, 5.0f, 1.0f, 0.2f};
  return m;
}

proto::Message message(uint8_t type, uint16_t seq) {
  proto::Message m = {};
  m.type = type;
  m.seq = seq;
  return m;
}

proto::Message config_message(const proto::ConfigMsg& c, uint16_t seq) {
  proto::Message m = message(proto::kMsgConfig, seq);
  m.body.config = c;
  return m;
}

proto::Message command_message(uint8_t mode, int16_t tau_ff_mNm, uint16_t seq) {
  proto::Message m = message(proto::kMsgJointCommand, seq);
  m.body.joint_command.mode = mode;
  for (auto& j : m.body.joint_command.joint) j = {0, 0, 0, 0, tau_ff_mNm};
  return m;
}

proto::Message zero_message(uint16_t seq) {
  proto::Message m = message(proto::kMsgSetZero, seq);
  m.body.set_zero.joint_mask = 0x0F;
  return m;
}

class ControllerTest : public ::testing::Test {
 protected:
  void SetUp() override { fw::controller_init(c_); }
  void handle(const proto::Message& m) { fw::controller_handle(c_, m, now_, counts_); }
  void cycle() { fw::controller_cycle(c_, counts_, now_, 1, std::nanf("")); }
  void advance(uint32_t ms) { now_ += ms; }
  proto::TelemetryMsg telemetry() {
    proto::TelemetryMsg t;
    fw::controller_telemetry(c_, 123, 7, 0, t);
    return t;
  }
  void bring_up() {
    handle(config_message(valid_config(), 1));
    handle(zero_message(2));
    handle(message(proto::kMsgArm, 3));
  }
  bool braked() const {
    for (const auto& b : c_.bridge) {
      if (b.direction != 0 || b.high_clocks != fw::kPwmPeriodClocks) return false;
    }
    return true;
  }

  fw::Controller c_;
  uint32_t now_ = 100;
  int32_t counts_[4] = {0, 0, 0, 0};
};

TEST_F(ControllerTest, PowerOnIsDisarmedBrakedAndUnconfigured) {
  cycle();
  EXPECT_TRUE(braked());
  const auto t = telemetry();
  EXPECT_EQ(t.status & (proto::kStatusArmed | proto::kStatusConfigured | proto::kStatusZeroed), 0);
  EXPECT_EQ(t.bus_voltage_mV, proto::kInvalidU16);  // not measured
  EXPECT_EQ(t.loop_time_us, 123);
  EXPECT_EQ(t.rx_rejected, 7);
  // Default limits allow no torque at all.
  for (const auto& l : fw::default_config().limits) EXPECT_EQ(l.duty_max, 0.0f);
}

TEST_F(ControllerTest, ArmRefusedUntilConfiguredAndZeroed) {
  handle(message(proto::kMsgArm, 1));
  EXPECT_FALSE(servo::safety_enabled(c_.safety));
  handle(config_message(valid_config(), 2));
  handle(message(proto::kMsgArm, 3));
  EXPECT_FALSE(servo::safety_enabled(c_.safety));
  handle(zero_message(4));
  handle(message(proto::kMsgArm, 5));
  EXPECT_TRUE(servo::safety_enabled(c_.safety));
  EXPECT_EQ(c_.last_seq_received, 5);
  cycle();
  const auto t = telemetry();
  EXPECT_EQ(t.status & proto::kStatusArmed, proto::kStatusArmed);
  EXPECT_EQ(t.status & proto::kStatusConfigured, proto::kStatusConfigured);
  EXPECT_EQ(t.status & proto::kStatusZeroed, proto::kStatusZeroed);
  EXPECT_EQ(t.last_seq_received, 5);
}

TEST_F(ControllerTest, CommandDrivesThenWatchdogBrakesAndLatches) {
  bring_up();
  cycle();
  EXPECT_TRUE(braked());                                    // armed, but no command since the Arm
  handle(command_message(proto::kCommandActive, 1000, 4));  // 1 N m feed-forward
  advance(5);
  cycle();
  EXPECT_FALSE(braked());
  for (const auto& b : c_.bridge) EXPECT_EQ(b.direction, 1);
  // Exactly at the 50 ms timeout after the last command: brake, watchdog and fault latched.
  advance(44);
  cycle();
  EXPECT_FALSE(braked());
  advance(1);
  cycle();
  EXPECT_TRUE(braked());
  auto t = telemetry();
  EXPECT_EQ(t.status & proto::kStatusWatchdog, proto::kStatusWatchdog);
  EXPECT_EQ(t.status & proto::kStatusFaultLatched, proto::kStatusFaultLatched);
  EXPECT_EQ(t.status & proto::kStatusArmed, 0);
  for (int16_t d : t.duty_e4) EXPECT_EQ(d, 0);
  // Commands alone do not re-enable; Arm does, and the old command is not replayed.
  handle(command_message(proto::kCommandActive, 1000, 5));
  cycle();
  EXPECT_TRUE(braked());
  handle(message(proto::kMsgArm, 6));
  cycle();
  EXPECT_TRUE(braked());
  t = telemetry();
  EXPECT_EQ(t.status & proto::kStatusFaultLatched, 0);
  EXPECT_EQ(t.status & proto::kStatusArmed, proto::kStatusArmed);
}

TEST_F(ControllerTest, ConfiguredWatchdogTimeout) {
  auto cfg = valid_config();
  cfg.watchdog_timeout_ms = 10;
  handle(config_message(cfg, 1));
  handle(zero_message(2));
  handle(message(proto::kMsgArm, 3));
  handle(command_message(proto::kCommandActive, 1000, 4));
  advance(9);
  cycle();
  EXPECT_FALSE(braked());
  advance(1);
  cycle();
  EXPECT_TRUE(braked());
}

TEST_F(ControllerTest, DisarmBrakesWithoutFault) {
  bring_up();
  handle(command_message(proto::kCommandActive, 1000, 4));
  cycle();
  EXPECT_FALSE(braked());
  handle(message(proto::kMsgDisarm, 5));
  cycle();
  EXPECT_TRUE(braked());
  EXPECT_EQ(telemetry().status & (proto::kStatusFaultLatched | proto::kStatusArmed), 0);
}

TEST_F(ControllerTest, ServoInvalidInputLatchesAFault) {
  bring_up();
  handle(command_message(proto::kCommandActive, 1000, 4));
  // A measured bus of 4 V: undervoltage latches while armed.
  fw::controller_cycle(c_, counts_, now_, 1, 4.0f);
  EXPECT_TRUE(braked());
  const auto t = telemetry();
  EXPECT_EQ(t.status & proto::kStatusBusUndervoltage, proto::kStatusBusUndervoltage);
  EXPECT_EQ(t.status & proto::kStatusFaultLatched, proto::kStatusFaultLatched);
  EXPECT_EQ(t.bus_voltage_mV, 4000);
}

TEST_F(ControllerTest, ConfigRangeChecksAndNoChangeWhileArmed) {
  auto bad = valid_config();
  bad.joint[2].q_min_rad = 3.0f;  // above q_max
  handle(config_message(bad, 1));
  cycle();
  EXPECT_EQ(telemetry().status & (proto::kStatusConfigRejected | proto::kStatusConfigured),
            proto::kStatusConfigRejected);
  bad = valid_config();
  bad.velocity_window_samples = 0;
  handle(config_message(bad, 2));
  EXPECT_EQ(c_.configured, 0);
  bad = valid_config();
  bad.joint[0].duty_max = 1.5f;
  handle(config_message(bad, 3));
  EXPECT_EQ(c_.configured, 0);
  bring_up();
  EXPECT_EQ(telemetry().status & proto::kStatusConfigRejected, 0);
  handle(config_message(valid_config(), 9));  // armed: refused
  EXPECT_EQ(telemetry().status & proto::kStatusConfigRejected, proto::kStatusConfigRejected);
}

TEST_F(ControllerTest, SetZeroOffsetsAndInversion) {
  auto cfg = valid_config();
  cfg.encoder_invert_mask = 0x2;
  cfg.motor_invert_mask = 0x8;
  handle(config_message(cfg, 1));
  counts_[0] = 5000;
  counts_[1] = 5000;
  proto::Message z = zero_message(2);
  z.body.set_zero.angle_100urad[0] = 10000;  // the current pose reads 1 rad
  z.body.set_zero.angle_100urad[1] = 10000;
  handle(z);
  const float counts_per_rad = 1993.6f / (2.0f * stride::servo::kPi);
  EXPECT_EQ(c_.offset_counts[0], 5000 - std::lround(counts_per_rad));
  EXPECT_EQ(c_.offset_counts[1], -5000 - std::lround(counts_per_rad));
  // Telemetry keeps the raw counts (before offset and inversion).
  cycle();
  EXPECT_EQ(telemetry().encoder_counts[1], 5000);
  // Motor inversion flips the bridge direction of joint 3 only.
  handle(message(proto::kMsgArm, 3));
  handle(command_message(proto::kCommandActive, 1000, 4));
  cycle();
  EXPECT_EQ(c_.bridge[0].direction, 1);
  EXPECT_EQ(c_.bridge[3].direction, -1);
  // SetZero is refused while armed.
  const int32_t before = c_.offset_counts[0];
  counts_[0] = 0;
  handle(zero_message(5));
  EXPECT_EQ(c_.offset_counts[0], before);
}

TEST_F(ControllerTest, VelocityFromCountsAndTelemetryRoundTrip) {
  handle(config_message(valid_config(), 1));
  handle(zero_message(2));
  cycle();
  // 2 counts per control cycle (1 ms at 1 kHz: 2000 counts/s = 6.303 rad/s).
  for (int k = 0; k < 50; ++k) {
    for (auto& n : counts_) n += 2;
    advance(fw::kTicksPerCycle);
    cycle();
  }
  const float expected = 2.0f / fw::kControlPeriodS * 2.0f * stride::servo::kPi / 1993.6f;
  EXPECT_NEAR(c_.velocity_mradps[0] * 1e-3f, expected, 1e-3f);
  const auto t = telemetry();
  uint8_t buf[proto::kMaxFrameBytes];
  const uint16_t n = proto::encode_telemetry(t, 42, buf, sizeof buf);
  ASSERT_EQ(n, proto::frame_size(proto::kMsgTelemetry));
  proto::Decoder d = {};
  proto::DecodeResult r = proto::kDecodePending;
  for (uint16_t i = 0; i < n; ++i) r = proto::decoder_push(d, buf[i]);
  ASSERT_EQ(r, proto::kDecodeAccepted);
  const proto::TelemetryMsg* back = proto::as_telemetry(d.msg);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->encoder_counts[0], 100);
  EXPECT_EQ(back->velocity_mradps[0], std::lround(expected * 1000.0f));
}

}  // namespace

// ---- Propeller firmware (firmware/disturbance)
// ---------------------------------------------------

namespace {

namespace dist = stride::firmware;

proto::PropellerConfigMsg prop_config() {
  proto::PropellerConfigMsg m = {};
  m.points = 3;
  m.throttle[0] = 48;
  m.throttle[1] = 1048;
  m.throttle[2] = 2047;
  m.thrust_N[0] = 0.0f;
  m.thrust_N[1] = 2.0f;
  m.thrust_N[2] = 10.0f;
  m.ramp_N_per_s = 10.0f;
  m.failsafe_ms = 100;
  return m;
}

proto::Message prop_message(uint8_t type, uint16_t seq) {
  proto::Message m = {};
  m.type = type;
  m.seq = seq;
  return m;
}

TEST(Dshot, FrameChecksumAndBitValues) {
  // The checksum from the DShot definition, computed here independently of dshot.h.
  for (uint16_t v : {0, 48, 1046, 2047}) {
    const uint16_t f = dist::dshot_frame(v, false);
    const uint16_t payload = static_cast<uint16_t>(v << 1);
    const uint16_t crc = (payload ^ (payload >> 4) ^ (payload >> 8)) & 0xF;
    EXPECT_EQ(f, static_cast<uint16_t>((payload << 4) | crc)) << v;
    uint16_t back = 0;
    bool tel = true;
    EXPECT_TRUE(dist::dshot_parse(f, back, tel));
    EXPECT_EQ(back, v);
    EXPECT_FALSE(tel);
    EXPECT_FALSE(dist::dshot_parse(static_cast<uint16_t>(f ^ 0x0100), back, tel));
  }
  EXPECT_EQ(dist::dshot_frame(5000, false), dist::dshot_frame(2047, false));
  uint8_t mid[16];
  dist::dshot_mid_values(0x8001, 0x01, 0x0003, 0x02, 0x40, mid);
  EXPECT_EQ(mid[0], 0x41);   // frame0 bit 15
  EXPECT_EQ(mid[14], 0x42);  // frame1 bit 1
  EXPECT_EQ(mid[15], 0x43);  // both bit 0
  EXPECT_EQ(mid[7], 0x40);
}

TEST(Propeller, ThrustToThrottleThroughTheCurve) {
  const auto c = prop_config();
  EXPECT_EQ(dist::thrust_to_throttle(c, 0.0f), 0);  // motor stop
  EXPECT_EQ(dist::thrust_to_throttle(c, -1.0f), 0);
  EXPECT_EQ(dist::thrust_to_throttle(c, 2.0f), 1048);
  EXPECT_EQ(dist::thrust_to_throttle(c, 1.0f), 548);
  EXPECT_EQ(dist::thrust_to_throttle(c, 6.0f), 1548);  // 1048 + 999 * 4 / 8 = 1547.5 -> up
  EXPECT_EQ(dist::thrust_to_throttle(c, 10.0f), 2047);
  EXPECT_EQ(dist::thrust_to_throttle(c, 50.0f), 2047);
  EXPECT_EQ(dist::thrust_to_throttle(c, 1e-6f), 49);
}

TEST(Propeller, ConfigRangeChecks) {
  EXPECT_TRUE(dist::propeller_config_ok(prop_config()));
  auto m = prop_config();
  m.points = 1;
  EXPECT_FALSE(dist::propeller_config_ok(m));
  m = prop_config();
  m.throttle[1] = 48;  // not increasing
  EXPECT_FALSE(dist::propeller_config_ok(m));
  m = prop_config();
  m.thrust_N[2] = 1.0f;  // decreasing
  EXPECT_FALSE(dist::propeller_config_ok(m));
  m = prop_config();
  m.failsafe_ms = 101;  // the 100 ms bound cannot be widened
  EXPECT_FALSE(dist::propeller_config_ok(m));
  m = prop_config();
  m.ramp_N_per_s = 0.0f;
  EXPECT_FALSE(dist::propeller_config_ok(m));
  m = prop_config();
  m.throttle[0] = 47;
  EXPECT_FALSE(dist::propeller_config_ok(m));
}

TEST(Propeller, ArmRampFailsafe) {
  dist::PropellerController c;
  dist::propeller_init(c);
  proto::Message arm = prop_message(proto::kMsgArm, 1);
  dist::propeller_handle(c, arm, 0);
  EXPECT_FALSE(c.armed) << "Arm needs a Config";
  proto::Message cfg = prop_message(proto::kMsgPropellerConfig, 2);
  cfg.body.propeller_config = prop_config();
  dist::propeller_handle(c, cfg, 0);
  proto::Message cmd = prop_message(proto::kMsgPropellerCommand, 3);
  cmd.body.propeller_command.thrust_mN[0] = 2000;
  cmd.body.propeller_command.thrust_mN[1] = 30000;  // above the curve: clamped to 10 N
  dist::propeller_handle(c, cmd, 0);
  dist::propeller_tick(c, 1, 1e-3f);
  EXPECT_EQ(c.throttle[0], 0) << "a command while disarmed is dropped";
  dist::propeller_handle(c, arm, 10);
  ASSERT_TRUE(c.armed);
  dist::propeller_handle(c, cmd, 10);
  EXPECT_FLOAT_EQ(c.target_N[1], 10.0f);
  // 10 N/s: 0.01 N per 1 ms tick.
  for (uint32_t t = 11; t <= 60; ++t) dist::propeller_tick(c, t, 1e-3f);
  EXPECT_NEAR(c.thrust_N[0], 0.5f, 1e-4f);
  EXPECT_NEAR(c.thrust_N[1], 0.5f, 1e-4f);
  for (uint32_t t = 61; t <= 109; ++t) dist::propeller_tick(c, t, 1e-3f);
  EXPECT_TRUE(c.armed) << "99 ms without a command: still running";
  dist::propeller_tick(c, 110, 1e-3f);
  EXPECT_FALSE(c.armed);
  EXPECT_TRUE(c.failsafe);
  EXPECT_EQ(c.throttle[0], 0);
  EXPECT_EQ(c.throttle[1], 0);
  proto::PropellerConfigMsg refused = prop_config();
  cfg.body.propeller_config = refused;
  dist::propeller_handle(c, arm, 200);
  dist::propeller_handle(c, cfg, 200);
  EXPECT_TRUE(c.config_rejected) << "Config refused while armed";
}

}  // namespace
