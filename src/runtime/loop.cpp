#include "runtime/loop.hpp"

namespace stride::runtime {

LoopResult run_lockstep(Backend& backend, Controller& controller, const LoopOptions& options,
                        MetricsAccumulator& metrics, std::span<CycleLog* const> logs) {
  LoopResult result;
  double fell_at_s = -1.0;
  try {
    Observation obs = backend.read();
    controller.reset(obs);
    bool stop_sent = false;
    while (obs.time_s < options.duration_s - 1e-9) {
      if (!stop_sent && options.stop_at_s >= 0.0 && obs.time_s >= options.stop_at_s) {
        controller.request_stop();
        stop_sent = true;
      }
      const JointCommand cmd = controller.update(obs);
      const ControllerState& st = controller.state();
      const Diagnostics* diag = backend.diagnostics();
      metrics.add(obs, st, diag);
      for (CycleLog* log : logs) log->write(obs, cmd, st, diag);
      backend.write(cmd);
      ++result.cycles;
      if (st.walk_state == WalkState::kFallen && fell_at_s < 0.0) fell_at_s = obs.time_s;
      if (fell_at_s >= 0.0 && obs.time_s - fell_at_s >= options.after_fall_s) break;
      obs = backend.read();
    }
    result.sim_time_s = obs.time_s;
  } catch (...) {
    backend.stop();
    throw;
  }
  result.fell = fell_at_s >= 0.0;
  return result;
}

}  // namespace stride::runtime
