#include "sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <map>

extern char** environ;

namespace stride::sweep {
namespace {

// The only global of the sweep: a signal handler may do nothing but store to a volatile
// std::sig_atomic_t. SIGINT/SIGTERM set it while run_jobs() runs (0 = keep going, else the
// signal number); run_jobs() polls it, stops launching and kills its children.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signo) { g_stop_signal = signo; }

// Installs the stop handler for the lifetime of a run and restores the previous ones after.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a pending sleep returns early
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", s);
  }
  return buf;
}

// The progress display: one line redrawn in place on a terminal; on a pipe or file (CI, a
// cluster job's log) one plain line per finished cell, since carriage returns garble logs.
class Progress {
 public:
  Progress(std::string label, std::size_t total, std::size_t done)
      : label_(std::move(label)),
        total_(total),
        done_(done),
        start_done_(done),
        tty_(isatty(STDERR_FILENO) == 1) {}

  void finished(const std::string& id, int exit_code, std::size_t running) {
    ++done_;
    running_ = running;
    if (exit_code == 1) ++fell_;
    if (exit_code != 0 && exit_code != 1) ++failed_;
    if (tty_) {
      draw();
    } else {
      std::fprintf(stderr, "%s: %s  (%s: exit %d)\n", label_.c_str(), status().c_str(), id.c_str(),
                   exit_code);
    }
  }
  void set_running(std::size_t running) {
    if (running == running_) return;
    running_ = running;
    if (tty_) draw();
  }
  // Redraws now and then so the ETA and elapsed time move between completions.
  void tick() {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ > std::chrono::milliseconds(250)) draw();
  }
  void close() {
    if (tty_ && drawn_) std::fputc('\n', stderr);
  }

 private:
  std::string status() const {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t ran = done_ - start_done_;
    // Throughput so far (already parallel) times what is left.
    const std::string eta = done_ >= total_ ? format_duration(0.0)
                            : ran > 0       ? format_duration(elapsed_s / static_cast<double>(ran) *
                                                              static_cast<double>(total_ - done_))
                                            : std::string("?");
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%zu/%zu done, %zu running, %zu fell, %zu failed, ETA %s",
                  done_, total_, running_, fell_, failed_, eta.c_str());
    return buf;
  }
  void draw() {
    constexpr int kWidth = 24;
    const int filled =
        total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / std::max<std::size_t>(total_, 1));
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %s\033[K", label_.c_str(), bar.c_str(), status().c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_draw_ = std::chrono::steady_clock::now();
  }

  std::string label_;
  std::size_t total_, done_, start_done_;
  std::size_t running_ = 0, fell_ = 0, failed_ = 0;
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw_{};
};

// Starts `/proc/self/exe args...` with stdin from /dev/null and stdout/stderr into the cell
// folder. /proc/self/exe resolves in the child to the running binary, so a rebuild during a
// sweep cannot mix versions. Returns -1 if the child could not be started.
pid_t spawn(const Job& job) {
  const std::string out = (job.dir / "stdout.txt").string();
  const std::string err = (job.dir / "stderr.txt").string();
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  // The child starts with default SIGINT/SIGTERM dispositions and nothing blocked.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults, empty;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&empty);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);

  std::vector<std::string> argv_strings = {"stride"};
  argv_strings.insert(argv_strings.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &files, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

}  // namespace

RunReport run_jobs(const std::vector<Job>& jobs, const RunOptions& options,
                   const std::function<void(const Job&, const JobResult&)>& on_finished) {
  const StopSignals stop_signals;
  Progress progress(options.label, options.total, options.skipped);
  RunReport report;
  std::map<pid_t, const Job*> running;
  std::size_t next = 0;
  auto record = [&](const Job& job, int exit_code) {
    const JobResult result{job.id, exit_code};
    on_finished(job, result);
    report.finished.push_back(result);
    progress.finished(job.id, exit_code, running.size());
  };

  while (next < jobs.size() || !running.empty()) {
    while (g_stop_signal == 0 && next < jobs.size() &&
           running.size() < static_cast<std::size_t>(std::max(options.jobs, 1))) {
      const Job& job = jobs[next++];
      // A fresh folder per run, made only now: no summary.json of an older configuration can
      // survive an interrupted rerun, and cells not yet started leave no empty folders.
      std::error_code ec;
      std::filesystem::remove_all(job.dir, ec);
      std::filesystem::create_directories(job.dir, ec);
      const pid_t pid = ec ? -1 : spawn(job);
      if (pid < 0) {
        record(job, 127);
      } else {
        running[pid] = &job;
      }
    }
    progress.set_running(running.size());

    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t r = waitpid(it->first, &status, WNOHANG);
      if (r != it->first) {
        ++it;
        continue;
      }
      reaped = true;
      const Job& job = *it->second;
      it = running.erase(it);
      // A child killed by the same Ctrl-C (it shares our terminal's process group) is an
      // interrupted cell, not a result.
      if (g_stop_signal != 0 && WIFSIGNALED(status)) continue;
      record(job, exit_code_of(status));
    }
    progress.set_running(running.size());

    if (g_stop_signal != 0) {
      for (const auto& [pid, job] : running) kill(pid, SIGKILL);
      for (const auto& [pid, job] : running) {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
      }
      running.clear();
      report.interrupted = true;
      break;
    }
    if (!reaped) {
      // Polling at 20 ms costs nothing next to a simulation and keeps the loop free of
      // SIGCHLD plumbing; a stop signal cuts the sleep short.
      const timespec pause{0, 20'000'000};
      nanosleep(&pause, nullptr);
      progress.tick();
    }
  }
  progress.close();
  return report;
}

}  // namespace stride::sweep
