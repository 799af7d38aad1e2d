// SerialPort over a pty pair and ProtocolClient against the fake Arduino (the firmware's own
// logic on a pty): raw mode, every byte value, timeouts, exclusivity, errors naming the device,
// reconnect without re-zeroing, and the link statistics under injected corruption and loss.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "fake_arduino.hpp"
#include "hw/protocol_client.hpp"
#include "hw/serial_port.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using testing::FakeArduino;
using testing::FakeArduinoOptions;

fs::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::temp_directory_path() / "stride_hw_test" / info->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Pty {
  int master = -1, slave = -1;
  std::string name;
  Pty() {
    char n[128];
    EXPECT_EQ(openpty(&master, &slave, n, nullptr, nullptr), 0);
    name = n;
  }
  ~Pty() {
    if (master >= 0) close(master);
    if (slave >= 0) close(slave);
  }
};

TEST(SerialPort, ConfiguresRawModeAtOneMegabaudWithoutHangupOnClose) {
  Pty pty;
  SerialPort port;
  port.open({pty.name, 1000000, true});
  termios t{};
  ASSERT_EQ(tcgetattr(port.fd(), &t), 0);
  EXPECT_EQ(cfgetospeed(&t), static_cast<speed_t>(B1000000));
  EXPECT_EQ(cfgetispeed(&t), static_cast<speed_t>(B1000000));
  EXPECT_EQ(t.c_lflag & (ECHO | ICANON | ISIG), 0u);
  EXPECT_EQ(t.c_iflag & (ICRNL | IXON | ISTRIP), 0u);
  EXPECT_EQ(t.c_oflag & OPOST, 0u);
  EXPECT_EQ(t.c_cflag & HUPCL, 0u) << "closing would drop DTR and reset the Mega";
  EXPECT_EQ(t.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_NE(t.c_cflag & CLOCAL, 0u);
}

TEST(SerialPort, NonStandardBaudGoesThroughTermios2) {
  Pty pty;
  SerialPort port;
  EXPECT_NO_THROW(port.open({pty.name, 250000, true}));
  EXPECT_EQ(set_tty_baud(port.fd(), 123456), 0);
}

TEST(SerialPort, CarriesEveryByteValueBothWays) {
  Pty pty;
  termios raw{};
  cfmakeraw(&raw);
  tcsetattr(pty.master, TCSANOW, &raw);
  SerialPort port;
  port.open({pty.name, 1000000, true});
  std::uint8_t all[256];
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(i);
  ASSERT_TRUE(port.write_all(all, sizeof all, 100000));
  std::uint8_t got[256];
  std::size_t n = 0;
  while (n < sizeof got) {
    const ssize_t r = read(pty.master, got + n, sizeof got - n);
    ASSERT_GT(r, 0);
    n += static_cast<std::size_t>(r);
  }
  for (int i = 0; i < 256; ++i) ASSERT_EQ(got[i], i) << "byte " << i;
  ASSERT_EQ(write(pty.master, all, sizeof all), 256);
  n = 0;
  while (n < sizeof got) {
    const long r = port.read_some(got + n, sizeof got - n, 100000);
    ASSERT_GT(r, 0);
    n += static_cast<std::size_t>(r);
  }
  for (int i = 0; i < 256; ++i) ASSERT_EQ(got[i], i) << "byte " << i;
}

TEST(SerialPort, ReadTimesOutWithoutData) {
  Pty pty;
  SerialPort port;
  port.open({pty.name, 1000000, true});
  std::uint8_t b[8];
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read_some(b, sizeof b, 20000), 0);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.019);
  EXPECT_LT(waited, 0.5);
  EXPECT_EQ(port.read_some(b, sizeof b, 0), 0);
}

TEST(SerialPort, SecondOpenIsRefusedWhileLocked) {
  Pty pty;
  SerialPort a, b;
  a.open({pty.name, 1000000, true});
  try {
    b.open({pty.name, 1000000, true});
    FAIL() << "second open succeeded";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find(pty.name), std::string::npos) << e.what();
  }
  a.close();
  EXPECT_NO_THROW(b.open({pty.name, 1000000, true}));
}

TEST(SerialPort, ErrorsNameTheDeviceAndTheCause) {
  const fs::path dir = ScratchDir();
  SerialPort port;
  try {
    port.open({(dir / "ttyACM9").string(), 1000000, true});
    FAIL();
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ttyACM9"), std::string::npos) << m;
    EXPECT_NE(m.find("No such file"), std::string::npos) << m;
  }
  std::ofstream(dir / "file") << "x";
  try {
    port.open({(dir / "file").string(), 1000000, true});
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial device"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(port.is_open());
}

TEST(ProtocolClient, HeartbeatIsAcknowledgedWithARoundTripTime) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  SerialPort port;
  port.open({fake.device(), 1000000, true});
  ProtocolClient client(port);
  ASSERT_TRUE(client.send_delimiter());
  ASSERT_TRUE(client.wait_telemetry(2000000));
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(client.send_heartbeat());
    ASSERT_TRUE(client.wait_ack(client.last_sent_seq(), 1000000)) << i;
  }
  const LinkStats s = client.stats();
  EXPECT_EQ(s.acked, 20);
  EXPECT_EQ(s.rtt.count(), 20);
  EXPECT_GT(s.rtt.min_us(), 0.0);
  EXPECT_LT(s.rtt.quantile_us(0.5), 20000.0);
  EXPECT_EQ(s.corrupt, 0);
  EXPECT_EQ(fake.frames_received(), 20);
}

TEST(ProtocolClient, CountsCorruptAndLostTelemetry) {
  FakeArduinoOptions o;
  o.corrupt_every = 10;
  FakeArduino fake(ScratchDir() / "ttyFAKE", o);
  SerialPort port;
  port.open({fake.device(), 1000000, true});
  ProtocolClient client(port);
  client.send_delimiter();
  ASSERT_TRUE(client.wait_telemetry(2000000));
  client.reset_stats();
  while (client.stats().telemetry_ok < 300) ASSERT_GE(client.poll(100000), 0);
  const LinkStats s = client.stats();
  // One in ten frames is corrupted: rejected by the decoder, and missing from the sequence.
  EXPECT_NEAR(static_cast<double>(s.corrupt), s.telemetry_ok / 9.0, 4.0) << s.summary();
  EXPECT_NEAR(static_cast<double>(s.lost), s.telemetry_ok / 9.0, 4.0) << s.summary();
  EXPECT_EQ(s.seq_jumps, 0);
}

TEST(ProtocolClient, CountsDroppedTelemetryAsLostNotCorrupt) {
  FakeArduinoOptions o;
  o.drop_every = 5;
  FakeArduino fake(ScratchDir() / "ttyFAKE", o);
  SerialPort port;
  port.open({fake.device(), 1000000, true});
  ProtocolClient client(port);
  client.send_delimiter();
  ASSERT_TRUE(client.wait_telemetry(2000000));
  client.reset_stats();
  while (client.stats().telemetry_ok < 200) ASSERT_GE(client.poll(100000), 0);
  const LinkStats s = client.stats();
  EXPECT_EQ(s.corrupt, 0) << s.summary();
  EXPECT_NEAR(static_cast<double>(s.lost), s.telemetry_ok / 4.0, 3.0) << s.summary();
}

TEST(ProtocolClient, InvalidCommandNeverReachesTheWire) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  SerialPort port;
  port.open({fake.device(), 1000000, true});
  ProtocolClient client(port);
  client.send_delimiter();
  JointCommand cmd;
  cmd.mode = JointMode::kActive;
  cmd.kp_Nm_per_rad[1] = std::nan("");
  EXPECT_FALSE(client.send_joint_command(cmd));
  cmd.kp_Nm_per_rad[1] = -1.0;
  EXPECT_FALSE(client.send_joint_command(cmd));
  cmd.kp_Nm_per_rad[1] = 5.0;
  cmd.mode = JointMode::kDisabled;
  EXPECT_TRUE(client.send_joint_command(cmd));
  ASSERT_TRUE(client.wait_ack(client.last_sent_seq(), 2000000));
  EXPECT_EQ(client.stats().commands_invalid, 2);
  EXPECT_EQ(fake.commands_received(), 1);
}

TEST(ProtocolClient, ReconnectsAfterUnplugWithoutTouchingTheEncoderZero) {
  FakeArduino fake(ScratchDir() / "ttyFAKE");
  fake.set_counts(0, 1234);
  SerialPort port;
  port.open({fake.device(), 1000000, true});
  ProtocolClient client(port);
  client.send_delimiter();
  ASSERT_TRUE(client.send_set_zero({0x0F, {0.0f, 0.0f, 0.0f, 0.0f}}));
  ASSERT_TRUE(client.wait_ack(client.last_sent_seq(), 2000000));
  ASSERT_EQ(fake.offsets()[0], 1234);
  fake.unplug();
  int r = 0;
  for (int i = 0; i < 100 && r >= 0; ++i) r = client.poll(10000);
  EXPECT_EQ(r, -1) << "the lost device is reported";
  EXPECT_FALSE(port.is_open());
  EXPECT_FALSE(port.reconnect()) << "nothing to open while unplugged";
  EXPECT_NE(port.last_error().find("ttyFAKE"), std::string::npos) << port.last_error();
  fake.plug();
  ASSERT_TRUE(port.reconnect()) << port.last_error();
  client.on_reconnect();
  ASSERT_TRUE(client.wait_telemetry(2000000));
  EXPECT_EQ(fake.offsets()[0], 1234) << "re-opening must not re-zero";
  EXPECT_NE(client.telemetry().status & protocol::kStatusZeroed, 0);
  EXPECT_EQ(client.stats().reconnects, 1);
}

}  // namespace
}  // namespace stride::hw
