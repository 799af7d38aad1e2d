#include "runtime/async_sink.hpp"

#include <readerwriterqueue/readerwritercircularbuffer.h>

#include <chrono>
#include <semaphore>
#include <stdexcept>

namespace stride::runtime {

namespace {

// How long the writer sleeps once it has emptied the ring. It drains in batches instead of
// waiting on the ring for each record: a writer asleep on the ring makes every write() wake it
// (a futex syscall on the loop's thread, and a context switch per cycle on both). 1 ms is one
// record at 1 kHz and a few dozen in lockstep simulation, far from filling the ring.
constexpr std::chrono::microseconds kWriterNap{1000};

}  // namespace

// The records, and how the loop tells the writer it is done: a flag (read before the writer's
// last drain) and a semaphore that cuts the writer's nap short.
struct AsyncSink::Ring {
  explicit Ring(std::size_t capacity) : queue(capacity) {
    // Touch every slot now: the first write into a fresh page faults (4096 records are 6 MB), and
    // those faults belong in set-up, not in the run's first cycles. The ring cycles through a
    // power of two of slots at least `capacity`: filling it to capacity twice reaches them all.
    const CycleRecord blank{};
    CycleRecord out;
    for (int pass = 0; pass < 2; ++pass) {
      while (queue.try_enqueue(blank)) {
      }
      while (queue.try_dequeue(out)) {
      }
    }
  }
  moodycamel::BlockingReaderWriterCircularBuffer<CycleRecord> queue;
  std::atomic<bool> finishing{false};
  std::binary_semaphore wake{0};
};

AsyncSink::AsyncSink(std::vector<CycleSink*> downstream, const AsyncSinkOptions& options)
    : downstream_(std::move(downstream)),
      options_(options),
      ring_(std::make_unique<Ring>(options.capacity > 0 ? options.capacity : 1)) {}

AsyncSink::~AsyncSink() {
  if (writer_.joinable()) {
    try {
      end();
    } catch (...) {
      // A destructor must not throw; end() called explicitly reports the error.
    }
  }
}

void AsyncSink::begin(const TelemetryNames& names) {
  for (CycleSink* s : downstream_) s->begin(names);
  writer_ = std::thread([this] { run(); });
}

void AsyncSink::write(const CycleRecord& record) {
  // Nobody waits on the ring's items, so enqueueing is a copy and an atomic add, never a syscall
  // (only a full ring in lockstep makes this wait, and the writer's next dequeue wakes it).
  if (options_.drop_when_full) {
    if (!ring_->queue.try_enqueue(record)) dropped_.fetch_add(1, std::memory_order_relaxed);
  } else {
    ring_->queue.wait_enqueue(record);
  }
}

void AsyncSink::run() noexcept {
  CycleRecord record;
  for (;;) {
    // Read before draining: every record written before end() set the flag is in this drain.
    const bool last_drain = ring_->finishing.load(std::memory_order_acquire);
    while (ring_->queue.try_dequeue(record)) {
      if (error_) continue;  // keep draining so the producer never blocks on a dead writer
      try {
        for (CycleSink* s : downstream_) s->write(record);
      } catch (...) {
        error_ = std::current_exception();
      }
    }
    if (last_drain) return;
    (void)ring_->wake.try_acquire_for(kWriterNap);
  }
}

void AsyncSink::end() {
  if (ended_) return;
  ended_ = true;
  if (writer_.joinable()) {
    ring_->finishing.store(true, std::memory_order_release);
    ring_->wake.release();  // once: the writer returns after its next drain
    writer_.join();
  }
  if (error_) std::rethrow_exception(error_);
  for (CycleSink* s : downstream_) s->end();
}

}  // namespace stride::runtime
