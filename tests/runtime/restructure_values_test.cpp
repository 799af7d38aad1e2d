// What a run computes did not change when the loop, the registry and the logs were restructured:
// the first 2.5 s of rigid_walk and raibert_walk (seed 1), every 25th cycle of cycles.csv as the
// code before the restructuring wrote it (tests/runtime/data/*_before_restructure.csv), are
// compared value for value with the same columns of today's cycles.csv. Columns moved (the
// controller's and the simulation's telemetry now follow the core columns), one was split
// (`terrain`, the stance foot's material, is now terrain_right / terrain_left) and the COM x pair
// was renamed (it is not a tracked output: src/control/walker_telemetry.hpp); their values must
// be the same. MuJoCo reproduces a run only on the same build and machine, which is what CI runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "builtin/builtin.hpp"
#include "runtime/scenario.hpp"

namespace stride::runtime {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}

Table Read(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Table t;
  std::string line;
  if (std::getline(in, line)) t.header = Split(line);
  while (std::getline(in, line)) t.rows.push_back(Split(line));
  return t;
}

void ExpectSameValues(const std::string& scenario) {
  const Table before =
      Read(fs::path(STRIDE_TEST_DATA_DIR) / (scenario + "_seed1_before_restructure.csv"));
  ASSERT_EQ(before.rows.size(), 100u);
  const fs::path dir = fs::path(::testing::TempDir()) / ("stride_restructure_" + scenario);
  fs::remove_all(dir);
  const Scenario s = load_scenario(resolve_scenario(scenario),
                                   std::vector<std::pair<std::string, std::string>>{
                                       {"scenario.duration_s", "2.5"}, {"scenario.seed", "1"}});
  builtin::run_simulation(s, dir);
  const Table now = Read(dir / "cycles.csv");
  ASSERT_EQ(now.rows.size(), 2500u);
  // The walkers' COM x is logged under names that form no y_des_/y_act_ pair since.
  const std::map<std::string, std::string> renamed = {{"y_des_com_x", "com_x_target_m"},
                                                      {"y_act_com_x", "com_x_m"}};
  std::map<std::string, int> where;
  for (const std::string& c : before.header) {
    if (c == "terrain") continue;  // split into terrain_right / terrain_left, checked below
    where[c] = now.column(renamed.count(c) ? renamed.at(c) : c);
    ASSERT_GE(where[c], 0) << scenario << ": column " << c << " is gone";
  }
  const int stance = now.column("stance"), right = now.column("terrain_right"),
            left = now.column("terrain_left"), terrain = before.column("terrain");
  ASSERT_GE(right, 0);
  int compared = 0;
  for (std::size_t k = 0; k < before.rows.size(); ++k) {
    const std::vector<std::string>& old_row = before.rows[k];
    const std::vector<std::string>& new_row = now.rows[25 * k];
    ASSERT_EQ(old_row[0], new_row[0]) << "the rows are not the same cycles";
    for (std::size_t i = 0; i < before.header.size(); ++i) {
      const std::string& c = before.header[i];
      if (c == "terrain") continue;
      // The same text: both print what printf's %.9g / %.6f print.
      ASSERT_EQ(old_row[i], new_row[where[c]]) << scenario << " t = " << old_row[0] << " " << c;
      ++compared;
    }
    const int foot = new_row[stance] == "0" ? right : left;
    EXPECT_EQ(std::stod(old_row[terrain]), std::stod(new_row[foot])) << "t = " << old_row[0];
  }
  EXPECT_EQ(compared, 8400);  // 84 columns x 100 cycles
}

TEST(RestructureValues, RigidWalkComputesWhatItComputedBefore) { ExpectSameValues("rigid_walk"); }

TEST(RestructureValues, RaibertWalkComputesWhatItComputedBefore) {
  ExpectSameValues("raibert_walk");
}

}  // namespace
}  // namespace stride::runtime
