// The control loop: read -> update -> write -> record, once per control period. It is the only
// place a cycle happens: the in-process simulation, the real robot, the robot and controller
// nodes, the viewer, sweeps and the benchmark all run it. In simulation the back-end advances
// physics inside write(), so the loop is lockstep and a run is a pure function of its
// configuration and seed; pacing (a real-time clock) and stopping (a polled request) are
// options, not behaviour of a back-end or a sink.
#pragma once

#include <span>
#include <string>

#include "core/interfaces.hpp"

namespace stride::runtime {

struct LoopOptions {
  double duration_s = 10.0;        ///< back-end time to run
  double control_period_s = 1e-3;  ///< the pacer's schedule: cycle k is due k periods after start
  double after_fall_s = 0.5;       ///< keep recording this long after the controller fell
  double stop_at_s = -1.0;         ///< ask the controller to stop walking at this time (< 0: never)
  Pacer* pacer = nullptr;          ///< null: as fast as the back-end goes (lockstep simulation)
  std::span<const StopSource* const> stop_sources = {};  ///< polled once per cycle
};

/// Why the loop ended.
enum class LoopEnd : std::uint8_t {
  kDuration,       ///< duration_s reached
  kFell,           ///< after_fall_s past the controller's fall
  kStopRequested,  ///< a stop source asked (Ctrl-C, window, peer lost)
};

struct LoopResult {
  long cycles = 0;
  double time_s = 0.0;  ///< time of the last observation read
  Observation last;     ///< the last observation read (not handed to the controller)
  bool fell = false;    ///< the controller reported kFallen at some cycle
  LoopEnd end = LoopEnd::kDuration;
  /// kStopRequested: what the stop source that ended the run said of itself (copied when the
  /// loop ends, so it outlives the source).
  StopKind stop_kind = StopKind::kOperator;
  std::string stop_reason;
};

/// Runs the loop: sinks get begin(), one write() per cycle, end(). Every run ends with
/// backend.stop() (the safe state), also when anything throws, before the exception propagates.
/// Nothing allocates per cycle.
LoopResult run_lockstep(Backend& backend, Controller& controller, const LoopOptions& options,
                        std::span<CycleSink* const> sinks = {});

/// Copies one cycle into `record` (telemetry values included).
void fill_record(const Observation& obs, const JointCommand& cmd, const Controller& controller,
                 const Backend& backend, CycleRecord& record) noexcept;

}  // namespace stride::runtime
