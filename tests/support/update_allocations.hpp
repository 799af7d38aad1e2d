// Counts heap allocations made inside Controller::update() over a real closed-loop run.
// Link tests/support/update_allocations.cpp: it replaces the global operator new of the test
// executable, so only one such test may live in an executable.
#pragma once

#include "core/interfaces.hpp"

namespace stride::testing_support {

/// Runs `cycles` read -> update -> write cycles (after controller.reset() on the first
/// observation) and returns how many times operator new was called inside update().
long count_update_allocations(Backend& backend, Controller& controller, long cycles);

}  // namespace stride::testing_support
