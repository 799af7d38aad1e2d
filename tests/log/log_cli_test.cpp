// `stride log info|export-csv` end to end on a real run folder, and the run folder's log.mcap.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "../app/cli_support.hpp"

namespace stride {
namespace {

using testing_support::CountLines;
using testing_support::FreshTestDir;
using testing_support::ReadFile;
using testing_support::RunStride;
namespace fs = std::filesystem;

std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

int Column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class LogCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // FreshTestDir needs a current test; the suite's shared run gets a folder of its own per
    // process (ctest runs each test in its own process, possibly in parallel).
    work_ = new fs::path(fs::path(::testing::TempDir()) / "log_cli" /
                         ("LogCli_" + std::to_string(::getpid())));
    fs::remove_all(*work_);
    fs::create_directories(*work_);
    const auto r = RunStride(*work_, "sim rigid_walk --duration 1.5 --out run");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*work_);
    delete work_;
  }
  static fs::path* work_;
};
fs::path* LogCli::work_ = nullptr;

TEST_F(LogCli, InfoListsEveryTopicWithItsCount) {
  const auto r = RunStride(*work_, "log info run/log.mcap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status:   complete"), std::string::npos) << r.out;
  const int cycles = CountLines(ReadFile(*work_ / "run/cycles.csv")) - 1;
  for (const char* line : {"/stride/observation      stride_msgs/msg/Observation",
                           "/joint_states            sensor_msgs/msg/JointState",
                           "/imu/pelvis              sensor_msgs/msg/Imu",
                           "/stride/push_force       geometry_msgs/msg/WrenchStamped",
                           "/stride/propeller_command geometry_msgs/msg/WrenchStamped"}) {
    const auto at = r.out.find(line);
    ASSERT_NE(at, std::string::npos) << line << "\n" << r.out;
    EXPECT_EQ(std::stoi(r.out.substr(at + std::string(line).size())), cycles) << line;
  }
  EXPECT_NE(r.out.find("1000.0"), std::string::npos);  // rate_hz of the 1 kHz loop
}

TEST_F(LogCli, ExportCsvMatchesTheRunsCyclesCsv) {
  const auto r = RunStride(*work_,
                           "log export-csv run/log.mcap --topic /stride/observation "
                           "--topic /stride/walking_state --out csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(*work_ / "csv/joint_states.csv"));  // not asked for
  const auto cycles = ParseCsv(ReadFile(*work_ / "run/cycles.csv"));
  const auto obs = ParseCsv(ReadFile(*work_ / "csv/stride_observation.csv"));
  const auto ws = ParseCsv(ReadFile(*work_ / "csv/stride_walking_state.csv"));
  ASSERT_EQ(obs.size(), cycles.size());
  ASSERT_EQ(ws.size(), cycles.size());
  const auto& ch = cycles[0];
  const int q = Column(ch, "q_left_knee_rad");
  const int t = Column(ch, "time_s");
  const int st = Column(ch, "state");
  const int steps = Column(ch, "steps");
  const int oq = Column(obs[0], "joint_position_left_knee_rad");
  const int ot = Column(obs[0], "header_stamp_s");
  Column(obs[0], "pelvis_accel_z_mps2");  // units and x/y/z labels in the names
  Column(obs[0], "joint_velocity_right_hip_radps");
  const int wst = Column(ws[0], "walk_state");
  const int wsteps = Column(ws[0], "steps");
  for (std::size_t i = 1; i < cycles.size(); ++i) {
    EXPECT_NEAR(std::stod(obs[i][oq]), std::stod(cycles[i][q]), 1e-8) << i;
    EXPECT_NEAR(std::stod(obs[i][ot]), std::stod(cycles[i][t]), 1e-6) << i;
    EXPECT_EQ(ws[i][wst], cycles[i][st]) << i;
    EXPECT_EQ(ws[i][wsteps], cycles[i][steps]) << i;
  }
}

TEST_F(LogCli, ExportCsvOfEveryTopicLabelsJointStateByName) {
  const auto r = RunStride(*work_, "log export-csv run/log.mcap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int files = 0;
  for (const auto& e : fs::directory_iterator(*work_ / "run/csv")) files += e.is_regular_file();
  EXPECT_EQ(files, 12);  // every topic, the two telemetry topics among them
  // The controller's telemetry, named by the schema the run wrote, equals cycles.csv's columns.
  const auto tel = ParseCsv(ReadFile(*work_ / "run/csv/stride_controller_telemetry.csv"));
  const auto cyc = ParseCsv(ReadFile(*work_ / "run/cycles.csv"));
  ASSERT_EQ(tel.size(), cyc.size());
  for (const char* name : {"hlip_p_m", "y_act_pitch", "ik_ok"}) {
    const int a = Column(tel[0], name), b = Column(cyc[0], name);
    for (std::size_t i = 1; i < tel.size(); i += 97) {
      EXPECT_NEAR(std::stod(tel[i][a]), std::stod(cyc[i][b]), 1e-8) << name << " row " << i;
    }
  }
  const auto js = ParseCsv(ReadFile(*work_ / "run/csv/joint_states.csv"));
  Column(js[0], "position_right_hip_rad");
  Column(js[0], "effort_left_knee_Nm");
  const auto imu = ParseCsv(ReadFile(*work_ / "run/csv/imu_pelvis.csv"));
  Column(imu[0], "angular_velocity_y_radps");
  EXPECT_EQ(imu[1][Column(imu[0], "header_frame_id")], "pelvis");
}

TEST_F(LogCli, BadInputExitsWithTwoAndNamesIt) {
  auto r = RunStride(*work_, "log export-csv run/log.mcap --topic /nope --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no topic /nope"), std::string::npos) << r.err;
  r = RunStride(*work_, "log info run/cycles.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run/cycles.csv: not an MCAP file"), std::string::npos) << r.err;
  r = RunStride(*work_, "log info missing.mcap");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.mcap"), std::string::npos) << r.err;
  r = RunStride(*work_, "log frobnicate");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(LogCli, ChunksAreZstdByDefaultNoneOnRequestAndBadSettingsAreNamed) {
  auto r = RunStride(*work_, "log info run/log.mcap");
  EXPECT_NE(r.out.find(" stored, zstd)"), std::string::npos) << r.out;
  r = RunStride(*work_,
                "sim rigid_walk --duration 0.3 --set log.mcap.compression=none --out plain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunStride(*work_, "log info plain/log.mcap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(" stored, uncompressed)"), std::string::npos) << r.out;
  // The same cycles, compressed and not, export to the same CSV.
  r = RunStride(*work_, "sim rigid_walk --duration 0.3 --out zstd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* d : {"plain", "zstd"}) {
    r = RunStride(*work_, std::string("log export-csv ") + d +
                              "/log.mcap --topic /joint_states --out " + d + "/csv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string a = ReadFile(*work_ / "plain/csv/joint_states.csv");
  EXPECT_GT(CountLines(a), 250);
  EXPECT_EQ(a, ReadFile(*work_ / "zstd/csv/joint_states.csv"));
  r = RunStride(*work_, "sim rigid_walk --duration 0.1 --set log.mcap.compression=lz5 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("log.mcap.compression: 'lz5'"), std::string::npos) << r.err;
  r = RunStride(*work_, "sim rigid_walk --duration 0.1 --set log.mcap.zstd_level=20 --out bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("log.mcap.zstd_level"), std::string::npos) << r.err;
}

TEST_F(LogCli, InfoOnACutFileSaysIncompleteAndCountsWhatIsReadable) {
  const std::string full = ReadFile(*work_ / "run/log.mcap");
  {
    std::ofstream cut(*work_ / "cut.mcap", std::ios::binary);
    cut.write(full.data(), static_cast<std::streamsize>(full.size() / 2));
  }
  const auto r = RunStride(*work_, "log info cut.mcap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("INCOMPLETE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/stride/observation"), std::string::npos);
}

TEST(LogCliNoLog, NoLogWritesNoMcap) {
  const fs::path work = FreshTestDir("log_cli");
  const auto r = RunStride(work, "sim rigid_walk --duration 0.2 --no-log --out run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(work / "run/log.mcap"));
}

}  // namespace
}  // namespace stride
