// cycles.csv as numbers, and the summary's numbers recomputed from it by their definitions
// (docs/metrics.md) -- from what the logger wrote, not from the metrics' own sums, so a test can
// hold summary.json to values derived independently of src/runtime/metrics.cpp.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/interfaces.hpp"
#include "core/types.hpp"

namespace stride::testing_support {

/// Every column of a cycles.csv, one row per control cycle.
struct CyclesCsv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  int column(std::string_view name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
  /// The column's value in row `r`; fails the test when there is no such column.
  double at(std::size_t r, std::string_view name) const {
    const int c = column(name);
    EXPECT_GE(c, 0) << "cycles.csv has no column " << name;
    return c < 0 ? std::numeric_limits<double>::quiet_NaN() : rows[r][c];
  }
};

inline CyclesCsv ReadCyclesCsv(const std::filesystem::path& path) {
  CyclesCsv t;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line, field;
  if (std::getline(in, line)) {
    std::istringstream header(line);
    while (std::getline(header, field, ',')) t.names.push_back(field);
  }
  while (std::getline(in, line)) {
    std::vector<double> row;
    row.reserve(t.names.size());
    std::istringstream cells(line);
    while (std::getline(cells, field, ',')) row.push_back(std::stod(field));
    t.rows.push_back(std::move(row));
  }
  return t;
}

/// A window of a run as summary.json states it: the cycles after `start_s` up to and including
/// `end_s`. Times in cycles.csv have 6 decimals; the margin is far below a control period.
struct CycleWindow {
  double start_s = 0.0, end_s = 0.0;
  bool contains(double t) const { return t > start_s + 5e-7 && t <= end_s + 5e-7; }
  double length_s() const { return end_s - start_s; }
};

/// summary.json's windows.last_half_s.
inline CycleWindow LastHalf(const nlohmann::json& summary) {
  const auto& w = summary.at("windows").at("last_half_s");
  return {w.at(0).get<double>(), w.at(1).get<double>()};
}

/// The row whose time is `t_s` (the window's ends are cycle times).
inline std::size_t RowAt(const CyclesCsv& c, double t_s) {
  const int time = c.column("time_s");
  std::size_t best = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    if (std::abs(c.rows[r][time] - t_s) < std::abs(c.rows[best][time] - t_s)) best = r;
  }
  EXPECT_LT(std::abs(c.rows[best][time] - t_s), 1e-6) << "no cycle at t = " << t_s;
  return best;
}

/// Sum over the window's cycles of f(row).
template <class F>
double SumOver(const CyclesCsv& c, const CycleWindow& w, F&& f) {
  double sum = 0.0;
  const int time = c.column("time_s");
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    if (w.contains(c.rows[r][time])) sum += f(r);
  }
  return sum;
}

/// Sum over the motors of max(a b, 0) in row r, a and b the columns <a_prefix><joint><a_suffix>
/// and <b_prefix><joint><b_suffix>.
inline double PositivePowerSum_W(const CyclesCsv& c, std::size_t r, std::string_view a_prefix,
                                 std::string_view a_suffix, std::string_view b_prefix,
                                 std::string_view b_suffix) {
  double p = 0.0;
  for (std::string_view j : kJointNames) {
    const auto col = [&](std::string_view pre, std::string_view suf) {
      return std::string(pre).append(j).append(suf);
    };
    p += std::max(0.0, c.at(r, col(a_prefix, a_suffix)) * c.at(r, col(b_prefix, b_suffix)));
  }
  return p;
}

/// Electrical power drawn in row r: sum over the motors of max(V I, 0), from the logged
/// terminal voltages and currents.
inline double ElectricalPower_W(const CyclesCsv& c, std::size_t r) {
  return PositivePowerSum_W(c, r, "voltage_", "_V", "current_", "_A");
}

/// Positive mechanical power in row r: sum of max(tau w, 0), w the true joint speed.
inline double MechanicalPower_W(const CyclesCsv& c, std::size_t r) {
  return PositivePowerSum_W(c, r, "torque_", "_Nm", "qd_true_", "_radps");
}

/// A touchdown: the row where the step count went up.
struct Touchdown {
  double t_s, x_m, length_m;
};

inline std::vector<Touchdown> Touchdowns(const CyclesCsv& c) {
  std::vector<Touchdown> out;
  double steps = 0.0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    if (c.at(r, "steps") > steps) {
      steps = c.at(r, "steps");
      out.push_back({c.at(r, "time_s"), c.at(r, "base_x_m"), c.at(r, "last_step_length_m")});
    }
  }
  return out;
}

/// Mean over the touchdowns k with in(t_k) (and one before them) of |v_k - v_des|, v_k the
/// boom's mean speed from the touchdown before; and of their realised lengths.
template <class In>
double MeanStepSpeedError(const std::vector<Touchdown>& steps, In&& in, double v_des) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 1; k < steps.size(); ++k) {
    if (!in(steps[k].t_s)) continue;
    sum += std::abs((steps[k].x_m - steps[k - 1].x_m) / (steps[k].t_s - steps[k - 1].t_s) - v_des);
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}
template <class In>
double MeanStepLength(const std::vector<Touchdown>& steps, In&& in, std::size_t first = 0) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = first; k < steps.size(); ++k) {
    if (!in(steps[k].t_s)) continue;
    sum += steps[k].length_m;
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace stride::testing_support
