// `stride evaluate` as a user runs it: a tiny benchmark of short trials (its scorecard, a rerun
// that runs nothing, shards plus --collect equal to one run), bad input, and the shipped
// benchmark's --quick battery with the three built-in controllers (what CI runs).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using stride::testing_support::CliRun;
using stride::testing_support::CountLines;
using stride::testing_support::ReadFile;
using ::testing::HasSubstr;

class EvaluateCliTest : public ::testing::Test {
 protected:
  void SetUp() override { work = stride::testing_support::FreshTestDir("stride_evaluate_cli"); }
  CliRun Stride(const std::string& args) const {
    return stride::testing_support::RunStride(work, args);
  }
  json Card(const std::string& dir) const {
    return json::parse(ReadFile(work / dir / "scorecard.json"), nullptr, false);
  }
  void WriteTiny() const {
    std::ofstream(work / "bench.yaml")
        << "benchmark:\n"
           "  name: tiny\n"
           "  trials: 2\n"
           "  seed_base: 1\n"
           "  controllers:\n"
           "    - {name: fixed, scenario: rigid_walk}\n"
           "    - {name: raibert, scenario: raibert_walk}\n"
           "  speed:\n"
           "    duration_s: 4\n"
           "    speeds_mps: [0.2]\n"
           "    max_velocity_error_mps: 1.0\n"
           "  mismatch:\n"
           "    duration_s: 4\n"
           "    speed_mps: 0.2\n"
           "    max_velocity_error_mps: 1.0\n"
           "    ranges: {mass_scale: [0.9, 1.1], inertia_scale: [0.9, 1.1], com_offset_m: 0.005,\n"
           "             link_length_scale: [0.99, 1.01], motor_constant_scale: [0.95, 1.05],\n"
           "             rotor_inertia_scale: [0.5, 1.5], coulomb_friction_scale: [0.5, 1.5],\n"
           "             latency_s: [0.001, 0.004]}\n";
  }
  fs::path work;
};

// Every headline field exists for every controller, numbers or null.
void ExpectHeadlineFields(const json& controller) {
  const json& h = controller["headline"];
  for (const char* key : {"held_push_95_N", "pulse_1s_95_N"}) {
    ASSERT_TRUE(h.contains(key)) << key;
    EXPECT_TRUE(h[key].contains("fore") && h[key].contains("aft")) << key;
  }
  for (const char* key : {"terrain_success_rate", "randomized_success_rate", "fault_handled_rate",
                          "speed_error_mps", "cot_at_0p2"}) {
    EXPECT_TRUE(h.contains(key)) << key;
  }
}

TEST_F(EvaluateCliTest, TinyBenchmarkScoresEveryControllerAndAResumeRunsNothing) {
  WriteTiny();
  const CliRun r = Stride("evaluate bench.yaml --out ev --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("tiny: 8 of 8 trials scored (0 not run, 0 errors)"));
  const json card = Card("ev");
  ASSERT_TRUE(card.is_object());
  EXPECT_EQ(card["benchmark"], "tiny");
  EXPECT_EQ(card["trials_per_cell"], 2);
  ASSERT_EQ(card["controllers"].size(), 2u);
  EXPECT_EQ(card["controllers"][0]["name"], "fixed");
  EXPECT_EQ(card["controllers"][1]["name"], "raibert");
  for (const auto& c : card["controllers"]) {
    ExpectHeadlineFields(c);
    ASSERT_EQ(c["cells"].size(), 2u);
    for (const auto& cell : c["cells"]) {
      EXPECT_EQ(cell["trials"], 2) << cell.dump();
      EXPECT_EQ(cell["missing"], 0);
      // A trial is a success only if it walked: the count can be checked against the runs.
      EXPECT_EQ(cell["successes"].get<int>(), cell["metrics"]["walked_trials"].get<int>());
    }
    EXPECT_TRUE(c["headline"]["held_push_95_N"]["fore"].is_null());  // no push battery
  }
  // Each trial folder says what it drew; the model draw is the same for both controllers.
  const json a =
      json::parse(ReadFile(work / "ev/cells/fixed__mismatch_randomized__t001/trial.json"));
  const json b =
      json::parse(ReadFile(work / "ev/cells/raibert__mismatch_randomized__t001/trial.json"));
  EXPECT_EQ(a["draws"], b["draws"]);
  EXPECT_EQ(a["seed"], 2);
  EXPECT_THAT(ReadFile(work / "ev/cells/fixed__mismatch_randomized__t001/config.yaml"),
              HasSubstr("mass_scale: "));
  EXPECT_THAT(ReadFile(work / "ev/scorecard.md"), HasSubstr("| mismatch_randomized | "));
  // The figures come from `stride report` on the folder: the speed battery gives the energy one.
  EXPECT_TRUE(fs::exists(work / "ev/report/eval_energy.png"));
  EXPECT_THAT(ReadFile(work / "ev/scorecard.md"), HasSubstr("](report/eval_energy.png)"));

  const CliRun again = Stride("evaluate bench.yaml --out ev --jobs 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("8 trials, 0 to run, skipped 8 (up to date)"));
}

TEST_F(EvaluateCliTest, ShardsThenCollectScoreLikeOneRun) {
  WriteTiny();
  ASSERT_EQ(Stride("evaluate bench.yaml --out one --jobs 2").exit_code, 0);
  const CliRun s0 = Stride("evaluate bench.yaml --out two --shard 0/2 --jobs 2");
  ASSERT_EQ(s0.exit_code, 0) << s0.err;
  EXPECT_THAT(s0.out, HasSubstr("4 of 8 trials scored (4 not run"));
  ASSERT_EQ(Stride("evaluate bench.yaml --out two --shard 1/2 --jobs 2").exit_code, 0);
  ASSERT_EQ(Stride("evaluate bench.yaml --out two --collect").exit_code, 0);
  json one = Card("one"), two = Card("two");
  for (json* c : {&one, &two}) {
    c->erase("command");
    c->erase("date");
  }
  EXPECT_EQ(one, two);
}

TEST_F(EvaluateCliTest, BadInputExitsTwoWithOneLine) {
  WriteTiny();
  std::ofstream(work / "typo.yaml") << "benchmark:\n  name: t\n  trials: 1\n  seed_base: 1\n"
                                       "  controllers: [{name: a, scenario: rigid_walk}]\n"
                                       "  sped: {}\n";
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"evaluate typo.yaml", "benchmark.sped: unknown key"},
           {"evaluate bench.yaml --controllers nope", "'nope' is neither a controller of"},
           {"evaluate bench.yaml --shard 2/2", "--shard 2/2: expected I/N"},
           {"evaluate missing.yaml", "missing.yaml"},
       }) {
    const CliRun r = Stride(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_EQ(CountLines(r.err), 1) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(work / "runs")) << args;
  }
}

// The shipped benchmark's quick battery, as CI runs it: every battery, the three built-in
// controllers, a scorecard with every headline field.
TEST_F(EvaluateCliTest, ShippedBenchmarkQuickBatteryScoresTheBuiltInControllers) {
  const std::string file = std::string(STRIDE_SOURCE_DIR) + "/config/benchmarks/stride.yaml";
  const CliRun r = Stride("evaluate '" + file + "' --quick --out quick --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const json card = Card("quick");
  ASSERT_TRUE(card.is_object());
  EXPECT_TRUE(card["quick"].get<bool>());
  std::vector<std::string> names;
  for (const auto& c : card["controllers"]) {
    names.push_back(c["name"]);
    ExpectHeadlineFields(c);
    std::set<std::string> batteries;
    for (const auto& cell : c["cells"]) {
      batteries.insert(cell["battery"].get<std::string>());
      EXPECT_EQ(cell["trials"].get<int>() + cell["errors"].get<int>(), 2) << cell.dump();
      EXPECT_EQ(cell["errors"], 0) << cell.dump();
    }
    EXPECT_EQ(batteries, (std::set<std::string>{"speed", "push", "terrain", "mismatch", "faults"}));
    // The battery ran: the rates and speed error are measured numbers.
    EXPECT_TRUE(c["headline"]["speed_error_mps"].is_number());
    EXPECT_TRUE(c["headline"]["terrain_success_rate"].is_number());
    EXPECT_TRUE(c["headline"]["randomized_success_rate"].is_number());
    EXPECT_TRUE(c["headline"]["fault_handled_rate"].is_number());
  }
  EXPECT_EQ(names, (std::vector<std::string>{"hlip_fixed", "hlip_adaptive", "raibert"}));
}

}  // namespace
