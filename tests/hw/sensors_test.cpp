// ICM-20948 driver against the register-level fake chip, and the Linux devices' errors when
// absent. (The pitch filter, boom speed and debouncer are sensing/'s: tests/sensing.)
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fake_devices.hpp"
#include "hw/gpio_input.hpp"
#include "hw/icm20948.hpp"
#include "hw/serial_port.hpp"

namespace stride::hw {
namespace {

using testing::FakeI2cBus;
using testing::FakeIcm20948;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = icm20948::kStandardGravity;

ImuConfig Config500dps4g() {
  ImuConfig c;
  c.name = "pelvis_imu";
  c.address = 0x69;
  c.gyro_range_dps = 500;
  c.accel_range_g = 4;
  c.gyro_dlpf = 3;
  c.accel_dlpf = 5;
  c.sample_rate_divider = 4;
  return c;
}

TEST(Icm20948, InitResetsWakesAndConfiguresBank2) {
  FakeIcm20948 chip;
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  Icm20948 imu(bus, Config500dps4g());
  imu.init();
  EXPECT_FALSE(chip.asleep());
  EXPECT_EQ(chip.reg(0, icm20948::kPwrMgmt1) & 0x07, 0x01) << "auto clock";
  EXPECT_EQ(chip.reg(0, icm20948::kPwrMgmt2), 0x00) << "accel and gyro enabled";
  // GYRO_CONFIG_1: DLPFCFG 3 in bits 5:3, FS_SEL 1 (500 dps) in bits 2:1, FCHOICE 1.
  EXPECT_EQ(chip.reg(2, icm20948::kGyroConfig1), (3 << 3) | (1 << 1) | 1);
  EXPECT_EQ(chip.reg(2, icm20948::kAccelConfig), (5 << 3) | (1 << 1) | 1);
  EXPECT_EQ(chip.reg(2, icm20948::kGyroSmplrtDiv), 4);
  EXPECT_EQ(chip.reg(2, icm20948::kAccelSmplrtDiv2), 4);
  EXPECT_EQ(chip.reg(2, icm20948::kAccelSmplrtDiv1), 0);
  EXPECT_EQ(chip.bank(), 0) << "left in bank 0 for the data reads";
  // The reset comes before any configuration (it would undo it).
  int reset_at = -1, first_bank2_write = -1;
  for (std::size_t i = 0; i < chip.writes.size(); ++i) {
    const auto& w = chip.writes[i];
    if (w.bank == 0 && w.reg == icm20948::kPwrMgmt1 && (w.value & 0x80)) reset_at = int(i);
    if (w.bank == 2 && w.reg != icm20948::kRegBankSel && first_bank2_write < 0) {
      first_bank2_write = int(i);
    }
  }
  ASSERT_GE(reset_at, 0);
  EXPECT_LT(reset_at, first_bank2_write);
}

TEST(Icm20948, ScalesEveryRangeToSiUnits) {
  for (int gi = 0; gi < 4; ++gi) {
    for (int ai = 0; ai < 4; ++ai) {
      FakeIcm20948 chip;
      FakeI2cBus bus;
      bus.attach(0x69, &chip);
      ImuConfig c = Config500dps4g();
      c.gyro_range_dps = icm20948::kGyroRangesDps[gi];
      c.accel_range_g = icm20948::kAccelRangesG[ai];
      Icm20948 imu(bus, c);
      imu.init();
      chip.set_motion({12.5, -40.0, 100.0}, {0.25, -0.5, 0.9});
      ImuSample s;
      ASSERT_TRUE(imu.read(s));
      const double gyro_lsb = 1.0 / (icm20948::kGyroLsbPerDps[gi]) * kDeg;
      const double accel_lsb = 1.0 / icm20948::kAccelLsbPerG[ai] * kG;
      EXPECT_NEAR(s.gyro_radps[0], 12.5 * kDeg, gyro_lsb) << c.gyro_range_dps;
      EXPECT_NEAR(s.gyro_radps[1], -40.0 * kDeg, gyro_lsb);
      EXPECT_NEAR(s.gyro_radps[2], 100.0 * kDeg, gyro_lsb);
      EXPECT_NEAR(s.accel_mps2[0], 0.25 * kG, accel_lsb) << c.accel_range_g;
      EXPECT_NEAR(s.accel_mps2[1], -0.5 * kG, accel_lsb);
      EXPECT_NEAR(s.accel_mps2[2], 0.9 * kG, accel_lsb);
    }
  }
}

TEST(Icm20948, MapsChipAxesToRobotAxes) {
  FakeIcm20948 chip;
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  ImuConfig c = Config500dps4g();
  c.axis_index = {1, 0, 2};  // robot x = -chip y, robot y = chip x, robot z = chip z
  c.axis_sign = {-1, 1, 1};
  Icm20948 imu(bus, c);
  imu.init();
  chip.set_motion({10.0, 20.0, 30.0}, {0.1, 0.2, 0.9});
  ImuSample s;
  ASSERT_TRUE(imu.read(s));
  EXPECT_NEAR(s.gyro_radps[0], -20.0 * kDeg, 1e-3);
  EXPECT_NEAR(s.gyro_radps[1], 10.0 * kDeg, 1e-3);
  EXPECT_NEAR(s.accel_mps2[0], -0.2 * kG, 1e-2);
}

TEST(Icm20948, CalibratesTheGyroBiasWhenStill) {
  FakeIcm20948 chip;
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  Icm20948 imu(bus, Config500dps4g());
  imu.init();
  chip.set_motion({0.8, -1.5, 0.3}, {0.0, 0.0, 1.0});
  const GyroCalibration cal = imu.calibrate_gyro_bias(50, 0.0, 0.01);
  EXPECT_EQ(cal.samples, 50);
  EXPECT_NEAR(cal.bias_radps[0], 0.8 * kDeg, 1e-3);
  EXPECT_NEAR(cal.bias_radps[1], -1.5 * kDeg, 1e-3);
  ImuSample s;
  ASSERT_TRUE(imu.read(s));
  for (double w : s.gyro_radps) EXPECT_NEAR(w, 0.0, 3e-4);
}

TEST(Icm20948, RefusesABiasMeasuredWhileMoving) {
  FakeIcm20948 chip;
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  Icm20948 imu(bus, Config500dps4g());
  imu.init();
  imu.set_gyro_bias({0.001, 0.002, 0.003});
  chip.set_motion({0.5, 0.5, 0.5}, {0.0, 0.0, 1.0});
  chip.wobble_dps = 5.0;
  EXPECT_THROW(imu.calibrate_gyro_bias(50, 0.0, 0.02), std::runtime_error);
  EXPECT_DOUBLE_EQ(imu.gyro_bias()[2], 0.003) << "previous bias kept";
}

TEST(Icm20948, AbsentChipNamesBusAndAddress) {
  FakeI2cBus bus("/dev/i2c-1");
  Icm20948 imu(bus, Config500dps4g());
  try {
    imu.init();
    FAIL();
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/dev/i2c-1"), std::string::npos) << m;
    EXPECT_NE(m.find("0x69"), std::string::npos) << m;
    EXPECT_NE(m.find("pelvis_imu"), std::string::npos) << m;
    EXPECT_NE(m.find("no device answers"), std::string::npos) << m;
  }
}

TEST(Icm20948, WrongChipIsNamed) {
  FakeIcm20948 chip(0x71);  // an MPU-9250 answers 0x71
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  Icm20948 imu(bus, Config500dps4g());
  try {
    imu.init();
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("WHO_AM_I reads 0x71, expected 0xEA"), std::string::npos)
        << e.what();
  }
}

TEST(Icm20948, ReadFailsCleanlyWhenTheBusFails) {
  FakeIcm20948 chip;
  FakeI2cBus bus;
  bus.attach(0x69, &chip);
  Icm20948 imu(bus, Config500dps4g());
  imu.init();
  bus.set_failing(true);
  ImuSample s;
  EXPECT_FALSE(imu.read(s));
  EXPECT_FALSE(imu.last_error().empty());
}

TEST(LinuxDevices, AbsentI2cBusAndGpioChipAreNamed) {
  try {
    LinuxI2cBus bus("/dev/i2c-97");
    FAIL() << "opened a bus that does not exist";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/i2c-97"), std::string::npos) << e.what();
  }
  try {
    open_gpiod_line({"gpiochip97", 16, "right foot", false, "pull_down"});
    FAIL() << "opened a chip that does not exist";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("gpiochip97 line 16 (right foot)"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace stride::hw
