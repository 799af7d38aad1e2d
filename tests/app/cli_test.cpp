// `stride sim` and `stride help` as a user runs them: the real executable in a scratch working
// directory, its exit code (0 ok, 1 fell, 2 bad input), its one-line stdout, its one-line stderr
// naming file, key and allowed range, and the run folder it writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kConfigDir = STRIDE_CONFIG_DIR;
const std::string kRigidWalk = (kConfigDir / "scenarios" / "rigid_walk.yaml").string();

using stride::testing_support::CliRun;
using stride::testing_support::CountLines;
using stride::testing_support::ReadFile;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override { work = stride::testing_support::FreshTestDir("stride_cli_test"); }

  /// Runs `stride <args>` in the scratch directory (the shell does the quoting of `args`).
  CliRun Stride(const std::string& args) const {
    return stride::testing_support::RunStride(work, args);
  }

  /// A one-line error on stderr, nothing on stdout, exit code 2.
  static void ExpectBadInput(const CliRun& r) {
    EXPECT_EQ(r.exit_code, 2) << "stderr: " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << "stderr: " << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_THAT(r.err, StartsWith("stride"));
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("stride sim: stride sim:"))) << "doubled prefix";
  }

  fs::path work;
};

TEST_F(CliTest, SimRunsAndWritesRunFolder) {
  const CliRun r = Stride("sim '" + kRigidWalk + "' --duration 3 --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_THAT(r.out, StartsWith("rigid_walk: "));
  EXPECT_THAT(r.out, HasSubstr("out"));
  EXPECT_EQ(r.err, "");
  for (const char* file : {"summary.json", "config.yaml", "cycles.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(work / "out" / file)) << file;
  }
  const auto j = nlohmann::json::parse(ReadFile(work / "out" / "summary.json"), nullptr, false);
  ASSERT_TRUE(j.is_object());
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_NEAR(j["duration_s"].get<double>(), 3.0, 1e-6);
  EXPECT_EQ(CountLines(ReadFile(work / "out" / "cycles.csv")), 1 + 3000);
}

// Without --out the run folder is runs/<scenario name> under the working directory; a scenario
// can be named instead of given as a path.
TEST_F(CliTest, SimByNameWritesDefaultRunFolder) {
  const CliRun r = Stride("sim rigid_walk --duration 1 --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(work / "runs" / "rigid_walk" / "summary.json"));
  const auto j = nlohmann::json::parse(ReadFile(work / "runs" / "rigid_walk" / "summary.json"),
                                       nullptr, false);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["seed"].get<int>(), 3);
}

// `stride sim <run>/config.yaml` reruns a run: the same per-cycle log, byte for byte.
TEST_F(CliTest, RunFolderConfigRerunsIdentically) {
  ASSERT_EQ(Stride("sim '" + kRigidWalk + "' --duration 2 --seed 5 --out first").exit_code, 0);
  const CliRun r = Stride("sim first/config.yaml --out again");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadFile(work / "first" / "cycles.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_TRUE(csv == ReadFile(work / "again" / "cycles.csv"));
}

TEST_F(CliTest, NoLogWritesNothing) {
  const CliRun r = Stride("sim '" + kRigidWalk + "' --duration 1 --no-log --out out");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1);
  EXPECT_FALSE(fs::exists(work / "out"));
}

TEST_F(CliTest, MisspelledSetKeyNamesKeyAndSuggestsFix) {
  const CliRun r = Stride("sim '" + kRigidWalk + "' --duration 1 --set controller.hlip.z0=0.3");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("controller.hlip.z0"));
  EXPECT_THAT(r.err, HasSubstr("z0_m"));
  EXPECT_THAT(r.err, HasSubstr("--set"));
}

TEST_F(CliTest, OutOfRangeSetNamesSourceKeyAndRange) {
  const CliRun r = Stride("sim '" + kRigidWalk + "' --duration 1 --set controller.hlip.z0_m=5");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("--set"));
  EXPECT_THAT(r.err, HasSubstr("controller.hlip.z0_m"));
  EXPECT_THAT(r.err, HasSubstr("[0.15, 0.6]"));
  EXPECT_FALSE(fs::exists(work / "runs")) << "nothing may be written for bad input";
}

TEST_F(CliTest, BadDurationIsRejectedWithRange) {
  const CliRun r = Stride("sim '" + kRigidWalk + "' --duration -1");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("scenario.duration_s"));
}

// A user's own scenario file with a typo: the error names that file and the key.
TEST_F(CliTest, MisspelledKeyInYamlFileNamesFileAndKey) {
  const fs::path scenario = work / "my_walk.yaml";
  std::ofstream(scenario) << "scenario:\n"
                             "  name: my_walk\n"
                             "  duration_s: 1\n"
                             "  seed: 1\n"
                             "robot:\n"
                             "  include: "
                          << (kConfigDir / "robot" / "stride.yaml").string()
                          << "\n"
                             "controller:\n"
                             "  include: "
                          << (kConfigDir / "controller" / "hlip_walk.yaml").string()
                          << "\n"
                             "  hlip:\n"
                             "    velocity_desried_mps: 0.1\n"
                             "sim:\n"
                             "  include: "
                          << (kConfigDir / "sim" / "default.yaml").string() << "\n";
  // The file without the typo is a valid scenario (so the typo is what the error is about).
  {
    std::string good = ReadFile(scenario);
    good.replace(good.find("desried"), 7, "desired");
    std::ofstream(work / "good.yaml") << good;
    EXPECT_EQ(Stride("sim good.yaml --no-log").exit_code, 0);
  }
  const CliRun r = Stride("sim my_walk.yaml");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("my_walk.yaml"));
  EXPECT_THAT(r.err, HasSubstr("controller.hlip.velocity_desried_mps"));
  EXPECT_THAT(r.err, HasSubstr("velocity_desired_mps"));  // the suggestion
}

TEST_F(CliTest, OutOfRangeValueInYamlFileNamesFile) {
  std::string text = ReadFile(kRigidWalk);
  for (const char* inc :
       {"../robot/", "../world/", "../rig/", "../controller/", "../sim/", "../log/"}) {
    const auto at = text.find(inc);
    ASSERT_NE(at, std::string::npos) << inc;
    text.replace(at, 3, (kConfigDir / "").string());
  }
  const auto at = text.find("z0_m: 0.34");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "z0_m: 0.05");
  std::ofstream(work / "low.yaml") << text;
  const CliRun r = Stride("sim low.yaml");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("low.yaml"));
  EXPECT_THAT(r.err, HasSubstr("controller.hlip.z0_m"));
  EXPECT_THAT(r.err, HasSubstr("[0.15, 0.6]"));
}

TEST_F(CliTest, MissingFileNamesThePath) {
  const CliRun r = Stride("sim no/such/dir/walk.yaml");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("no/such/dir/walk.yaml"));
}

TEST_F(CliTest, MissingIncludeNamesTheIncludedPath) {
  std::ofstream(work / "broken.yaml") << "scenario:\n  name: broken\n  duration_s: 1\n  seed: 1\n"
                                         "robot:\n  include: robot_missing.yaml\n";
  const CliRun r = Stride("sim broken.yaml");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("robot_missing.yaml"));
}

TEST_F(CliTest, UnknownScenarioNameListsKnownScenarios) {
  const CliRun r = Stride("sim no_such_scenario");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("no_such_scenario"));
  EXPECT_THAT(r.err, HasSubstr("rigid_walk"));
}

TEST_F(CliTest, UnknownOptionIsRejected) {
  const CliRun r = Stride("sim rigid_walk --duraton 3");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("--duraton"));
}

TEST_F(CliTest, OptionWithoutValueIsRejected) {
  const CliRun r = Stride("sim rigid_walk --duration");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("--duration"));
}

TEST_F(CliTest, SetWithoutEqualsIsRejected) {
  const CliRun r = Stride("sim rigid_walk --set controller.hlip.z0_m");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("key=value"));
}

TEST_F(CliTest, MissingScenarioArgumentIsRejected) {
  const CliRun r = Stride("sim --duration 1");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("missing"));
}

TEST_F(CliTest, TwoScenariosAreRejected) {
  const CliRun r = Stride("sim rigid_walk rigid_walk");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("unexpected argument"));
}

// ---- pushes the rig cannot make, lists through --set, --push ----

// A push beyond the rig's thrust is bad input: one line naming the option, the key and the rig's
// limit, and nothing is run or written.
TEST_F(CliTest, PushBeyondTheRigsThrustIsRefused) {
  const CliRun r = Stride("sim rigid_walk --push fore:40");
  ExpectBadInput(r);
  EXPECT_EQ(r.err,
            "stride sim: --push fore:40: sim.disturbances.0.magnitude_N: 40 N is beyond the "
            "horizontal propeller's thrust (12.47 N at full throttle, rig.thrust_curve)\n");
  EXPECT_FALSE(fs::exists(work / "runs"));
}

TEST_F(CliTest, ListSetAgainstThePropellersMountingIsRefused) {
  const CliRun r = Stride(
      "sim rigid_walk --set 'sim.disturbances=[{propeller: horizontal, type: step, start_s: 0.5, "
      "magnitude_N: -3}]'");
  ExpectBadInput(r);
  EXPECT_EQ(r.err,
            "stride sim: --set: sim.disturbances.0.magnitude_N: -3 N pushes against the horizontal "
            "propeller's mounting (rig.horizontal.direction 1 thrusts +x only); mount it the other "
            "way round (rig.horizontal.direction: -1) to push -x\n");
}

TEST_F(CliTest, BadPushShorthandIsOneLine) {
  const CliRun r = Stride("sim rigid_walk --push sideways:3");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, StartsWith("stride sim: --push sideways:3: 'sideways' is not a direction"));
}

// The one run: a pulse from --push is what the run pushes and what its config.yaml shows.
TEST_F(CliTest, PushRunsThePulseItNames) {
  const CliRun r = Stride("sim rigid_walk --duration 1 --push aft:3@0.5/0.2 --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string config = ReadFile(work / "out" / "config.yaml");
  EXPECT_THAT(config, HasSubstr("disturbances: [{propeller: horizontal, type: pulse, start_s: "
                                "0.5, magnitude_N: -3, duration_s: 0.2}]"));
  EXPECT_THAT(config, HasSubstr("horizontal:\n    direction: -1\n"));
  std::istringstream csv(ReadFile(work / "out" / "cycles.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, line, ',');) names.push_back(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t t_col = column("time_s"), request_col = column("push_request_x_N"),
                    force_col = column("push_force_x_N");
  int during = 0;
  double strongest = 0.0;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    for (std::istringstream cells(line); std::getline(cells, line, ',');)
      row.push_back(std::atof(line.c_str()));
    const double t = row[t_col];
    const bool on = t >= 0.5 + 1e-6 && t < 0.7 - 1e-6;
    const bool off = t < 0.5 - 1e-6 || t >= 0.7 + 1e-6;
    if (on) {
      EXPECT_DOUBLE_EQ(row[request_col], -3.0) << "t " << t;
      ++during;
    }
    if (off) EXPECT_DOUBLE_EQ(row[request_col], 0.0) << "t " << t;
    EXPECT_LE(row[force_col], 0.0) << "t " << t;  // the -x mounting pushes -x only
    strongest = std::min(strongest, row[force_col]);
  }
  EXPECT_GE(during, 195);
  EXPECT_LT(strongest, -2.5);  // the propeller spun up (0.05 s lag) within the 0.2 s pulse
}

// A run whose robot falls exits 1 (not 2: the input was fine), and says so on stdout and in
// summary.json. No joint stiffness and no feed-forward: the robot collapses at touchdown.
TEST_F(CliTest, FallExitsWithOne) {
  const CliRun r = Stride(
      "sim rigid_walk --duration 4 --out out"
      " --set controller.joint_pd.kp_hip_Nm_per_rad=0"
      " --set controller.joint_pd.kp_knee_Nm_per_rad=0"
      " --set controller.joint_pd.gravity_compensation=false");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(CountLines(r.out), 1);
  EXPECT_THAT(r.out, HasSubstr("FELL"));
  const auto j = nlohmann::json::parse(ReadFile(work / "out" / "summary.json"), nullptr, false);
  ASSERT_TRUE(j.is_object());
  EXPECT_TRUE(j["fell"].get<bool>());
  EXPECT_EQ(j["final_state"], "fallen");
}

TEST_F(CliTest, HelpPrintsUsage) {
  const CliRun r = Stride("help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, HasSubstr("usage: stride"));
  EXPECT_THAT(r.out, HasSubstr("sim"));
  EXPECT_THAT(r.out, HasSubstr("exit codes"));
  EXPECT_EQ(r.err, "");
}

// Every command's --help (and -h) is its usage on stdout, exit code 0, nothing run.
TEST_F(CliTest, CommandHelpGoesToStdout) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sim --help", "usage: stride sim "},
      {"sim rigid_walk -h", "usage: stride sim "},
      {"help sim", "usage: stride sim "},
      {"node sim --help", "usage: stride node sim "}};
  for (const auto& [args, usage] : cases) {
    const CliRun r = Stride(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_THAT(r.out, HasSubstr(usage)) << args;
    EXPECT_THAT(r.out, HasSubstr("--duration S")) << args;
    EXPECT_EQ(r.err, "") << args;
  }
  EXPECT_FALSE(fs::exists(work / "runs")) << "--help runs nothing";
}

TEST_F(CliTest, VersionPrintsTheProjectVersion) {
  const CliRun r = Stride("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.out, ::testing::MatchesRegex("stride [0-9]+\\.[0-9]+\\.[0-9]+\n"));
  EXPECT_EQ(r.err, "");
}

// A usage error names the command and where its options are described.
TEST_F(CliTest, UsageErrorPointsToTheCommandsHelp) {
  const CliRun r = Stride("node sim rigid_walk --dry-run");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, StartsWith("stride node sim: --dry-run: unknown option"));
  EXPECT_THAT(r.err, HasSubstr("(see: stride node sim --help)"));
}

TEST_F(CliTest, UnknownCommandAndNoArgumentsAreBadInput) {
  const CliRun unknown = Stride("simulate rigid_walk");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("simulate"));
  const CliRun none = Stride("");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("usage"));
}

}  // namespace
