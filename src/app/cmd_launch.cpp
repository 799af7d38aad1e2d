// stride launch <file.yaml>: starts a set of stride commands as child processes, forwards Ctrl-C
// and SIGTERM to them, stops the rest when one fails or a `required` one ends, and fails if any
// child failed.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/node_support.hpp"
#include "config/config.hpp"

namespace stride::app {
namespace {

struct Child {
  std::string name;
  std::vector<std::string> args;
  bool required = false;  ///< its exit (any code) stops the whole launch
  pid_t pid = -1;
  bool running = false;
  int exit_code = 0;  ///< exit status, or 128 + signal
};

pid_t spawn(const std::string& exe, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string argv0 = exe;
  argv.push_back(argv0.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // If launch itself dies (even by SIGKILL), the node is asked to stop like on Ctrl-C.
    prctl(PR_SET_PDEATHSIG, SIGINT);
    // The child starts with default signal handling (the parent's handler does not survive exec).
    execv(exe.c_str(), argv.data());
    std::fprintf(stderr, "stride launch: cannot execute %s: %s\n", exe.c_str(),
                 std::strerror(errno));
    _exit(127);
  }
  return pid;
}

}  // namespace

int cmd_launch(const std::vector<std::string>& args) {
  std::vector<Child> children;
  double stop_timeout_s = 5.0;
  std::string launch_name;
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const LaunchArgs parsed = parse_launch_args(args);
  const std::string& file = parsed.file;
  const std::vector<std::pair<std::string, std::string>>& sets = parsed.sets;
  try {
    config::Config cfg = config::Config::load_file(file);
    for (const auto& [k, v] : sets) cfg.set(k, v);
    const config::Section launch = cfg.section("launch");
    launch_name = launch.string("name");
    stop_timeout_s = launch.number("stop_timeout_s", 0.1, 600.0);
    for (const config::Section& n : launch.list("nodes")) {
      Child c;
      c.name = n.string("name");
      c.args = n.strings("args");
      // Additions for one run without editing the file: --set launch.nodes.N.extra_args=[...].
      if (n.has("extra_args")) {
        for (auto& a : n.strings("extra_args")) c.args.push_back(std::move(a));
      }
      c.required = n.has("required") && n.boolean("required");
      if (c.args.empty())
        n.fail("args", "needs at least the command (e.g. [node, sim, <scenario>])");
      if (c.args[0] == "launch") n.fail("args", "a launch file cannot start another launch");
      children.push_back(std::move(c));
    }
    if (children.empty()) launch.fail("nodes", "needs at least one node");
    cfg.check_all_used();
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride launch: %s\n", e.what());
    return 2;
  }

  const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
  install_stop_signals();
  for (Child& c : children) {
    c.pid = spawn(exe, c.args);
    if (c.pid < 0) {
      std::fprintf(stderr, "stride launch: cannot start %s: %s\n", c.name.c_str(),
                   std::strerror(errno));
      c.exit_code = 127;
      continue;
    }
    c.running = true;
    std::string line;
    for (const auto& a : c.args) line += " " + a;
    std::fprintf(stderr, "[launch] %s: started (pid %d): stride%s\n", c.name.c_str(), c.pid,
                 line.c_str());
  }

  bool stopping = false;
  std::chrono::steady_clock::time_point kill_at{};
  auto stop_all = [&](const char* why) {
    if (stopping) return;
    stopping = true;
    std::fprintf(stderr, "[launch] %s: stopping all nodes\n", why);
    for (Child& c : children) {
      if (c.running) kill(c.pid, SIGINT);
    }
    kill_at = std::chrono::steady_clock::now() +
              std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(stop_timeout_s));
  };
  for (const Child& c : children) {
    if (!c.running) stop_all("a node did not start");
  }
  bool killed = false;
  for (;;) {
    bool any = false;
    for (Child& c : children) {
      if (!c.running) continue;
      int status = 0;
      const pid_t r = waitpid(c.pid, &status, WNOHANG);
      if (r == c.pid) {
        c.running = false;
        c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        // A node that had not yet installed its Ctrl-C handler dies of the SIGINT we sent: that
        // is the stop we asked for, not a failure.
        const bool stopped_early = stopping && WIFSIGNALED(status) && WTERMSIG(status) == SIGINT;
        std::fprintf(stderr, "[launch] %s: exited with %d%s\n", c.name.c_str(), c.exit_code,
                     stopped_early ? " (stopped before it was up)" : "");
        if (stopped_early) c.exit_code = 0;
        if (c.exit_code != 0) {
          stop_all((c.name + " failed").c_str());
        } else if (c.required) {
          stop_all((c.name + " finished (required)").c_str());
        }
      } else {
        any = true;
      }
    }
    if (!any) break;
    if (stop_requested().load()) stop_all("stop requested");
    if (stopping && !killed && std::chrono::steady_clock::now() >= kill_at) {
      for (Child& c : children) {
        if (c.running) {
          std::fprintf(stderr, "[launch] %s: still running after %.1f s, killing it\n",
                       c.name.c_str(), stop_timeout_s);
          kill(c.pid, SIGKILL);
        }
      }
      killed = true;
    }
    // Child exit is polled: a SIGCHLD-driven wait would need the same loop for the timeout.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  int code = 0;
  for (const Child& c : children) {
    if (c.exit_code != 0 && code == 0) code = c.exit_code;
  }
  std::fprintf(stderr, "[launch] %s: %s\n", launch_name.c_str(),
               code == 0 ? "all nodes finished cleanly" : "a node failed");
  return code;
}

}  // namespace stride::app
