#include "sim/sensor_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensing/estimators.hpp"

namespace stride::sim {
namespace {

constexpr double kCpr = 1993.6;
constexpr double kStep_rad = 2.0 * std::numbers::pi / kCpr;
constexpr double kPhysicsDt_s = 0.0005;

// --- Encoder -------------------------------------------------------------------------------

TEST(EncoderModel, QuantizationStepIsTwoPiOverCpr) {
  const EncoderModel enc({.counts_per_rev = kCpr, .sample_period_s = 0.001});
  EXPECT_DOUBLE_EQ(enc.resolution_rad(), kStep_rad);
  EXPECT_NEAR(kStep_rad, 3.1517e-3, 1e-7);
  for (int k = -3000; k <= 3000; k += 7) {
    EXPECT_NEAR(enc.counts_to_rad(k + 1) - enc.counts_to_rad(k), kStep_rad, 2e-6) << k;
  }
}

TEST(EncoderModel, CountsFloorLikeACounter) {
  const EncoderModel enc({.counts_per_rev = kCpr, .sample_period_s = 0.001});
  EXPECT_EQ(enc.counts(0.0), 0);
  EXPECT_EQ(enc.counts(0.999 * kStep_rad), 0);
  EXPECT_EQ(enc.counts(1.001 * kStep_rad), 1);
  EXPECT_EQ(enc.counts(-1e-9), -1);
  EXPECT_EQ(enc.counts(-1.001 * kStep_rad), -2);
  EXPECT_EQ(enc.counts(2.0 * std::numbers::pi + 1e-9), 1993);  // 1993.6 cpr: no whole count
  EXPECT_EQ(enc.counts(std::nan("")), 0);
  // Quantized angle is never above the truth and within one step below it.
  for (double q = -2.5; q <= 2.5; q += 0.001234) {
    const double err = q - enc.quantized_rad(q);
    EXPECT_GE(err, -1e-6) << q;  // float counts_to_rad rounding
    EXPECT_LT(err, kStep_rad + 1e-6) << q;
  }
}

TEST(EncoderModel, ZeroOffsetShiftsTheCounterZero) {
  const EncoderModel enc(
      {.counts_per_rev = kCpr, .zero_offset_rad = 0.05, .sample_period_s = 0.001});
  EXPECT_EQ(enc.counts(0.05 + 1e-9), 0);
  EXPECT_EQ(enc.counts(0.05 - 1e-9), -1);
  EXPECT_NEAR(enc.quantized_rad(0.55), 0.5, kStep_rad);
}

TEST(EncoderModel, ExactWithoutNoiseAtCountBoundaries) {
  const EncoderModel enc({.counts_per_rev = kCpr, .sample_period_s = 0.001});
  for (int k = -500; k <= 500; ++k) {
    const double q = enc.counts_to_rad(k);
    EXPECT_EQ(enc.quantized_rad(enc.counts_to_rad(k) + 0.5 * kStep_rad), q) << k;
  }
}

TEST(EncoderModel, VelocityIsTheServoEstimatorAtTheFirmwareRate) {
  const EncoderParams params{
      .counts_per_rev = kCpr, .sample_period_s = 0.001, .velocity_cutoff_hz = 20.0};
  EncoderModel enc(params);
  const servo::EncoderConfig cfg{static_cast<float>(kCpr)};
  const servo::FixedVelocityParams fp = servo::fixed_velocity_derive({20.0f, 1}, cfg, 0.001f);
  servo::FixedVelocityEstimator ref{};
  const double v = 1.0;
  enc.reset(0.0, 0.0);
  servo::fixed_velocity_reset(ref, 0);
  int samples = 0;
  double sum = 0.0;
  const int n = 4000;  // 2 s of physics
  for (int i = 1; i <= n; ++i) {
    const double t = i * kPhysicsDt_s;
    const double q = v * t;
    const double before = enc.position_rad();
    enc.update(t, q);
    if (i % 2 == 0) {  // firmware samples every 1 ms = every second physics step
      ++samples;
      const std::int32_t c = enc.counts(q);
      ASSERT_EQ(enc.last_counts(), c) << i;
      servo::fixed_velocity_update(ref, fp, c, 1);
      // Exactly the firmware's integer estimate, in its telemetry unit (1e-3 rad/s).
      ASSERT_EQ(enc.velocity_mradps(), servo::fixed_velocity_mradps(ref)) << i;
      ASSERT_EQ(enc.velocity_radps(), servo::fixed_velocity_mradps(ref) * 1e-3) << i;
    } else {
      ASSERT_EQ(enc.position_rad(), before) << i;  // held between firmware samples
    }
    if (t > 1.0) sum += enc.velocity_radps();
  }
  EXPECT_EQ(samples, n / 2);
  EXPECT_NEAR(sum / (n / 2), v, 0.01);
}

TEST(EncoderModel, PeriodTheIntegerEstimatorCannotUseIsRefused) {
  try {
    EncoderModel enc({.counts_per_rev = kCpr, .sample_period_s = 0.0});
    FAIL() << "a zero sample period was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample period"), std::string::npos) << e.what();
  }
}

// --- Noise -----------------------------------------------------------------------------------

ImuTruth some_truth(int i) {
  ImuTruth t;
  t.pitch_rate_radps = -0.2 + 0.001 * i;
  t.accel_mps2 = {0.1 * i, 0.0, 9.81 - 0.01 * i};
  return t;
}

ImuNoiseParams noisy_imu() {
  return ImuNoiseParams{.gyro_bias_radps = -0.02,
                        .gyro_noise_std_radps = 0.01,
                        .accel_bias_mps2 = {0.05, -0.05, 0.1},
                        .accel_noise_std_mps2 = 0.08};
}

TEST(PelvisImuModel, ZeroNoiseIsExact) {
  PelvisImuModel imu(ImuNoiseParams{}, 42);
  for (int i = 0; i < 100; ++i) {
    const ImuTruth t = some_truth(i);
    const ImuReading r = imu.sample(t);
    EXPECT_EQ(r.pitch_rate_radps, t.pitch_rate_radps);
    EXPECT_EQ(r.accel_mps2, t.accel_mps2);
  }
}

TEST(PelvisImuModel, SameSeedIsBitIdenticalDifferentSeedDiffers) {
  PelvisImuModel a(noisy_imu(), 7), b(noisy_imu(), 7), c(noisy_imu(), 8);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const ImuReading ra = a.sample(some_truth(i));
    const ImuReading rb = b.sample(some_truth(i));
    const ImuReading rc = c.sample(some_truth(i));
    ASSERT_EQ(ra.pitch_rate_radps, rb.pitch_rate_radps);
    ASSERT_EQ(ra.accel_mps2, rb.accel_mps2);
    differ += ra.pitch_rate_radps != rc.pitch_rate_radps;
  }
  EXPECT_EQ(differ, 1000);
  // Reseeding restarts the sequence.
  a.reseed(7);
  PelvisImuModel fresh(noisy_imu(), 7);
  EXPECT_EQ(a.sample(some_truth(0)).pitch_rate_radps, fresh.sample(some_truth(0)).pitch_rate_radps);
}

TEST(PelvisImuModel, ChannelStreamsDoNotDependOnOtherChannelsNoise) {
  ImuNoiseParams gyro_only{};
  gyro_only.gyro_noise_std_radps = 0.01;
  ImuNoiseParams all = noisy_imu();
  all.gyro_bias_radps = 0.0;
  PelvisImuModel a(gyro_only, 3), b(all, 3);
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(a.sample(some_truth(i)).pitch_rate_radps, b.sample(some_truth(i)).pitch_rate_radps);
  }
}

struct Stats {
  double mean = 0.0;
  double std = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(x.size() - 1));
  return s;
}

TEST(PelvisImuModel, NoiseStatistics) {
  const ImuNoiseParams p = noisy_imu();
  PelvisImuModel imu(p, 12345);
  const int n = 200000;
  std::vector<double> gyro, ax, az;
  for (int i = 0; i < n; ++i) {
    const ImuReading r =
        imu.sample(ImuTruth{.pitch_rate_radps = 1.0, .accel_mps2 = {0.0, 0.0, 9.81}});
    gyro.push_back(r.pitch_rate_radps - 1.0);
    ax.push_back(r.accel_mps2[0]);
    az.push_back(r.accel_mps2[2] - 9.81);
  }
  auto check = [](const std::vector<double>& x, double bias, double sigma) {
    const Stats s = stats(x);
    EXPECT_NEAR(s.mean, bias, 5.0 * sigma / std::sqrt(static_cast<double>(x.size())));
    EXPECT_NEAR(s.std, sigma, 0.01 * sigma);  // ~6 sigma of the std estimate
  };
  check(gyro, p.gyro_bias_radps, p.gyro_noise_std_radps);
  check(ax, p.accel_bias_mps2[0], p.accel_noise_std_mps2);
  check(az, p.accel_bias_mps2[2], p.accel_noise_std_mps2);
  // Gaussian shape: ~68.3 % within one sigma.
  int inside = 0;
  for (double g : gyro) inside += std::fabs(g - p.gyro_bias_radps) < p.gyro_noise_std_radps;
  EXPECT_NEAR(inside / static_cast<double>(n), 0.6827, 0.005);
}

TEST(BoomImuModel, YawRateIsSpeedOverRadiusPlusBiasAndNoise) {
  BoomImuModel exact(BoomImuParams{.radius_m = 1.3}, 1);
  EXPECT_DOUBLE_EQ(exact.sample(0.26), 0.2);
  const BoomImuParams p{.radius_m = 1.3, .gyro_bias_radps = 0.003, .gyro_noise_std_radps = 0.02};
  BoomImuModel a(p, 99), b(p, 99), c(p, 100);
  std::vector<double> x;
  int differ = 0;
  for (int i = 0; i < 100000; ++i) {
    const double va = a.sample(0.26);
    ASSERT_EQ(va, b.sample(0.26));
    differ += va != c.sample(0.26);
    x.push_back(va - 0.2);
  }
  EXPECT_EQ(differ, 100000);
  const Stats s = stats(x);
  EXPECT_NEAR(s.mean, 0.003, 5.0 * 0.02 / std::sqrt(100000.0));
  EXPECT_NEAR(s.std, 0.02, 0.015 * 0.02);
  EXPECT_THROW(BoomImuModel(BoomImuParams{.radius_m = 0.0}, 1), std::invalid_argument);
}

// --- Contact switch --------------------------------------------------------------------------

TEST(ContactSwitchModel, ThresholdIsStrictAndWithoutBounceTheLineIsTheContact) {
  ContactSwitchModel sw({.threshold_N = 5.0}, 1);
  const double forces[] = {5.0, 5.0001, 4.9, std::nan(""), 20.0};
  const bool closed[] = {false, true, false, false, true};
  for (int i = 0; i < 5; ++i) {
    sw.update(i * kPhysicsDt_s, forces[i]);
    EXPECT_EQ(sw.closed(), closed[i]) << i;
    EXPECT_EQ(sw.read(i * kPhysicsDt_s), closed[i]) << i;
    // Read any time before the next update: the line is the contact, no bounce.
    EXPECT_EQ(sw.read((i + 0.99) * kPhysicsDt_s), closed[i]) << i;
  }
  EXPECT_THROW(ContactSwitchModel({.threshold_N = 1.0, .bounce_s = -1e-3}, 1),
               std::invalid_argument);
}

// A foot that lands and lifts every 50 ms (100 changes), the switch updated every physics step.
// Each change's line, read every microsecond from the update of the change to the next one:
// changes[i] counts its level changes within bounce_s (the first, the make or break itself,
// included), settled[i] says it held the contact from bounce_s on.
struct BounceTrace {
  std::vector<int> changes;
  std::vector<bool> settled;
  std::vector<bool> line;  // every microsecond, for comparing two seeds
};

BounceTrace TraceBounces(double bounce_s, std::uint64_t seed) {
  ContactSwitchModel sw({.threshold_N = 1.0, .bounce_s = bounce_s}, seed);
  BounceTrace tr;
  constexpr int kStepsPerPhase = 100;  // 50 ms
  bool level = false;
  for (int i = 0; i < 100 * kStepsPerPhase; ++i) {
    const double t0 = i * kPhysicsDt_s;
    const bool contact = (i / kStepsPerPhase) % 2 == 1;
    sw.update(t0, contact ? 10.0 : 0.0);
    if (i % kStepsPerPhase == 0 && i > 0) {
      tr.changes.push_back(0);
      tr.settled.push_back(true);
    }
    for (int us = 0; us < 500; ++us) {
      const double t = t0 + us * 1e-6;
      const bool now = sw.read(t);
      tr.line.push_back(now);
      if (!tr.changes.empty()) {
        const double since = t - sw.changed_at_s();
        if (since < bounce_s - 1e-12) {
          tr.changes.back() += now != level;
        } else if (now != contact) {
          tr.settled.back() = false;
        }
      }
      level = now;
    }
  }
  return tr;
}

TEST(ContactSwitchModel, TheLineChattersAfterEachMakeAndBreakAndSettlesAfterBounceS) {
  const BounceTrace tr = TraceBounces(0.002, 42);
  ASSERT_EQ(tr.changes.size(), 99u);
  for (std::size_t k = 0; k < tr.changes.size(); ++k) {
    // The make or break, then at least one bounce back and forth: 3 level changes or more.
    EXPECT_GE(tr.changes[k], 3) << "change " << k;
    EXPECT_LE(tr.changes[k], 1 + 2 * ContactSwitchModel::kMaxBounces) << "change " << k;
    EXPECT_TRUE(tr.settled[k]) << "change " << k;
  }
  // Not the same pattern every time: the gaps are random.
  EXPECT_GT(*std::max_element(tr.changes.begin(), tr.changes.end()),
            *std::min_element(tr.changes.begin(), tr.changes.end()));
}

TEST(ContactSwitchModel, BounceIsDeterministicPerSeed) {
  const BounceTrace a = TraceBounces(0.002, 7), b = TraceBounces(0.002, 7),
                    c = TraceBounces(0.002, 8);
  EXPECT_EQ(a.line, b.line);
  EXPECT_NE(a.line, c.line);
}

TEST(ContactSwitchModel, ZeroBounceIsACleanEdge) {
  const BounceTrace tr = TraceBounces(0.0, 42);
  ASSERT_EQ(tr.changes.size(), 99u);
  for (std::size_t k = 0; k < tr.line.size(); ++k) {
    const int step = static_cast<int>(k / 500);
    ASSERT_EQ(tr.line[k], (step / 100) % 2 == 1) << k;
  }
}

// As in the host: the back-end updates the switch every physics step and its debouncer reads the
// line once per 1 kHz control cycle. Counts the debouncer's reported changes.
int ReportedChanges(double bounce_s, double debounce_s, int& contact_changes, double& max_delay_s) {
  ContactSwitchModel sw({.threshold_N = 1.0, .bounce_s = bounce_s}, 3);
  sensing::Debouncer debouncer(debounce_s);
  int reported = 0;
  contact_changes = 0;
  max_delay_s = 0.0;
  bool last_state = false, last_contact = false, contact = false;
  double changed_at_s = 0.0;
  int phase = 0, phase_left = 60;
  for (int i = 0; i < 40000; ++i) {  // 20 s of physics; the contact changes every 30 to 57 ms
    const double t = (i + 1) * kPhysicsDt_s;
    if (--phase_left == 0 && i < 39900) {  // the last change has 50 ms to be reported
      contact = !contact;
      phase_left = 60 + (++phase * 37) % 55;
    }
    sw.update(t, contact ? 10.0 : 0.0);
    if (contact != last_contact) {
      ++contact_changes;
      changed_at_s = t;
      last_contact = contact;
    }
    if (i % 2 == 1) {  // a control cycle
      const bool state = debouncer.update(sw.read(t), t);
      if (state != last_state) {
        ++reported;
        max_delay_s = std::max(max_delay_s, t - changed_at_s);
        last_state = state;
      }
    }
  }
  return reported;
}

TEST(ContactSwitchModel, TheHostsDebouncerReportsEachContactChangeOnce) {
  int contact_changes = 0;
  double delay_s = 0.0;
  EXPECT_EQ(ReportedChanges(0.002, 0.004, contact_changes, delay_s), contact_changes);
  EXPECT_GT(contact_changes, 300);
  // At most bounce + debounce + one control cycle late.
  EXPECT_LE(delay_s, 0.002 + 0.004 + 0.001 + 1e-9);
  EXPECT_GE(delay_s, 0.004);
  // A debouncer shorter than the bounce lets chatter through: the check above can fail.
  EXPECT_GT(ReportedChanges(0.002, 0.0, contact_changes, delay_s), contact_changes);
}

// --- Constant errors of a run ---------------------------------------------------------------

SensorErrorSpread SomeSpread() {
  return {.encoder_zero_rad = 0.006,
          .pelvis_gyro_bias_radps = 3.5e-4,
          .pelvis_accel_bias_mps2 = {0.49, 0.49, 0.78},
          .boom_gyro_bias_radps = 3.5e-4};
}

std::vector<double> Flat(const SensorErrors& e) {
  std::vector<double> v(e.encoder_zero_rad.begin(), e.encoder_zero_rad.end());
  v.push_back(e.pelvis_gyro_bias_radps);
  v.insert(v.end(), e.pelvis_accel_bias_mps2.begin(), e.pelvis_accel_bias_mps2.end());
  v.push_back(e.boom_gyro_bias_radps);
  return v;
}

TEST(SensorErrors, SameSeedSameDrawsDifferentSeedsDiffer) {
  const std::vector<double> a = Flat(draw_sensor_errors(SomeSpread(), 11));
  EXPECT_EQ(a, Flat(draw_sensor_errors(SomeSpread(), 11)));
  const std::vector<double> b = Flat(draw_sensor_errors(SomeSpread(), 12));
  ASSERT_EQ(a.size(), 9u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_NE(a[k], 0.0) << k;
    EXPECT_NE(a[k], b[k]) << k;
  }
}

TEST(SensorErrors, EachIsSigmaTimesAStandardNormal) {
  const SensorErrorSpread sigma = SomeSpread();
  std::vector<double> zero, gyro, az;
  for (std::uint64_t seed = 0; seed < 20000; ++seed) {
    const SensorErrors e = draw_sensor_errors(sigma, seed);
    zero.push_back(e.encoder_zero_rad[2]);
    gyro.push_back(e.pelvis_gyro_bias_radps);
    az.push_back(e.pelvis_accel_bias_mps2[2]);
  }
  EXPECT_NEAR(stats(zero).std, 0.006, 0.03 * 0.006);
  EXPECT_NEAR(stats(gyro).std, 3.5e-4, 0.03 * 3.5e-4);
  EXPECT_NEAR(stats(az).std, 0.78, 0.03 * 0.78);
  EXPECT_NEAR(stats(az).mean, 0.0, 5.0 * 0.78 / std::sqrt(20000.0));
}

TEST(SensorErrors, ZeroSigmaIsExactlyZeroAndLeavesTheOthersAlone) {
  for (double v : Flat(draw_sensor_errors(SensorErrorSpread{}, 5))) EXPECT_EQ(v, 0.0);
  SensorErrorSpread no_encoders = SomeSpread();
  no_encoders.encoder_zero_rad = 0.0;
  const SensorErrors a = draw_sensor_errors(SomeSpread(), 5);
  const SensorErrors b = draw_sensor_errors(no_encoders, 5);
  for (double z : b.encoder_zero_rad) EXPECT_EQ(z, 0.0);
  EXPECT_EQ(a.pelvis_gyro_bias_radps, b.pelvis_gyro_bias_radps);
  EXPECT_EQ(a.pelvis_accel_bias_mps2, b.pelvis_accel_bias_mps2);
  EXPECT_EQ(a.boom_gyro_bias_radps, b.boom_gyro_bias_radps);
}

}  // namespace
}  // namespace stride::sim
