// The run folder, built in one place for every command: config.yaml (the resolved configuration)
// when it opens, cycles.csv and log.mcap (written behind the loop by a writer thread) during the
// run, then any back-end files, then summary.json and report.md last -- a summary.json means the
// run finished. And run(): the loop with the metrics and the folder's sinks attached.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "core/interfaces.hpp"
#include "log/mcap_log.hpp"
#include "runtime/async_sink.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"
#include "runtime/metrics.hpp"
#include "runtime/scenario.hpp"

namespace stride::runtime {

struct RunFolderOptions {
  bool cycle_logs = true;       ///< cycles.csv and log.mcap (sweep cells may go without)
  bool drop_when_full = false;  ///< hardware: a full log ring drops (and counts), never waits
  std::size_t ring_capacity = 4096;
};

class RunFolder {
 public:
  /// Creates `dir` (and parents) and writes config.yaml. Throws std::runtime_error naming the
  /// path when it cannot.
  RunFolder(const std::filesystem::path& dir, const Scenario& scenario,
            const RunFolderOptions& options = {});
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// The per-cycle sink of cycles.csv and log.mcap (null without cycle logs).
  CycleSink* sink() { return async_.get(); }
  /// Cycle records the log ring dropped (hardware only; -1 without cycle logs).
  long dropped_records() const { return async_ ? async_->dropped() : -1; }
  /// Writes one more file into the folder (e.g. the hardware's hw.json).
  void write_file(const std::string& name, const std::string& content) const;
  /// summary.json and report.md.
  void finish(const Summary& summary) const;

 private:
  std::filesystem::path dir_;
  const Scenario& scenario_;
  std::unique_ptr<CsvLog> csv_;
  std::unique_ptr<log::McapLog> mcap_;
  std::unique_ptr<AsyncSink> async_;
};

/// summary.json content.
std::string summary_json(const Scenario& scenario, const Summary& summary);
/// report.md content: the summary as a human-readable table.
std::string summary_markdown(const Scenario& scenario, const Summary& summary);

/// What a run needs beyond the scenario, the back-end and the controller.
struct RunOptions {
  RunFolder* folder = nullptr;  ///< null: nothing written
  Pacer* pacer = nullptr;       ///< null: lockstep, as fast as the back-end goes
  std::span<const StopSource* const> stop_sources = {};
  /// Synchronous sinks after the metrics and the folder's (a viewer, a video, a bus publisher).
  std::span<CycleSink* const> sinks = {};
};

struct RunOutput {
  Summary summary;
  LoopResult loop;
};

/// Runs the scenario's loop on `backend` with `controller`: metrics set up from the robot and
/// world description, the folder's logs and the extra sinks attached. The summary's duration is
/// cycles x control period (the back-end's clock accumulates rounding in its last digits).
/// Does not finish the folder: the caller adds its files, then calls folder.finish(summary).
RunOutput run(const Scenario& scenario, Backend& backend, Controller& controller,
              const RunOptions& options);

/// The metrics of a scenario's robot and world.
MetricsSetup metrics_setup(const Scenario& scenario);

}  // namespace stride::runtime
