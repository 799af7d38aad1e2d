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
  ContactSwitchModel sw({.threshold_N = 5.0});
  const double forces[] = {5.0, 5.0001, 4.9, std::nan(""), 20.0};
  const bool closed[] = {false, true, false, false, true};
  for (int i = 0; i < 5; ++i) {
    sw.update(i * kPhysicsDt_s, forces[i]);
    EXPECT_EQ(sw.closed(), closed[i]) << i;
    EXPECT_EQ(sw.read(i * kPhysicsDt_s), closed[i]) << i;
  }
}

}  // namespace
}  // namespace stride::sim
