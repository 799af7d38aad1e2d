#include "runtime/pacer.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace stride::runtime {

std::int64_t MonotonicClock::now_ns() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void MonotonicClock::sleep_until_ns(std::int64_t t_ns) noexcept {
  timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

RealTimePacer::RealTimePacer(const RealTimePacerOptions& options, Clock* clock)
    : options_(options), clock_(clock != nullptr ? clock : &own_clock_) {}

void RealTimePacer::start() noexcept {
  origin_ns_ = started_ns_ = clock_->now_ns();
  cycles_ = overruns_ = 0;
  max_latency_ns_ = 0;
}

void RealTimePacer::wait(double due_s) noexcept {
  ++cycles_;
  const double rate = options_.rate > 0.0 ? options_.rate : 1.0;
  const std::int64_t due_ns =
      origin_ns_ + static_cast<std::int64_t>(std::llround(due_s / rate * 1e9));
  const std::int64_t max_lag_ns = static_cast<std::int64_t>(options_.max_lag_s * 1e9);
  std::int64_t now = clock_->now_ns();
  if (now > due_ns + max_lag_ns) {
    // Overran: carry on from now rather than catching up with a burst of late cycles.
    ++overruns_;
    origin_ns_ += now - due_ns;
    return;
  }
  while (now < due_ns) {
    clock_->sleep_until_ns(due_ns);
    now = clock_->now_ns();
  }
  max_latency_ns_ = std::max(max_latency_ns_, now - due_ns);
}

double RealTimePacer::elapsed_s() const noexcept {
  return static_cast<double>(clock_->now_ns() - started_ns_) * 1e-9;
}

}  // namespace stride::runtime
