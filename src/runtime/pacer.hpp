// Pacers for the loop (core/interfaces.hpp): the real-time pacer used on hardware, by the nodes
// and wherever a run must keep to the wall clock; its clock is injected so tests can drive it.
#pragma once

#include <cstdint>

#include "core/interfaces.hpp"

namespace stride::runtime {

/// A monotonic clock that can sleep: the real one (CLOCK_MONOTONIC), or a test's.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const noexcept = 0;
  /// Sleeps until now_ns() >= t_ns (returns early on a signal; callers re-check).
  virtual void sleep_until_ns(std::int64_t t_ns) noexcept = 0;
};

/// CLOCK_MONOTONIC with absolute-deadline sleeps (clock_nanosleep TIMER_ABSTIME: no drift).
class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const noexcept override;
  void sleep_until_ns(std::int64_t t_ns) noexcept override;
};

struct RealTimePacerOptions {
  /// Back-end seconds per wall-clock second (1: real time; 0.25: four times slower).
  double rate = 1.0;
  /// A cycle that begins later than this behind its due time counts as an overrun, and the
  /// schedule moves to now instead of running the missed cycles back to back (no bursts).
  /// 0 on hardware: every late wake-up re-bases.
  double max_lag_s = 0.0;
};

/// Holds cycle k until start + due_k / rate on the clock; counts overruns and the worst
/// wake-up lateness.
class RealTimePacer final : public Pacer {
 public:
  /// `clock` must outlive the pacer; null: an internal MonotonicClock.
  explicit RealTimePacer(const RealTimePacerOptions& options = {}, Clock* clock = nullptr);

  void start() noexcept override;
  void wait(double due_s) noexcept override;

  long cycles() const { return cycles_; }
  long overruns() const { return overruns_; }
  /// Largest lateness of a wake-up behind its due time, seconds (overruns not included: the
  /// cycle began without sleeping).
  double max_wake_latency_s() const { return static_cast<double>(max_latency_ns_) * 1e-9; }
  /// Wall-clock seconds since start().
  double elapsed_s() const noexcept;

 private:
  RealTimePacerOptions options_;
  MonotonicClock own_clock_;
  Clock* clock_;
  std::int64_t origin_ns_ = 0;  // wall time of due 0 (moves forward after an overrun)
  long cycles_ = 0;
  long overruns_ = 0;
  std::int64_t max_latency_ns_ = 0;
  std::int64_t started_ns_ = 0;
};

}  // namespace stride::runtime
