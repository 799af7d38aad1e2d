// Logging off the hot path: the loop hands each cycle to a preallocated single-producer ring and a
// writer thread feeds the sinks behind it (CSV formatting, MCAP encoding and compression, file
// writes). In lockstep simulation a full ring makes the loop wait, so nothing is lost; on
// hardware a full ring drops the record and counts it, so logging never delays a cycle.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <memory>
#include <thread>
#include <vector>

#include "core/interfaces.hpp"

namespace stride::runtime {

struct AsyncSinkOptions {
  std::size_t capacity = 4096;  ///< records the ring holds (4 s at 1 kHz)
  bool drop_when_full = false;  ///< true on hardware: drop and count instead of waiting
};

class AsyncSink final : public CycleSink {
 public:
  /// `downstream` must outlive this sink; they run on the writer thread, in order.
  AsyncSink(std::vector<CycleSink*> downstream, const AsyncSinkOptions& options);
  ~AsyncSink() override;
  AsyncSink(const AsyncSink&) = delete;
  AsyncSink& operator=(const AsyncSink&) = delete;

  /// Passes the names on (on the caller's thread) and starts the writer thread.
  void begin(const TelemetryNames& names) override;
  /// Copies the record into the ring: no allocation, no I/O.
  void write(const CycleRecord& record) override;
  /// Drains the ring, stops the writer, then ends the downstream sinks. Rethrows the first error
  /// a downstream sink threw on the writer thread.
  void end() override;

  /// Records dropped because the ring was full (always 0 unless drop_when_full).
  long dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Ring;
  void run() noexcept;

  std::vector<CycleSink*> downstream_;
  AsyncSinkOptions options_;
  std::unique_ptr<Ring> ring_;
  std::thread writer_;
  std::atomic<long> dropped_{0};
  std::exception_ptr error_;
  bool ended_ = false;
};

}  // namespace stride::runtime
