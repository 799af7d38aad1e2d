#include "runtime/loop.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stride::runtime {
namespace {

void check_telemetry(const char* who, const TelemetrySource& source) {
  const std::size_t names = source.telemetry_names().size();
  if (names > static_cast<std::size_t>(kMaxTelemetry)) {
    throw std::invalid_argument(std::string(who) + " declares " + std::to_string(names) +
                                " telemetry values; at most " + std::to_string(kMaxTelemetry));
  }
}

/// The first source that asks to stop, or null.
const StopSource* stop_requested(std::span<const StopSource* const> sources) noexcept {
  for (const StopSource* s : sources) {
    if (s != nullptr && s->stop_requested()) return s;
  }
  return nullptr;
}

}  // namespace

void fill_record(const Observation& obs, const JointCommand& cmd, const Controller& controller,
                 const Backend& backend, CycleRecord& record) noexcept {
  record.obs = obs;
  record.cmd = cmd;
  record.state = controller.state();
  const Diagnostics* diag = backend.diagnostics();
  record.has_diag = diag != nullptr;
  record.diag = diag != nullptr ? *diag : Diagnostics{};
  const auto copy = [](std::span<const double> from, std::array<double, kMaxTelemetry>& to) {
    const std::size_t n = std::min(from.size(), to.size());
    std::copy_n(from.begin(), n, to.begin());
    return static_cast<int>(n);
  };
  record.controller_count = copy(controller.telemetry(), record.controller_telemetry);
  record.backend_count = copy(backend.telemetry(), record.backend_telemetry);
}

LoopResult run_lockstep(Backend& backend, Controller& controller, const LoopOptions& options,
                        std::span<CycleSink* const> sinks) {
  LoopResult result;
  double fell_at_s = -1.0;
  try {
    check_telemetry("the controller", controller);
    check_telemetry("the back-end", backend);
    if (options.pacer != nullptr) options.pacer->start();
    Observation obs = backend.read();
    controller.reset(obs);
    const TelemetryNames names{controller.telemetry_names(), backend.telemetry_names()};
    for (CycleSink* sink : sinks) sink->begin(names);
    CycleRecord record;
    bool stop_sent = false;
    for (;;) {
      if (obs.time_s >= options.duration_s - 1e-9) break;
      if (const StopSource* stop = stop_requested(options.stop_sources)) {
        result.end = LoopEnd::kStopRequested;
        result.stop_kind = stop->stop_kind();
        result.stop_reason = stop->stop_reason();  // once, as the loop ends
        break;
      }
      if (!stop_sent && options.stop_at_s >= 0.0 && obs.time_s >= options.stop_at_s) {
        controller.request_stop();
        stop_sent = true;
      }
      const JointCommand cmd = controller.update(obs);
      fill_record(obs, cmd, controller, backend, record);
      for (CycleSink* sink : sinks) sink->write(record);
      backend.write(cmd);
      ++result.cycles;
      if (record.state.walk_state == WalkState::kFallen && fell_at_s < 0.0) fell_at_s = obs.time_s;
      if (fell_at_s >= 0.0 && obs.time_s - fell_at_s >= options.after_fall_s) {
        result.end = LoopEnd::kFell;
        break;
      }
      if (options.pacer != nullptr) {
        options.pacer->wait(static_cast<double>(result.cycles) * options.control_period_s);
      }
      obs = backend.read();
    }
    result.time_s = obs.time_s;
    result.last = obs;
    backend.stop();
    for (CycleSink* sink : sinks) sink->end();
  } catch (...) {
    backend.stop();
    throw;
  }
  result.fell = fell_at_s >= 0.0;
  return result;
}

}  // namespace stride::runtime
