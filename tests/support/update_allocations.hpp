// Counts heap allocations over a real closed-loop run: inside Controller::update() alone, or in
// the whole loop (controller, back-end, every sink: metrics, the log ring) on the loop's thread.
// Link tests/support/update_allocations.cpp: it replaces the global operator new of the test
// executable, so only one such test may live in an executable.
#pragma once

#include "core/interfaces.hpp"

namespace stride::testing_support {

/// Runs `cycles` read -> update -> write cycles (after controller.reset() on the first
/// observation) and returns how many times operator new was called inside update().
long count_update_allocations(Backend& backend, Controller& controller, long cycles);

/// A sink (put it first) that counts operator new on the thread that runs the loop, from the
/// write() of cycle `from` to the write() of cycle `to`: everything the loop does in between.
/// Allocations of other threads (the log writer) are not counted.
class LoopAllocationCounter final : public CycleSink {
 public:
  LoopAllocationCounter(long from, long to) : from_(from), to_(to) {}
  ~LoopAllocationCounter() override;
  void write(const CycleRecord& record) override;
  void end() override;
  long allocations() const;
  long counted_cycles() const { return counted_; }

 private:
  long from_, to_, cycle_ = 0, counted_ = 0;
};

}  // namespace stride::testing_support
