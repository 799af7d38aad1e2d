// `stride report <run-or-sweep-dir> [--out DIR]`: figures (PNG + SVG) and a self-contained
// index.html, drawn by tools/report/stride_report.py with Debian's python3-matplotlib. This file
// only checks the folder and the Python installation, finds the script and runs it.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "config/config.hpp"
#include "web/run_page.hpp"

namespace stride::app {
namespace {

namespace fs = std::filesystem;

// Debian's interpreter, on purpose: a python3 earlier on PATH (pyenv, venv) lacks matplotlib.
constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kScript = "report/stride_report.py";
// The generator failed in a way that is not bad input (a bug): its traceback is on stderr.
constexpr int kGeneratorFailed = 3;

/// The report script: the source tree's (compile definition), else one next to the executable
/// (build/<preset>/stride -> ../../tools, or an installed ../share/stride/tools).
std::optional<fs::path> find_script() {
  std::vector<fs::path> candidates = {fs::path(STRIDE_TOOLS_DIR) / kScript};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path dir = exe.parent_path();
    candidates.push_back(dir / ".." / ".." / "tools" / kScript);
    candidates.push_back(dir / ".." / "share" / "stride" / "tools" / kScript);
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec);
  }
  return std::nullopt;
}

/// Runs argv[0] with MPLBACKEND=Agg and returns its exit code (-1: could not start or was
/// killed). With quiet, the child's stdout and stderr go to /dev/null.
int run_process(const std::vector<std::string>& argv, bool quiet) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (quiet) {
      std::FILE* null = std::fopen("/dev/null", "w");
      if (null != nullptr) {
        dup2(fileno(null), STDOUT_FILENO);
        dup2(fileno(null), STDERR_FILENO);
      }
    }
    setenv("MPLBACKEND", "Agg", 1);
    std::vector<char*> cargv;
    for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int cmd_report(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const ReportArgs a = parse_report_args(args);
  try {
    if (!fs::is_directory(a.dir)) throw config::ConfigError(a.dir + ": no such directory");
    if (!fs::is_regular_file(fs::path(a.dir) / "summary.json") &&
        !fs::is_regular_file(fs::path(a.dir) / "table.csv") &&
        !fs::is_regular_file(fs::path(a.dir) / "scorecard.json")) {
      throw config::ConfigError(a.dir +
                                ": no summary.json (run folder), table.csv (sweep folder) or "
                                "scorecard.json (evaluation folder)");
    }
    if (run_process({kPython, "-c", "import matplotlib, numpy"}, true) != 0) {
      throw config::ConfigError(std::string(kPython) +
                                " cannot import matplotlib/numpy; install the Debian packages: "
                                "apt-get install python3-matplotlib python3-numpy");
    }
    const auto script = find_script();
    if (!script) {
      throw config::ConfigError(std::string("cannot find tools/") + kScript + " (looked in " +
                                STRIDE_TOOLS_DIR + " and next to the executable)");
    }
    // A run folder's report also holds the animated run page (index.html links it).
    if (fs::is_regular_file(fs::path(a.dir) / "cycles.csv")) {
      fs::path out = fs::path(a.dir) / "report";
      for (std::size_t i = 0; i + 1 < a.passthrough.size(); ++i) {
        if (a.passthrough[i] == "--out") out = a.passthrough[i + 1];
      }
      try {
        web::write_run_page(a.dir, out / "run.html", web::RunPageOptions{});
      } catch (const std::exception& e) {
        std::fprintf(stderr, "stride report: no run page: %s\n", e.what());
      }
    }
    std::vector<std::string> argv = {kPython, script->string(), a.dir};
    argv.insert(argv.end(), a.passthrough.begin(), a.passthrough.end());
    const int rc = run_process(argv, false);
    if (rc == 0 || rc == 2) return rc;  // 2: the script printed its one-line reason
    std::fprintf(stderr, "stride report: %s failed (exit %d)\n", script->c_str(), rc);
    return kGeneratorFailed;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride report: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
