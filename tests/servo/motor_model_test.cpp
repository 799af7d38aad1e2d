#include "control/servo/motor_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace stride::servo {
namespace {

// goBILDA 5203 Yellow Jacket 71.2:1 datasheet (test fixture only; the real values live in
// config/robot/stride.yaml): 12 V, 84 rpm no-load, 0.25 A no-load, 9.179 N m stall, 9.2 A stall.
constexpr double kRatedV = 12.0;
constexpr double kNoLoadSpeed_radps = 84.0 * 2.0 * std::numbers::pi / 60.0;
constexpr double kNoLoadCurrent_A = 0.25;
constexpr double kStallTorque_Nm = 9.179;
constexpr double kStallCurrent_A = 9.2;
constexpr double kGearRatio = 71.2;
constexpr double kR_ohm = kRatedV / kStallCurrent_A;               // 1.3043
constexpr double kKtN_NmPerA = kStallTorque_Nm / kStallCurrent_A;  // 0.9977
constexpr double kKeN_VsPerRad = (kRatedV - kNoLoadCurrent_A * kR_ohm) / kNoLoadSpeed_radps;

MotorParams gobilda5203() {
  return MotorParams{static_cast<float>(kR_ohm), static_cast<float>(kKtN_NmPerA / kGearRatio),
                     static_cast<float>(kKeN_VsPerRad / kGearRatio), static_cast<float>(kGearRatio),
                     static_cast<float>(kRatedV)};
}

TEST(MotorModel, DerivedDatasheetConstants) {
  EXPECT_NEAR(kR_ohm, 1.3043, 1e-4);
  EXPECT_NEAR(kKtN_NmPerA, 0.9977, 1e-4);
  EXPECT_NEAR(kKeN_VsPerRad, 1.327, 1e-3);
  EXPECT_TRUE(motor_params_valid(gobilda5203()));
}

TEST(MotorModel, VoltageToTorqueInvertsTorqueToVoltage) {
  const MotorParams p = gobilda5203();
  for (float tau = -9.0f; tau <= 9.0f; tau += 0.75f) {
    for (float omega = -9.0f; omega <= 9.0f; omega += 1.5f) {
      const float v = torque_to_voltage(p, tau, omega);
      EXPECT_NEAR(voltage_to_torque(p, v, omega), tau, 2e-5f * (1.0f + std::fabs(v)))
          << "tau " << tau << " omega " << omega;
    }
  }
}

TEST(MotorModel, StallAtRatedVoltage) {
  const MotorParams p = gobilda5203();
  EXPECT_NEAR(voltage_to_torque(p, 12.0f, 0.0f), kStallTorque_Nm, 1e-4);
  EXPECT_NEAR(current_A(p, 12.0f, 0.0f), kStallCurrent_A, 1e-4);
  EXPECT_NEAR(torque_to_voltage(p, static_cast<float>(kStallTorque_Nm), 0.0f), 12.0f, 1e-4);
}

TEST(MotorModel, NoLoadPointDrawsNoLoadCurrent) {
  // At the rated no-load speed the model draws the no-load current; the torque it then makes is
  // what the gearbox friction absorbs at no load (k_t N * 0.25 A ~ 0.249 N m), not zero.
  const MotorParams p = gobilda5203();
  const auto w = static_cast<float>(kNoLoadSpeed_radps);
  EXPECT_NEAR(current_A(p, 12.0f, w), kNoLoadCurrent_A, 1e-4);
  EXPECT_NEAR(voltage_to_torque(p, 12.0f, w), kKtN_NmPerA * kNoLoadCurrent_A, 1e-4);
  // Zero torque (ideal, frictionless) speed is a little above the rated no-load speed.
  const double w_free = kRatedV / kKeN_VsPerRad;
  EXPECT_NEAR(voltage_to_torque(p, 12.0f, static_cast<float>(w_free)), 0.0, 1e-4);
  EXPECT_GT(w_free, kNoLoadSpeed_radps);
  EXPECT_LT(w_free, 1.03 * kNoLoadSpeed_radps);
}

TEST(MotorModel, DampingAndGainSplitTheTorque) {
  const MotorParams p = gobilda5203();
  const float b = back_emf_damping_Nms_per_rad(p);
  const float g = voltage_gain_Nm_per_V(p);
  EXPECT_NEAR(b, kKtN_NmPerA * kKeN_VsPerRad / kR_ohm, 1e-5);  // ~1.015 N m s/rad
  EXPECT_NEAR(b, 1.015, 1e-3);
  EXPECT_NEAR(g, kKtN_NmPerA / kR_ohm, 1e-6);  // ~0.765 N m/V
  for (float v = -12.0f; v <= 12.0f; v += 3.0f) {
    for (float w = -8.0f; w <= 8.0f; w += 2.0f) {
      EXPECT_NEAR(voltage_to_torque(p, v, w), g * v - b * w, 1e-5f);
    }
  }
}

TEST(MotorModel, ParamsValidity) {
  MotorParams p = gobilda5203();
  p.resistance_ohm = 0.0f;
  EXPECT_FALSE(motor_params_valid(p));
  p = gobilda5203();
  p.gear_ratio = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(motor_params_valid(p));
  p = gobilda5203();
  p.voltage_limit_V = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(motor_params_valid(p));
  p = gobilda5203();
  p.back_emf_constant_Vs_per_rad = -1.0f;
  EXPECT_FALSE(motor_params_valid(p));
}

TEST(MotorModel, FloatHelpers) {
  EXPECT_TRUE(is_finite(0.0f));
  EXPECT_TRUE(is_finite(-3.4e38f));
  EXPECT_TRUE(is_finite(std::numeric_limits<float>::denorm_min()));
  EXPECT_FALSE(is_finite(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(is_finite(-std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(is_finite(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(is_finite(-std::numeric_limits<float>::infinity()));
  EXPECT_EQ(abs_f(-2.5f), 2.5f);
  EXPECT_EQ(clamp_f(5.0f, -1.0f, 1.0f), 1.0f);
  EXPECT_EQ(clamp_f(-5.0f, -1.0f, 1.0f), -1.0f);
  EXPECT_EQ(clamp_f(0.5f, -1.0f, 1.0f), 0.5f);
}

}  // namespace
}  // namespace stride::servo
