// `stride page` end to end: the run page of real runs holds the robot's geometry recomputed from
// the log with the run's own robot description (changing the description changes the drawing),
// feet that touch the ground MuJoCo simulated, the terrain track and the propeller force; bad
// input exits 2 with one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.hpp"

namespace stride {
namespace {

using testing_support::CliRun;
using testing_support::FreshTestDir;
using testing_support::ReadFile;
using testing_support::RunStride;
namespace fs = std::filesystem;

nlohmann::json PageData(const fs::path& html_file) {
  const std::string html = ReadFile(html_file);
  const std::string open = "<script id=\"stride-run-data\" type=\"application/json\">";
  const auto a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  EXPECT_NE(b, std::string::npos);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

double Distance(const nlohmann::json& leg, const char* p, const char* q, std::size_t i) {
  const std::string px = std::string(p) + "_x", pz = std::string(p) + "_z";
  const std::string qx = std::string(q) + "_x", qz = std::string(q) + "_z";
  return std::hypot(leg[px][i].get<double>() - leg[qx][i].get<double>(),
                    leg[pz][i].get<double>() - leg[qz][i].get<double>());
}

TEST(PageCommand, GeometryFromTheRunsModelAndLog) {
  const fs::path work = FreshTestDir("page_test");
  // A longer right thigh in this run's robot description: the page must draw it.
  ASSERT_EQ(RunStride(work,
                      "sim rigid_walk --duration 4 --out run "
                      "--set 'robot.legs.right.knee_position_m=[0.0, -0.0153, -0.178]'")
                .exit_code,
            0);
  const CliRun r = RunStride(work, "page run --rate 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("run page: run/report/run.html"), std::string::npos) << r.out;
  const auto d = PageData(work / "run" / "report" / "run.html");
  EXPECT_EQ(d["scenario"], "rigid_walk");
  EXPECT_EQ(d["rate_hz"], 100);
  const std::size_t n = d["t"].size();
  EXPECT_NEAR(static_cast<double>(n), 400, 2);
  EXPECT_EQ(d["legs"]["right"]["foot_z"].size(), n);
  EXPECT_EQ(d["v_act"].size(), n);
  EXPECT_EQ(d["q"]["left_knee"].size(), n);
  EXPECT_FALSE(d["summary"]["fell"].get<bool>());
  const double r_foot = d["robot"]["foot_radius_m"];
  EXPECT_DOUBLE_EQ(r_foot, 0.03);
  int stance_checked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // Thigh and shin lengths (sagittal projections) of the description, every frame.
    EXPECT_NEAR(Distance(d["legs"]["right"], "hip", "knee", i), 0.178, 2e-4) << i;
    EXPECT_NEAR(Distance(d["legs"]["left"], "hip", "knee", i), 0.168, 2e-4) << i;
    EXPECT_NEAR(Distance(d["legs"]["left"], "knee", "foot", i), std::hypot(0.0025, 0.24714861),
                2e-4);
    // The base and the hips hang together as the pelvis does.
    EXPECT_LT(
        std::hypot(d["legs"]["right"]["hip_x"][i].get<double>() - d["base_x"][i].get<double>(),
                   d["legs"]["right"]["hip_z"][i].get<double>() - d["base_z"][i].get<double>()),
        0.05);
    if (d["state"][i] == 2) {
      // The stance foot stands on the simulated floor (z = 0) within MuJoCo's soft penetration.
      const char* side = d["stance"][i] == 0 ? "right" : "left";
      EXPECT_NEAR(d["legs"][side]["foot_z"][i].get<double>() - r_foot, 0.0, 0.01) << i;
      ++stance_checked;
    }
  }
  EXPECT_GT(stance_checked, 50);
  EXPECT_TRUE(d["terrain"]["boxes"].empty());
}

TEST(PageCommand, TerrainAndPropellerForce) {
  const fs::path work = FreshTestDir("page_test");
  std::ofstream(work / "push.yaml") << "include: " << STRIDE_CONFIG_DIR
                                    << "/scenarios/push_3N_adaptive.yaml\n"
                                       "scenario: {duration_s: 2.5}\n"
                                       "sim:\n  terrain: {blocks: [pebbles]}\n"
                                       "  disturbances:\n"
                                       "    - {propeller: horizontal, type: step, start_s: 2.0, "
                                       "magnitude_N: 3.0}\n";
  RunStride(work, "sim push.yaml --out run");  // walked or fell: the page shows either
  const CliRun r = RunStride(work, "page run --out page.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = PageData(work / "page.html");
  EXPECT_FALSE(d["terrain"]["boxes"].empty());
  EXPECT_FALSE(d["terrain"]["grains"].empty());
  EXPECT_EQ(d["terrain"]["materials"].size(), 4u);
  double peak = 0.0;
  for (const auto& f : d["push_x"]) peak = std::max(peak, f.get<double>());
  EXPECT_GT(peak, 2.0);
  EXPECT_LT(peak, 4.0);
  EXPECT_EQ(d["push_x"][0], 0.0);
}

TEST(PageCommand, CutShortLogKeepsCompleteRowsCorruptLogExits2) {
  const fs::path work = FreshTestDir("page_test");
  ASSERT_EQ(RunStride(work, "sim rigid_walk --duration 1 --out run").exit_code, 0);
  const std::string csv = ReadFile(work / "run" / "cycles.csv");
  // Killed mid-write: the last row stops in the middle.
  std::ofstream(work / "run" / "cycles.csv", std::ios::trunc) << csv.substr(0, csv.size() - 200);
  CliRun r = RunStride(work, "page run --rate 1000 --out cut.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(PageData(work / "cut.html")["t"].size(), 999u);  // 1000 cycles, the last one cut
  // A damaged value inside the log is bad input, named by line and column.
  std::string bad = csv;
  bad.replace(bad.find('\n', bad.find('\n') + 1) + 1, 8, "garbage,");
  std::ofstream(work / "run" / "cycles.csv", std::ios::trunc) << bad;
  r = RunStride(work, "page run --out bad.html");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cycles.csv:3: column 'time_s' is not a number"), std::string::npos)
      << r.err;
}

TEST(PageCommand, BadInputExits2) {
  const fs::path work = FreshTestDir("page_test");
  CliRun r = RunStride(work, "page nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere: no such directory"), std::string::npos) << r.err;
  fs::create_directories(work / "empty");
  r = RunStride(work, "page empty");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("config.yaml: missing"), std::string::npos) << r.err;
  r = RunStride(work, "page empty --rate 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--rate 0"), std::string::npos) << r.err;
  r = RunStride(work, "serve nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere: no such directory"), std::string::npos) << r.err;
  r = RunStride(work, "serve . --host example.org");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--host example.org"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace stride
