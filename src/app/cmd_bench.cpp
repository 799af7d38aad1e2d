// `stride bench`: times the controller tick, the whole closed loop (with and without the run
// folder's logs) and bare mj_step (see bench/bench_measure.hpp for what each number is) and
// prints them as aligned lines or one JSON object.
#include <mujoco/mujoco.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "bench/bench_measure.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace {

// What `nproc` prints: the CPUs this process may run on.
int cpus_available() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return CPU_COUNT(&set);
  return static_cast<int>(std::thread::hardware_concurrency());
}

// x86 names the CPU in "model name"; ARM (the Raspberry Pi) in "Model" or "Hardware".
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, fallback;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    if (key == "model name") return value;
    if ((key == "Model" || key == "Hardware") && fallback.empty()) fallback = value;
  }
  return fallback.empty() ? "unknown" : fallback;
}

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double v = std::nan("");
  in >> v;
  return v;
}

std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return __VERSION__;
#endif
}

// The CMake build type is not passed to this file; what it changes is visible in the macros.
std::string build_type() {
  std::string s;
#if defined(__OPTIMIZE__) && defined(NDEBUG)
  s = "Release (optimized, NDEBUG)";
#elif defined(__OPTIMIZE__)
  s = "optimized with assertions";
#else
  s = "Debug (unoptimized)";
#endif
#if defined(__SANITIZE_ADDRESS__)
  s += " + ASan";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  s += " + ASan";
#endif
#endif
  return s;
}

// The Python environment's throughput (python/stride/bench.py), measured by running that module
// in a child /usr/bin/python3 with the build tree's module on its path, right after the closed
// loop: what the issue compares is the two in the same run on the same machine.
struct EnvBench {
  nlohmann::json steps_per_s = nullptr;
  nlohmann::json per_repetition = nullptr;
  nlohmann::json env_count = nullptr;
  std::string error;  // why there is no number ("" : measured)
};

EnvBench run_env_bench(const BenchArgs& args) {
  EnvBench b;
  const std::filesystem::path module_dir = STRIDE_PYTHON_DIR;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(module_dir / "stride" / "bench.py", ec)) {
    b.error = module_dir.string() + "/stride: no Python module (build the stride_python target)";
    return b;
  }
  char seconds[32], reps[16];
  std::snprintf(seconds, sizeof(seconds), "%g", args.settings.seconds);
  std::snprintf(reps, sizeof(reps), "%d", args.settings.repetitions);
  const std::vector<std::string> argv = {
      "/usr/bin/python3", "-m",    "stride.bench",  "--scenario", args.scenario,
      "--seconds",        seconds, "--repetitions", reps};
  int fd[2];
  if (pipe(fd) != 0) {
    b.error = "pipe failed";
    return b;
  }
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    b.error = "fork failed";
    return b;
  }
  if (pid == 0) {
    dup2(fd[1], STDOUT_FILENO);
    dup2(fd[1], STDERR_FILENO);
    close(fd[0]);
    close(fd[1]);
    setenv("PYTHONPATH", module_dir.c_str(), 1);
    setenv("PYTHONDONTWRITEBYTECODE", "1", 1);
    std::vector<char*> cargv;
    for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
    cargv.push_back(nullptr);
    execv(cargv[0], cargv.data());
    _exit(127);
  }
  close(fd[1]);
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd[0], buf, sizeof(buf));
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // The module prints one JSON line last; anything before it is Python's own output.
  while (!out.empty() && out.back() == '\n') out.pop_back();
  const std::size_t nl = out.find_last_of('\n');
  const std::string last_line = nl == std::string::npos ? out : out.substr(nl + 1);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    b.error = "python3 -m stride.bench failed: " + last_line;
    return b;
  }
  try {
    const auto j = nlohmann::json::parse(last_line);
    b.steps_per_s = j.at("env_steps_per_s");
    b.per_repetition = j.at("env_steps_per_s_per_repetition");
    b.env_count = j.at("env_count");
  } catch (const std::exception& e) {
    b.error = std::string("python3 -m stride.bench: unreadable output: ") + e.what();
  }
  return b;
}

struct Line {
  std::string name;
  nlohmann::json value;
  std::string unit;
  int decimals = 0;  // plain output only
};

std::vector<Line> result_lines(const BenchArgs& args, const bench::BenchResult& r,
                               const EnvBench& env, double wall_s) {
  auto num = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  // The closed loop's rate counts physics steps; the environment's steps are control cycles.
  const double cycles_per_s =
      r.physics_steps_per_cycle > 0 ? r.closed_loop_steps_per_s / r.physics_steps_per_cycle : NAN;
  nlohmann::json env_ratio = nullptr;
  if (env.steps_per_s.is_number() && std::isfinite(cycles_per_s) && cycles_per_s > 0.0) {
    env_ratio = env.steps_per_s.get<double>() / cycles_per_s;
  }
  return {
      {"scenario", args.scenario, "", 0},
      {"seconds", num(args.settings.seconds), "s (simulated, per timed window)", 2},
      {"repetitions", args.settings.repetitions, "(+1 warm-up, median reported)", 0},
      {"warmup_sim_s", num(r.warmup_sim_s), "s (simulated, before each window)", 3},
      {"control_rate_hz", num(r.control_rate_hz), "Hz", 0},
      {"physics_steps_per_control_cycle", r.physics_steps_per_cycle, "", 0},
      {"controller_update_samples", r.timed_cycles, "calls per repetition", 0},
      {"controller_update_ns_median", num(r.update.median_ns), "ns (replay)", 0},
      {"controller_update_ns_p90", num(r.update.p90_ns), "ns (replay)", 0},
      {"controller_update_ns_p99", num(r.update.p99_ns), "ns (replay)", 0},
      {"controller_update_ns_max", num(r.update.max_ns), "ns (replay)", 0},
      {"controller_update_live_ns_median", num(r.update_live.median_ns), "ns (in closed loop)", 0},
      {"controller_update_live_ns_p99", num(r.update_live.p99_ns), "ns (in closed loop)", 0},
      {"controller_update_live_ns_max", num(r.update_live.max_ns), "ns (in closed loop)", 0},
      {"replay_matches_live", r.replay_matches_live, "", 0},
      {"ik_iterations_mean", num(r.ik_iterations_mean), "per tick", 2},
      {"timer_overhead_ns", num(r.timer_overhead_ns), "ns (steady_clock::now pair)", 0},
      {"sim_closed_loop_steps_per_s", num(r.closed_loop_steps_per_s), "steps/s", 0},
      {"sim_closed_loop_cycles_per_s", num(cycles_per_s), "control cycles/s", 0},
      {"sim_closed_loop_logged_steps_per_s", num(r.closed_loop_logged_steps_per_s),
       "steps/s (+ cycles.csv, log.mcap; until closed)", 0},
      {"logged_over_closed_loop_ratio", num(r.logged_over_closed_loop), "x", 3},
      {"mj_step_raw_steps_per_s", num(r.raw_steps_per_s), "steps/s", 0},
      {"raw_over_closed_loop_ratio", num(r.raw_over_closed_loop), "x (zero control)", 2},
      {"mj_step_replay_steps_per_s", num(r.replay_steps_per_s), "steps/s (walk's own states)", 0},
      {"replay_over_closed_loop_ratio", num(r.replay_over_closed_loop), "x", 2},
      {"real_time_factor", num(r.real_time_factor), "x (closed loop)", 1},
      {"closed_loop_contacts_mean", num(r.closed_loop_contacts_mean), "contacts", 2},
      {"mj_step_raw_contacts_mean", num(r.raw_contacts_mean), "contacts (zero control)", 2},
      {"mj_step_replay_contacts_mean", num(r.replay_contacts_mean), "contacts", 2},
      {"log_csv_ns_per_cycle", num(r.log_csv_ns_per_cycle), "ns (cycles.csv, per cycle)", 0},
      {"log_mcap_ns_per_cycle", num(r.log_mcap_ns_per_cycle), "ns (log.mcap, all topics)", 0},
      {"log_closed_loop_ns_per_cycle", num(r.log_closed_loop_ns_per_cycle),
       "ns (logged - unlogged closed loop, per cycle)", 0},
      {"log_csv_bytes_per_cycle", num(r.log_csv_bytes_per_cycle), "bytes", 0},
      {"log_mcap_bytes_per_cycle", num(r.log_mcap_bytes_per_cycle), "bytes", 0},
      {"env_steps_per_s", env.steps_per_s,
       "steps/s (stride.envs.VecStrideWalk, 1 control period per step, one thread)", 0},
      {"env_count", env.env_count, "environments stepped per call", 0},
      {"env_over_closed_loop_ratio", env_ratio, "x (env steps / closed-loop control cycles)", 3},
      {"env_bench_error", env.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(env.error),
       "", 0},
      {"nproc", cpus_available(), "", 0},
      {"cpu_model", cpu_model(), "", 0},
      {"load_average_1min", num(load_average_1min()), "", 2},
      {"compiler", compiler(), "", 0},
      {"build_type", build_type(), "", 0},
      {"mujoco_version", mj_versionString(), "", 0},
      {"bench_wall_time_s", num(wall_s), "s", 2},
  };
}

void print_plain(const std::vector<Line>& lines) {
  for (const auto& l : lines) {
    std::string v;
    if (l.value.is_string()) {
      v = l.value.get<std::string>();
    } else if (l.value.is_boolean()) {
      v = l.value.get<bool>() ? "true" : "false";
    } else if (l.value.is_null()) {
      v = "n/a";
    } else {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.*f", l.decimals, l.value.get<double>());
      v = buf;
    }
    std::printf("%-34s %14s  %s\n", l.name.c_str(), v.c_str(), l.unit.c_str());
  }
}

void print_json(const std::vector<Line>& lines, const bench::BenchResult& r, const EnvBench& env) {
  nlohmann::json j;
  for (const auto& l : lines) j[l.name] = l.value;
  // The individual repetitions, to judge how noisy the medians are.
  j["per_repetition"] = {
      {"controller_update_ns_median", r.per_rep_update_median_ns},
      {"sim_closed_loop_steps_per_s", r.per_rep_closed_loop_steps_per_s},
      {"sim_closed_loop_logged_steps_per_s", r.per_rep_closed_loop_logged_steps_per_s},
      {"mj_step_raw_steps_per_s", r.per_rep_raw_steps_per_s},
      {"mj_step_replay_steps_per_s", r.per_rep_replay_steps_per_s},
      {"env_steps_per_s", env.per_repetition}};
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

int cmd_bench(const std::vector<std::string>& argv) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const BenchArgs args = parse_bench_args(argv);
  try {
    const runtime::Scenario scenario = runtime::load_scenario(
        runtime::resolve_scenario(args.scenario), std::vector<runtime::Override>{});
    builtin::validate(builtin::make_registry(), scenario);
    const auto t0 = std::chrono::steady_clock::now();
    const bench::BenchResult r = bench::run_bench(scenario, args.settings);
    const EnvBench env = run_env_bench(args);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto lines = result_lines(args, r, env, wall_s);
    if (args.json) {
      print_json(lines, r, env);
    } else {
      print_plain(lines);
    }
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride bench: %s\n", e.what());
    return 2;
  } catch (const bench::BenchWalkError& e) {
    std::fprintf(stderr, "stride bench: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride bench: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
