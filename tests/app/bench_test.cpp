// `stride bench` end to end: the real executable, a short run, its JSON and its exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
};

// Runs the stride executable with `args`; stdout is captured, stderr discarded.
ProcessResult run_stride(const std::string& args) {
  const std::string cmd = std::string("'") + STRIDE_EXE + "' " + args + " 2>/dev/null";
  ProcessResult r;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// One short bench shared by the tests that read its JSON (a run takes about a second).
const nlohmann::json& short_bench() {
  static const nlohmann::json j = [] {
    const ProcessResult r = run_stride("bench --json --seconds 1");
    EXPECT_EQ(r.exit_code, 0);
    return nlohmann::json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  }();
  return j;
}

TEST(BenchTest, JsonHasPositiveFiniteMeasurements) {
  const nlohmann::json& j = short_bench();
  ASSERT_TRUE(j.is_object()) << "stdout is not one JSON object";
  for (const char* key :
       {"controller_update_ns_median", "controller_update_ns_p90", "controller_update_ns_p99",
        "controller_update_ns_max", "controller_update_live_ns_median",
        "controller_update_live_ns_p99", "ik_iterations_mean", "sim_closed_loop_steps_per_s",
        "sim_closed_loop_logged_steps_per_s", "logged_over_closed_loop_ratio",
        "mj_step_raw_steps_per_s", "raw_over_closed_loop_ratio", "mj_step_replay_steps_per_s",
        "replay_over_closed_loop_ratio", "real_time_factor", "nproc"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    ASSERT_TRUE(j[key].is_number()) << key << " = " << j[key].dump();
    const double v = j[key].get<double>();
    EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key << " = " << v;
  }
  for (const char* key : {"cpu_model", "compiler", "build_type", "mujoco_version"}) {
    ASSERT_TRUE(j.contains(key) && j[key].is_string()) << key;
    EXPECT_FALSE(j[key].get<std::string>().empty()) << key;
  }
  EXPECT_EQ(j["seconds"].get<double>(), 1.0);
  EXPECT_EQ(j["repetitions"].get<int>(), 5);                   // the default
  EXPECT_EQ(j["controller_update_samples"].get<int>(), 1000);  // 1 s at the 1 kHz control rate
  EXPECT_TRUE(j["replay_matches_live"].get<bool>())
      << "the replayed controller did not go through the live run's states";
}

TEST(BenchTest, LoggedClosedLoopIsReportedPerRepetition) {
  // The logged closed loop runs in every repetition next to the unlogged one. How close the two
  // are is the benchmark's finding (a speed target), not something a timed unit test can hold
  // on a busy machine; what must hold is that both are there and their difference is a number.
  const nlohmann::json& j = short_bench();
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j.contains("log_closed_loop_ns_per_cycle"));
  ASSERT_TRUE(j["log_closed_loop_ns_per_cycle"].is_number())
      << j["log_closed_loop_ns_per_cycle"].dump();  // logged - unlogged: noise may make it < 0
  EXPECT_TRUE(std::isfinite(j["log_closed_loop_ns_per_cycle"].get<double>()));
  const nlohmann::json& reps = j["per_repetition"];
  ASSERT_TRUE(reps.contains("sim_closed_loop_logged_steps_per_s"));
  ASSERT_EQ(reps["sim_closed_loop_logged_steps_per_s"].size(), 5u);
  ASSERT_EQ(reps["sim_closed_loop_steps_per_s"].size(), 5u);
  for (const auto& v : reps["sim_closed_loop_logged_steps_per_s"]) {
    EXPECT_TRUE(v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() > 0.0)
        << v.dump();
  }
}

TEST(BenchTest, TheEnvironmentIsMeasuredInTheSameRun) {
  // stride.envs.VecStrideWalk's steps per second (python/stride/bench.py in a child python3),
  // beside the closed loop's control cycles. The ratio's target (>= 0.7) is the benchmark's
  // finding on a quiet machine, not a unit test's; the bookkeeping must hold.
  const nlohmann::json& j = short_bench();
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j["env_bench_error"].is_null()) << j["env_bench_error"].dump();
  ASSERT_TRUE(j["env_steps_per_s"].is_number()) << j["env_steps_per_s"].dump();
  EXPECT_GT(j["env_steps_per_s"].get<double>(), 0.0);
  EXPECT_EQ(j["env_count"].get<int>(), 8);
  EXPECT_NEAR(j["sim_closed_loop_cycles_per_s"].get<double>(),
              j["sim_closed_loop_steps_per_s"].get<double>() /
                  j["physics_steps_per_control_cycle"].get<double>(),
              1e-6 * j["sim_closed_loop_cycles_per_s"].get<double>());
  EXPECT_NEAR(j["env_over_closed_loop_ratio"].get<double>(),
              j["env_steps_per_s"].get<double>() / j["sim_closed_loop_cycles_per_s"].get<double>(),
              1e-9);
  ASSERT_EQ(j["per_repetition"]["env_steps_per_s"].size(), 5u);
}

TEST(BenchTest, PercentilesAreOrdered) {
  const nlohmann::json& j = short_bench();
  ASSERT_TRUE(j.is_object());
  const double med = j["controller_update_ns_median"].get<double>();
  const double p90 = j["controller_update_ns_p90"].get<double>();
  const double p99 = j["controller_update_ns_p99"].get<double>();
  const double max = j["controller_update_ns_max"].get<double>();
  EXPECT_LE(med, p90);
  EXPECT_LE(p90, p99);
  EXPECT_LE(p99, max);
}

TEST(BenchTest, ClosedLoopFiguresAreConsistent) {
  // Speed relations (closed loop vs bare mj_step) are measurements, not test assertions: on a
  // loaded CI machine they can flip. What must hold is the bookkeeping between the figures.
  const nlohmann::json& j = short_bench();
  ASSERT_TRUE(j.is_object());
  EXPECT_GT(j["replay_over_closed_loop_ratio"].get<double>(), 0.0);  // median of per-run ratios
  // Physics steps per wall second and real-time factor are one number in two units.
  EXPECT_NEAR(j["sim_closed_loop_steps_per_s"].get<double>(),
              j["real_time_factor"].get<double>() * j["control_rate_hz"].get<double>() *
                  j["physics_steps_per_control_cycle"].get<double>(),
              1e-6 * j["sim_closed_loop_steps_per_s"].get<double>());
}

TEST(BenchTest, PlainOutputHasAlignedLines) {
  const ProcessResult r = run_stride("bench --seconds 0.2 --repetitions 1");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("controller_update_ns_median"), std::string::npos);
  EXPECT_NE(r.out.find("sim_closed_loop_steps_per_s"), std::string::npos);
  EXPECT_NE(r.out.find("sim_closed_loop_logged_steps_per_s"), std::string::npos);
  EXPECT_NE(r.out.find("mj_step_raw_steps_per_s"), std::string::npos);
  EXPECT_EQ(r.out.find('{'), std::string::npos) << "plain output must not be JSON";
}

TEST(BenchTest, BadArgumentsExitTwo) {
  EXPECT_EQ(run_stride("bench --bogus").exit_code, 2);
  EXPECT_EQ(run_stride("bench --seconds").exit_code, 2);
  EXPECT_EQ(run_stride("bench --seconds abc").exit_code, 2);
  EXPECT_EQ(run_stride("bench --seconds -1").exit_code, 2);
  EXPECT_EQ(run_stride("bench --seconds nan").exit_code, 2);
  EXPECT_EQ(run_stride("bench --repetitions 2.5").exit_code, 2);
  EXPECT_EQ(run_stride("bench --scenario no_such_scenario").exit_code, 2);
}

}  // namespace
