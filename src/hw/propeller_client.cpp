#include "hw/propeller_client.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hw/protocol_client.hpp"  // monotonic_ns

namespace stride::hw {

std::string PropellerStats::summary() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "telemetry %ld ok, %ld corrupt, %ld lost; sent %ld frames (%ld failed, %ld "
                "invalid withheld); firmware rejected %ld",
                telemetry_ok, corrupt, lost, frames_sent, send_failures, commands_invalid,
                firmware_rx_rejected);
  return buf;
}

std::string describe_propeller_status(std::uint16_t s) {
  std::string out;
  auto add = [&](std::uint16_t bit, const char* word) {
    if (s & bit) out += (out.empty() ? "" : " ") + std::string(word);
  };
  add(protocol::kPropArmed, "armed");
  add(protocol::kPropConfigured, "configured");
  add(protocol::kPropFailsafe, "failsafe");
  add(protocol::kPropConfigRejected, "config-rejected");
  add(protocol::kPropRxOverflow, "rx-overflow");
  return out.empty() ? "idle" : out;
}

PropellerClient::PropellerClient(SerialPort& port, int write_timeout_us)
    : port_(port), write_timeout_us_(write_timeout_us) {
  protocol::decoder_reset(decoder_);
}

bool PropellerClient::send_frame(std::uint16_t len) noexcept {
  ++seq_;
  if (len == 0) return false;
  if (!port_.write_all(tx_.data(), len, write_timeout_us_)) {
    ++stats_.send_failures;
    return false;
  }
  ++stats_.frames_sent;
  return true;
}

bool PropellerClient::send_config(const protocol::PropellerConfigMsg& c) noexcept {
  return send_frame(protocol::encode_propeller_config(c, seq_, tx_.data(), tx_.size()));
}
bool PropellerClient::send_arm() noexcept {
  return send_frame(protocol::encode_arm(seq_, tx_.data(), tx_.size()));
}
bool PropellerClient::send_disarm() noexcept {
  return send_frame(protocol::encode_disarm(seq_, tx_.data(), tx_.size()));
}

bool PropellerClient::send_thrust(double h_N, double v_N) noexcept {
  protocol::PropellerCommandMsg m{};
  const double f[2] = {h_N, v_N};
  for (int p = 0; p < 2; ++p) {
    // int16 millinewtons: 32.7 N, far above any propeller of the rig.
    if (!std::isfinite(f[p]) || f[p] < 0.0 || f[p] > 32.0) {
      ++stats_.commands_invalid;
      return false;
    }
    m.thrust_mN[p] = static_cast<std::int16_t>(std::lround(f[p] * 1e3));
  }
  return send_frame(protocol::encode_propeller_command(m, seq_, tx_.data(), tx_.size()));
}

int PropellerClient::poll(int timeout_us) noexcept {
  int accepted = 0;
  int wait = timeout_us;
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    const long n = port_.read_some(rx_.data(), rx_.size(), wait);
    if (n == kReadLost) return -1;
    if (n == 0) return accepted;
    const std::int64_t t = monotonic_ns();
    for (long i = 0; i < n; ++i) {
      if (protocol::decoder_push(decoder_, rx_[static_cast<std::size_t>(i)]) !=
              protocol::kDecodeAccepted ||
          decoder_.msg.type != protocol::kMsgPropellerTelemetry) {
        continue;
      }
      const auto& tm = decoder_.msg.body.propeller_telemetry;
      const std::uint16_t seq = decoder_.msg.seq;
      if (have_seq_) {
        const std::uint16_t d = static_cast<std::uint16_t>(seq - telemetry_seq_);
        if (d >= 1 && d < 0x8000u) stats_.lost += d - 1;
      }
      have_seq_ = true;
      telemetry_seq_ = seq;
      if (!have_rejected_base_) {
        rejected_base_ = tm.rx_rejected;
        have_rejected_base_ = true;
      }
      stats_.firmware_rx_rejected = static_cast<std::uint16_t>(tm.rx_rejected - rejected_base_);
      telemetry_ = tm;
      telemetry_time_ns_ = t;
      ++stats_.telemetry_ok;
      ++accepted;
    }
    if (accepted > 0) {
      wait = 0;
    } else {
      const std::int64_t left_ns = deadline - monotonic_ns();
      wait = left_ns <= 0 ? 0 : static_cast<int>(left_ns / 1000);
    }
  }
}

bool PropellerClient::wait_ack(std::uint16_t seq, int timeout_us) noexcept {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    const std::int64_t left = deadline - monotonic_ns();
    const int n = poll(static_cast<int>(std::max<std::int64_t>(0, left / 1000)));
    if (n < 0) return false;
    if (n > 0 && telemetry_.last_seq_received == seq) return true;
    if (monotonic_ns() >= deadline) return false;
  }
}

bool PropellerClient::wait_telemetry(int timeout_us) noexcept {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    const std::int64_t left = deadline - monotonic_ns();
    const int n = poll(static_cast<int>(std::max<std::int64_t>(0, left / 1000)));
    if (n != 0) return n > 0;
    if (monotonic_ns() >= deadline) return false;
  }
}

PropellerStats PropellerClient::stats() const {
  PropellerStats s = stats_;
  s.corrupt = static_cast<long>(protocol::rejected_total(decoder_.stats));
  return s;
}

void propeller_handshake(const PropellerLinkParams& link,
                         const protocol::PropellerConfigMsg& config, SerialPort& port,
                         PropellerClient& client) {
  const std::string& dev = link.serial.device;
  port.open(link.serial);
  if (!client.wait_telemetry(static_cast<int>(link.first_telemetry_timeout_s * 1e6))) {
    throw DeviceError(dev + ": no propeller telemetry within " +
                      std::to_string(link.first_telemetry_timeout_s) +
                      " s (not the disturbance firmware, or not at " +
                      std::to_string(link.serial.baud) + " baud?)");
  }
  const int ack_us = static_cast<int>(link.ack_timeout_s * 1e6);
  auto step = [&](const char* what, auto send, std::uint16_t need, std::uint16_t forbid) {
    const std::uint16_t seq = client.next_seq();
    if (!send()) throw DeviceError(dev + ": sending " + what + " failed");
    if (!client.wait_ack(seq, ack_us)) {
      throw DeviceError(dev + ": " + what + " not acknowledged within " +
                        std::to_string(link.ack_timeout_s) + " s");
    }
    // The acknowledging telemetry may predate the frame's effect by one cycle: look again.
    for (int i = 0; i < 20; ++i) {
      const std::uint16_t st = client.telemetry().status;
      if ((st & need) == need && (st & forbid) == 0) return;
      client.wait_telemetry(ack_us);
    }
    throw DeviceError(dev + ": " + what + " refused (firmware status: " +
                      describe_propeller_status(client.telemetry().status) + ")");
  };
  step(
      "Disarm", [&] { return client.send_disarm(); }, 0, protocol::kPropArmed);
  step(
      "PropellerConfig", [&] { return client.send_config(config); }, protocol::kPropConfigured,
      protocol::kPropConfigRejected);
  step(
      "Arm", [&] { return client.send_arm(); }, protocol::kPropArmed, protocol::kPropFailsafe);
}

void propeller_safe_stop(PropellerClient& client, int ack_timeout_us) noexcept {
  for (int i = 0; i < 3; ++i) {
    client.send_thrust(0.0, 0.0);
    const std::uint16_t seq = client.next_seq();
    client.send_disarm();
    // Confirmed by the firmware: disarmed and both ESCs at DShot 0.
    if (client.wait_ack(seq, ack_timeout_us)) {
      client.wait_telemetry(ack_timeout_us);
      const auto& t = client.telemetry();
      if ((t.status & protocol::kPropArmed) == 0 && t.throttle[0] == 0 && t.throttle[1] == 0) {
        return;
      }
    }
  }
}

}  // namespace stride::hw
