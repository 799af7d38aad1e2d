// `stride sweep` as a user runs it: the real executable in a scratch working directory, short
// cells (a few simulated seconds each), the table it writes, resumption without reruns, fail-fast
// validation, sharding plus collect, a falling cell, and Ctrl-C.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using stride::testing_support::CliRun;
using stride::testing_support::CountLines;
using stride::testing_support::ReadFile;

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override { work = stride::testing_support::FreshTestDir("stride_sweep_test"); }

  CliRun Stride(const std::string& args) const {
    return stride::testing_support::RunStride(work, args);
  }

  /// Writes sweep.yaml (scenario rigid_walk by name) with the given parameters block.
  void WriteSweep(const std::string& parameters, const std::string& extra =
                                                     "seeds: [1]\n  "
                                                     "duration_s: 3\n") {
    std::ofstream(work / "sweep.yaml") << "sweep:\n"
                                          "  name: tiny\n"
                                          "  scenarios: [rigid_walk]\n"
                                          "  parameters:\n"
                                       << parameters << "  " << extra;
  }

  json Table(const std::string& dir) const {
    return json::parse(ReadFile(work / dir / "table.json"), nullptr, false);
  }

  fs::path work;
};

const char* kTwoSpeeds = "    controller.hlip.velocity_desired_mps: [0.1, 0.2]\n";

// Rows of a table.json without the columns that measure the machine, not the run.
json WithoutWallTime(json table) {
  for (auto& row : table["rows"]) {
    row.erase("wall_time_s");
    row.erase("real_time_factor");
  }
  return table["rows"];
}

TEST_F(SweepTest, RunsCellsWritesTableAndResumesWithoutRerunning) {
  WriteSweep(kTwoSpeeds);
  CliRun r = Stride("sweep sweep.yaml --no-log --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("ran 2, skipped 0"));

  const std::string csv = ReadFile(work / "out" / "table.csv");
  ASSERT_EQ(CountLines(csv), 3) << csv;
  EXPECT_THAT(csv,
              StartsWith("cell,scenario,seed,controller.hlip.velocity_desired_mps,exit_code,"));
  for (const char* column : {",mean_velocity_mps", ",output_rms.pitch", ",fell", ",steps"}) {
    EXPECT_THAT(csv.substr(0, csv.find('\n')), HasSubstr(column));
  }
  const json table = Table("out");
  ASSERT_TRUE(table.is_object());
  ASSERT_EQ(table["rows"].size(), 2u);
  const json& slow = table["rows"][0];
  EXPECT_EQ(slow["cell"], "rigid_walk__velocity_desired_mps=0.1__seed1");
  EXPECT_EQ(slow["scenario"], "rigid_walk");
  EXPECT_EQ(slow["seed"], 1);
  EXPECT_DOUBLE_EQ(slow["controller.hlip.velocity_desired_mps"].get<double>(), 0.1);
  EXPECT_EQ(slow["exit_code"], 0);
  EXPECT_DOUBLE_EQ(slow["velocity_desired_mps"].get<double>(), 0.1);
  EXPECT_NEAR(slow["duration_s"].get<double>(), 3.0, 1e-9);

  std::map<std::string, fs::file_time_type> mtimes;
  for (const auto& row : table["rows"]) {
    const fs::path cell = work / "out" / "cells" / row["cell"].get<std::string>();
    for (const char* f : {"summary.json", "config.yaml", "stdout.txt", "stderr.txt", "cell.json"}) {
      EXPECT_TRUE(fs::is_regular_file(cell / f)) << cell << " " << f;
    }
    EXPECT_FALSE(fs::exists(cell / "cycles.csv")) << "--no-log";
    mtimes[row["cell"]] = fs::last_write_time(cell / "summary.json");
  }

  // The same sweep again: nothing reruns, the table is rewritten with the same rows.
  r = Stride("sweep sweep.yaml --no-log --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ran 0, skipped 2"));
  EXPECT_THAT(r.err, HasSubstr("skipped 2"));
  for (const auto& [cell, mtime] : mtimes) {
    EXPECT_EQ(fs::last_write_time(work / "out" / "cells" / cell / "summary.json"), mtime) << cell;
  }
  EXPECT_EQ(Table("out"), table);

  // One value changed: exactly that cell runs; the other keeps its folder untouched.
  WriteSweep("    controller.hlip.velocity_desired_mps: [0.1, 0.15]\n");
  r = Stride("sweep sweep.yaml --no-log --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ran 1, skipped 1"));
  const std::string kept = "rigid_walk__velocity_desired_mps=0.1__seed1";
  EXPECT_EQ(fs::last_write_time(work / "out" / "cells" / kept / "summary.json"), mtimes[kept]);
  const json changed = Table("out");
  ASSERT_EQ(changed["rows"].size(), 2u);
  EXPECT_EQ(changed["rows"][1]["cell"], "rigid_walk__velocity_desired_mps=0.15__seed1");
  EXPECT_DOUBLE_EQ(changed["rows"][1]["velocity_desired_mps"].get<double>(), 0.15);
}

// The resumption check compares resolved configurations, not only ids: a changed duration keeps
// every id but reruns every cell.
TEST_F(SweepTest, ChangedDurationRerunsCellsWithTheSameIds) {
  WriteSweep(kTwoSpeeds);
  ASSERT_EQ(Stride("sweep sweep.yaml --no-log --out out").exit_code, 0);
  WriteSweep(kTwoSpeeds, "seeds: [1]\n  duration_s: 2\n");
  const CliRun r = Stride("sweep sweep.yaml --no-log --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ran 2, skipped 0"));
  EXPECT_NEAR(Table("out")["rows"][0]["duration_s"].get<double>(), 2.0, 1e-9);
}

TEST_F(SweepTest, MisspelledParameterKeyFailsBeforeAnyCellRuns) {
  // The first value is valid in every respect; only the second parameter's key is wrong.
  WriteSweep(std::string(kTwoSpeeds) + "    controller.hlip.z0: [0.3]\n");
  const CliRun r = Stride("sweep sweep.yaml --no-log --out out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("stride sweep: "));
  EXPECT_THAT(r.err, HasSubstr("sweep.yaml"));
  EXPECT_THAT(r.err, HasSubstr("controller.hlip.z0"));
  EXPECT_THAT(r.err, HasSubstr("did you mean controller.hlip.z0_m?"));
  EXPECT_FALSE(fs::exists(work / "out")) << "nothing may run or be written";
}

TEST_F(SweepTest, BadSweepFileAndArgumentsExitTwoWithOneLine) {
  struct Case {
    std::string sweep;  // the sweep: block's body
    std::string args;
    std::string expect;  // in the error line
  };
  const std::vector<Case> cases = {
      {"  name: x\n  scenarios: [rigid_walk]\n  sedes: [1]\n", "", "sweep.sedes: unknown key"},
      {"  name: x\n  scenarios: [rigid_walk]\n  seeds: [1, -2]\n", "", "sweep.seeds"},
      {"  name: x\n  scenarios: [rigid_wlk]\n", "", "known scenarios: "},
      {"  name: x\n  scenarios: [rigid_walk]\n  duration_s: 0\n", "", "[0.01, 36000]"},
      {"  name: x\n  scenarios: [rigid_walk]\n  parameters:\n    controller.hlip.z0_m: [0.3, 5]\n",
       "", "controller.hlip.z0_m: 5 out of range, must be a number in [0.15, 0.6]"},
      {"  name: x\n  scenarios: [rigid_walk]\n", "--shard 2/2", "--shard"},
      {"  name: x\n  scenarios: [rigid_walk]\n", "--jobs 0", "--jobs"},
  };
  for (const auto& c : cases) {
    std::ofstream(work / "bad.yaml") << "sweep:\n" << c.sweep;
    const CliRun r = Stride("sweep bad.yaml --out out " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.sweep << c.args;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expect));
    EXPECT_FALSE(fs::exists(work / "out"));
  }
}

TEST_F(SweepTest, DryRunListsCellsAndRunsNothing) {
  WriteSweep(kTwoSpeeds, "seeds: [1, 2, 3]\n  duration_s: 3\n");
  const CliRun r = Stride("sweep sweep.yaml --dry-run --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 6) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0\trigid_walk__velocity_desired_mps=0.1__seed1\tto run\n"));
  EXPECT_THAT(r.out, HasSubstr("5\trigid_walk__velocity_desired_mps=0.2__seed3\tto run\n"));
  EXPECT_FALSE(fs::exists(work / "out"));
}

// The shipped fidelity sensitivity sweep (docs/simulation.md, "Sensitivity") still names keys
// the scenario has: its 27 settings x 2 seeds load, in grid order.
TEST_F(SweepTest, ShippedFidelitySweepExpands) {
  const CliRun r = Stride("sweep " + std::string(STRIDE_CONFIG_DIR) +
                          "/sweeps/fidelity_sensitivity.yaml --dry-run --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 54) << r.out;
  EXPECT_THAT(r.out, HasSubstr("0\trigid_walk__rotor_inertia_kgm2=0.0__coulomb_friction_Nm=0.0__"
                               "link_latency_s=0.0__seed1\tto run\n"));
  EXPECT_FALSE(fs::exists(work / "out"));
}

// Two shards into one folder, then --collect: the same table as one unsharded sweep.
TEST_F(SweepTest, ShardsPlusCollectEqualTheUnshardedTable) {
  WriteSweep("    controller.hlip.velocity_desired_mps: [0.0, 0.1, 0.2]\n",
             "seeds: [4]\n  duration_s: 2\n");
  ASSERT_EQ(Stride("sweep sweep.yaml --no-log --out whole").exit_code, 0);

  CliRun r = Stride("sweep sweep.yaml --no-log --out sharded --shard 0/2 --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("2 cells, ran 2"));
  EXPECT_EQ(Table("sharded")["rows"].size(), 2u) << "each shard merges what exists";
  r = Stride("sweep sweep.yaml --no-log --out sharded --shard 1/2 --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("1 cells, ran 1"));
  fs::remove(work / "sharded" / "table.json");
  r = Stride("sweep sweep.yaml --out sharded --collect");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("collected 3 of 3 cells"));

  const json whole = Table("whole"), sharded = Table("sharded");
  ASSERT_EQ(whole["rows"].size(), 3u);
  EXPECT_EQ(whole["columns"], sharded["columns"]);
  EXPECT_EQ(WithoutWallTime(whole), WithoutWallTime(sharded));
}

// A cell whose robot falls (no knee stiffness: the stance knee buckles) is a result with exit code
// 1; the other cells run.
// Without --no-log the children are `stride sim` itself, so the cells also hold cycles.csv.
TEST_F(SweepTest, FallingCellIsRecordedAndDoesNotStopTheSweep) {
  WriteSweep("    controller.joint_pd.kp_knee_Nm_per_rad: [0, 40]\n");
  const CliRun r = Stride("sweep sweep.yaml --out out --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("1 fell, 0 failed"));
  const json table = Table("out");
  ASSERT_EQ(table["rows"].size(), 2u);
  EXPECT_EQ(table["rows"][0]["cell"], "rigid_walk__kp_knee_Nm_per_rad=0__seed1");
  EXPECT_EQ(table["rows"][0]["exit_code"], 1);
  EXPECT_EQ(table["rows"][0]["fell"], true);
  EXPECT_EQ(table["rows"][1]["exit_code"], 0);
  EXPECT_EQ(table["rows"][1]["fell"], false);
  const fs::path fallen = work / "out" / "cells" / "rigid_walk__kp_knee_Nm_per_rad=0__seed1";
  EXPECT_TRUE(fs::is_regular_file(fallen / "cycles.csv"));
  EXPECT_THAT(ReadFile(fallen / "stdout.txt"), HasSubstr("FELL"));
}

// Ctrl-C: launching stops, the running child is killed, finished cells stay and are not rerun.
TEST_F(SweepTest, InterruptKeepsFinishedCellsAndResumes) {
  WriteSweep("    controller.hlip.velocity_desired_mps: [0.0, 0.1, 0.2, 0.3]\n",
             "seeds: [1]\n  duration_s: 8\n");
  const std::string first = "rigid_walk__velocity_desired_mps=0.0__seed1";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (chdir(work.c_str()) != 0) _exit(99);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execl(STRIDE_EXE, "stride", "sweep", "sweep.yaml", "--no-log", "--out", "out", "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(98);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(work / "out" / "cells" / first / "cell.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::size_t finished = Table("out")["rows"].size();
  EXPECT_GE(finished, 1u);
  EXPECT_LT(finished, 4u);

  const CliRun r = Stride("sweep sweep.yaml --no-log --out out --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ran " + std::to_string(4 - finished) + ", skipped " +
                               std::to_string(finished)));
  EXPECT_EQ(Table("out")["rows"].size(), 4u);
}

}  // namespace
