// Runs sweep cells as child processes of the stride binary, a bounded number at a time, with a
// one-line progress display on stderr and Ctrl-C handling.
//
// Processes rather than threads: MuJoCo keeps global state (plugins, error callbacks), and a
// crash or abort in one cell must not take the sweep or its other cells with it.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace stride::sweep {

/// One child to run: `/proc/self/exe <args...>` with stdout/stderr captured into `dir`.
struct Job {
  std::string id;
  std::filesystem::path dir;      ///< the cell folder: emptied and created right before launch;
                                  ///< the child's stdout.txt and stderr.txt go here
  std::vector<std::string> args;  ///< argv[1..] of the child
};

/// What happened to one job. `exit_code` is the child's exit status, 128 + signal when it was
/// killed by a signal (shell convention), 127 when it could not be started.
struct JobResult {
  std::string id;
  int exit_code = 0;
};

struct RunReport {
  std::vector<JobResult> finished;  ///< in completion order
  bool interrupted = false;         ///< SIGINT/SIGTERM: launching stopped, running children killed
};

struct RunOptions {
  std::string label = "sweep";  ///< what the progress lines start with
  int jobs = 1;                 ///< children at a time
  std::size_t total = 0;        ///< cells in this shard, for the progress display
  std::size_t skipped = 0;      ///< of those, already up to date (counted as done)
};

/// Runs the jobs in order, at most `options.jobs` at a time. On SIGINT or SIGTERM it stops
/// launching, kills the running children (their folders stay without summary.json, so a rerun
/// redoes them) and returns with `interrupted` set. `on_finished` is called for every child that
/// exited by itself (not for killed ones).
RunReport run_jobs(const std::vector<Job>& jobs, const RunOptions& options,
                   const std::function<void(const Job&, const JobResult&)>& on_finished);

}  // namespace stride::sweep
