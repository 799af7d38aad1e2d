#include "runtime/async_sink.hpp"

#include <readerwriterqueue/readerwritercircularbuffer.h>

#include <stdexcept>

namespace stride::runtime {

// One slot: a cycle, or the end marker that tells the writer to finish.
struct AsyncSink::Ring {
  struct Item {
    CycleRecord record;
    bool last = false;
  };
  explicit Ring(std::size_t capacity) : queue(capacity) {}
  moodycamel::BlockingReaderWriterCircularBuffer<Item> queue;
  Item scratch;  // producer-side staging (the ring copies from it)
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
  Ring::Item& item = ring_->scratch;
  item.record = record;
  item.last = false;
  if (options_.drop_when_full) {
    if (!ring_->queue.try_enqueue(item)) dropped_.fetch_add(1, std::memory_order_relaxed);
  } else {
    ring_->queue.wait_enqueue(item);
  }
}

void AsyncSink::run() noexcept {
  Ring::Item item;
  for (;;) {
    ring_->queue.wait_dequeue(item);
    if (item.last) return;
    if (error_) continue;  // keep draining so the producer never blocks on a dead writer
    try {
      for (CycleSink* s : downstream_) s->write(item.record);
    } catch (...) {
      error_ = std::current_exception();
    }
  }
}

void AsyncSink::end() {
  if (ended_) return;
  ended_ = true;
  if (writer_.joinable()) {
    Ring::Item& item = ring_->scratch;
    item.last = true;
    ring_->queue.wait_enqueue(item);  // the end marker is never dropped
    writer_.join();
  }
  if (error_) std::rethrow_exception(error_);
  for (CycleSink* s : downstream_) s->end();
}

}  // namespace stride::runtime
