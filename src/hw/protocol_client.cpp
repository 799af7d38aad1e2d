#include "hw/protocol_client.hpp"

#include <time.h>

#include <algorithm>
#include <cstdio>

#include "protocol/host_convert.hpp"

namespace stride::hw {

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// ---- RttHistogram ------------------------------------------------------------------------------

void RttHistogram::add(double rtt_us) noexcept {
  if (!(rtt_us >= 0.0)) rtt_us = 0.0;
  const int bin = std::min(kBins - 1, static_cast<int>(rtt_us / kBinUs));
  ++bins_[static_cast<std::size_t>(bin)];
  if (count_ == 0 || rtt_us < min_us_) min_us_ = rtt_us;
  if (count_ == 0 || rtt_us > max_us_) max_us_ = rtt_us;
  sum_us_ += rtt_us;
  ++count_;
}

double RttHistogram::quantile_us(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(count_);
  long seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (static_cast<double>(seen) >= target && seen > 0) {
      return std::min(max_us_, static_cast<double>((b + 1) * kBinUs));
    }
  }
  return max_us_;
}

std::string RttHistogram::summary() const {
  if (count_ == 0) return "no round trips measured";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "n %ld, min %.0f us, p50 %.0f, p90 %.0f, p99 %.0f, p99.9 %.0f, max %.0f us "
                "(mean %.0f)",
                count_, min_us(), quantile_us(0.5), quantile_us(0.9), quantile_us(0.99),
                quantile_us(0.999), max_us(), mean_us());
  return buf;
}

std::string RttHistogram::csv() const {
  std::string out = "rtt_upper_us,count\n";
  for (int b = 0; b < kBins; ++b) {
    if (bins_[static_cast<std::size_t>(b)] == 0) continue;
    out += std::to_string((b + 1) * kBinUs) + "," +
           std::to_string(bins_[static_cast<std::size_t>(b)]) + "\n";
  }
  return out;
}

void RttHistogram::merge(const RttHistogram& o) noexcept {
  if (o.count_ == 0) return;
  for (int b = 0; b < kBins; ++b) bins_[static_cast<std::size_t>(b)] += o.bins_[b];
  min_us_ = count_ ? std::min(min_us_, o.min_us_) : o.min_us_;
  max_us_ = count_ ? std::max(max_us_, o.max_us_) : o.max_us_;
  sum_us_ += o.sum_us_;
  count_ += o.count_;
}

std::string LinkStats::summary() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "telemetry %ld ok, %ld corrupt, %ld lost, %ld seq jumps; sent %ld frames "
                "(%ld failed, %ld invalid commands withheld), %ld acknowledged; firmware "
                "rejected %ld; %ld reconnects",
                telemetry_ok, corrupt, lost, seq_jumps, frames_sent, send_failures,
                commands_invalid, acked, firmware_rx_rejected, reconnects);
  return buf;
}

// ---- ProtocolClient ----------------------------------------------------------------------------

ProtocolClient::ProtocolClient(SerialPort& port, int write_timeout_us)
    : port_(port), write_timeout_us_(write_timeout_us) {
  protocol::decoder_reset(decoder_);
}

bool ProtocolClient::send_frame(std::uint16_t len) noexcept {
  if (len == 0) return false;
  const std::uint16_t seq = seq_;
  const std::int64_t t = monotonic_ns();
  ++seq_;
  if (!port_.write_all(tx_.data(), len, write_timeout_us_)) {
    ++stats_.send_failures;
    return false;
  }
  ++stats_.frames_sent;
  Sent& s = sent_[seq & 0xFFu];
  s.seq = seq;
  s.pending = true;
  s.t_ns = t;
  return true;
}

bool ProtocolClient::send_delimiter() noexcept {
  const std::uint8_t zero = 0;
  return port_.write_all(&zero, 1, write_timeout_us_);
}

bool ProtocolClient::send_joint_command(const JointCommand& cmd) noexcept {
  const std::uint16_t n = protocol::encode_joint_command(cmd, seq_, tx_.data(), tx_.size());
  if (n == 0) {
    ++stats_.commands_invalid;
    return false;
  }
  return send_frame(n);
}

bool ProtocolClient::send_arm() noexcept {
  return send_frame(protocol::encode_arm(seq_, tx_.data(), tx_.size()));
}
bool ProtocolClient::send_disarm() noexcept {
  return send_frame(protocol::encode_disarm(seq_, tx_.data(), tx_.size()));
}
bool ProtocolClient::send_heartbeat() noexcept {
  return send_frame(protocol::encode_heartbeat(seq_, tx_.data(), tx_.size()));
}
bool ProtocolClient::send_set_zero(const protocol::SetZeroSi& zero) noexcept {
  protocol::SetZeroMsg m{};
  if (protocol::set_zero_from_si(zero, m) & protocol::kConvertInvalid) return false;
  return send_frame(protocol::encode_set_zero(m, seq_, tx_.data(), tx_.size()));
}
bool ProtocolClient::send_config(const protocol::ConfigMsg& config) noexcept {
  return send_frame(protocol::encode_config(config, seq_, tx_.data(), tx_.size()));
}

void ProtocolClient::on_accepted(std::int64_t t_ns) noexcept {
  const protocol::TelemetryMsg* tm = protocol::as_telemetry(decoder_.msg);
  if (tm == nullptr) {
    ++stats_.other_ok;
    return;
  }
  const std::uint16_t seq = decoder_.msg.seq;
  if (have_telemetry_seq_) {
    const std::uint16_t d = protocol::seq_delta(telemetry_seq_, seq);
    if (d >= 1 && d < 0x8000u) {
      stats_.lost += d - 1;
    } else {
      ++stats_.seq_jumps;
    }
  }
  have_telemetry_seq_ = true;
  telemetry_ = *tm;
  telemetry_seq_ = seq;
  telemetry_time_ns_ = t_ns;
  ++telemetry_count_;
  ++stats_.telemetry_ok;
  stats_.firmware_rx_rejected =
      static_cast<std::uint16_t>(tm->rx_rejected - firmware_rejected_base_);
  Sent& s = sent_[tm->last_seq_received & 0xFFu];
  if (s.pending && s.seq == tm->last_seq_received) {
    s.pending = false;
    stats_.rtt.add(static_cast<double>(t_ns - s.t_ns) * 1e-3);
    ++stats_.acked;
  }
}

int ProtocolClient::poll(int timeout_us) noexcept {
  int accepted = 0;
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  int wait = timeout_us;
  for (;;) {
    const long n = port_.read_some(rx_.data(), rx_.size(), wait);
    if (n == kReadLost) return -1;
    if (n == 0) return accepted;
    const std::int64_t t = monotonic_ns();
    for (long i = 0; i < n; ++i) {
      if (protocol::decoder_push(decoder_, rx_[static_cast<std::size_t>(i)]) ==
          protocol::kDecodeAccepted) {
        const bool was_telemetry = decoder_.msg.type == protocol::kMsgTelemetry;
        on_accepted(t);
        if (was_telemetry) ++accepted;
      }
    }
    // Drain what is already buffered, then stop: the caller decides how long to wait.
    if (accepted > 0) {
      wait = 0;
    } else {
      const std::int64_t left_ns = deadline - monotonic_ns();
      if (left_ns <= 0)
        wait = 0;
      else
        wait = static_cast<int>(left_ns / 1000);
    }
  }
}

bool ProtocolClient::wait_ack(std::uint16_t seq, int timeout_us) noexcept {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    const long before = telemetry_count_;
    const std::int64_t left = deadline - monotonic_ns();
    if (poll(static_cast<int>(std::max<std::int64_t>(0, left / 1000))) < 0) return false;
    if (telemetry_count_ != before && telemetry_.last_seq_received == seq) return true;
    if (monotonic_ns() >= deadline) return false;
  }
}

bool ProtocolClient::wait_telemetry(int timeout_us) noexcept {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_us) * 1000;
  for (;;) {
    const std::int64_t left = deadline - monotonic_ns();
    const int n = poll(static_cast<int>(std::max<std::int64_t>(0, left / 1000)));
    if (n < 0) return false;
    if (n > 0) return true;
    if (monotonic_ns() >= deadline) return false;
  }
}

void ProtocolClient::fold_decoder() noexcept {
  const protocol::DecoderStats& d = decoder_.stats;
  folded_.too_long += d.too_long;
  folded_.bad_cobs += d.bad_cobs;
  folded_.too_short += d.too_short;
  folded_.bad_crc += d.bad_crc;
  folded_.bad_version += d.bad_version;
  folded_.bad_type += d.bad_type;
  folded_.bad_length += d.bad_length;
  folded_.bad_value += d.bad_value;
}

void ProtocolClient::on_reconnect() noexcept {
  fold_decoder();
  protocol::decoder_reset(decoder_);
  ++stats_.reconnects;
  send_delimiter();
}

void ProtocolClient::reset_stats() noexcept {
  const long reconnects = stats_.reconnects;
  stats_ = LinkStats{};
  stats_.reconnects = reconnects;
  folded_ = protocol::DecoderStats{};
  decoder_.stats = protocol::DecoderStats{};
  firmware_rejected_base_ = telemetry_count_ > 0 ? telemetry_.rx_rejected : 0;
  for (Sent& s : sent_) s.pending = false;
}

LinkStats ProtocolClient::stats() const noexcept {
  LinkStats s = stats_;
  s.corrupt = static_cast<long>(protocol::rejected_total(folded_) +
                                protocol::rejected_total(decoder_.stats));
  s.bad_version = static_cast<long>(folded_.bad_version + decoder_.stats.bad_version);
  return s;
}

}  // namespace stride::hw
