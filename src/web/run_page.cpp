#include "web/run_page.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "config/config.hpp"
#include "model/planar_model.hpp"
#include "model/rig_description.hpp"
#include "runtime/scenario.hpp"
#include "sim/mujoco_backend.hpp"
#include "sim/terrain.hpp"

namespace stride::web {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::string_view kDataPlaceholder = "/*STRIDE_DATA*/";

/// cycles.csv by column name.
struct CycleTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  const std::vector<double>& column(const std::string& name, const fs::path& file) const {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == name) return columns[i];
    }
    throw std::runtime_error(file.string() + ": no column '" + name + "'");
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};

CycleTable read_cycles(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open: " + std::strerror(errno));
  CycleTable t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ": empty file");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) t.names.push_back(name);
  t.columns.resize(t.names.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || (*end != ',' && *end != '\0') || (c + 1 < t.names.size() && *end != ',')) {
        // A run cut short (killed mid-write) ends in a partial row: keep the complete ones.
        if (in.peek() == EOF) {
          for (std::size_t k = 0; k < c; ++k) t.columns[k].pop_back();
          return t;
        }
        throw std::runtime_error(file.string() + ":" + std::to_string(row) + ": column '" +
                                 t.names[c] + "' is not a number");
      }
      t.columns[c].push_back(v);
      p = end + (*end == ',' ? 1 : 0);
    }
  }
  return t;
}

double rounded(double v, double scale) {
  if (!std::isfinite(v)) return 0.0;
  return std::round(v * scale) / scale;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open: " + std::strerror(errno));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string run_page_json(const fs::path& run_dir, const RunPageOptions& options) {
  if (!(options.rate_hz >= 1.0 && options.rate_hz <= 1000.0)) {
    throw config::ConfigError("--rate " + std::to_string(options.rate_hz) +
                              ": expected 1 .. 1000 Hz");
  }
  const fs::path config_file = run_dir / "config.yaml";
  const fs::path cycles_file = run_dir / "cycles.csv";
  for (const auto& f : {config_file, cycles_file}) {
    if (!fs::is_regular_file(f)) {
      throw config::ConfigError(f.string() + ": missing (a run folder of `stride sim` has it)");
    }
  }
  const runtime::Scenario scenario =
      runtime::scenario_from_config(config::Config::load_file(config_file));
  const sim::SimParams sim_params = sim::parse_sim_params(
      scenario.config.section("sim"), model::parse_rig_description(scenario.config.section("rig")),
      1.0 / scenario.control_rate_hz, scenario.gravity_mps2);
  const model::PlanarModel model = model::make_planar_model(scenario.robot, scenario.gravity_mps2);
  const CycleTable table = read_cycles(cycles_file);
  const std::size_t rows = table.rows();
  if (rows == 0) throw config::ConfigError(cycles_file.string() + ": no cycles");

  auto col = [&](const std::string& name) -> const std::vector<double>& {
    return table.column(name, cycles_file);
  };
  const auto& time = col("time_s");
  const auto& base_x = col("base_x_m");
  const auto& base_z = col("base_z_m");
  const auto& base_xd = col("base_xd_mps");
  const auto& pitch = col("pitch_rad");
  std::array<const std::vector<double>*, kNumJoints> q_true{}, q_meas{}, q_des{};
  bool have_truth = false;
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string name(kJointNames[j]);
    q_true[j] = &col("q_true_" + name + "_rad");
    q_meas[j] = &col("q_" + name + "_rad");
    q_des[j] = &col("q_des_" + name + "_rad");
    for (double v : *q_true[j]) have_truth = have_truth || v != 0.0;
  }
  // Without ground truth (a back-end that has none) the drawing uses the encoder angles.
  const auto& q_draw = have_truth ? q_true : q_meas;

  const double cycle_s = rows > 1 ? (time.back() - time.front()) / static_cast<double>(rows - 1)
                                  : 1.0 / scenario.control_rate_hz;
  const std::size_t stride_rows = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(1.0 / (options.rate_hz * cycle_s))));

  json legs;
  json q_des_j, q_j;
  std::vector<double> t, bx, bz, th, vdes, vact, scmd, slast, px, pz;
  std::vector<int> state, stance, steps, cr, cl;
  std::array<std::array<std::vector<double>, 6>, 2> leg_pts;
  std::array<std::vector<double>, kNumJoints> qd_out, q_out;
  const auto& v_des = col("v_des_mps");
  const auto& step_cmd = col("step_length_m");
  const auto& step_last = col("last_step_length_m");
  const auto& st = col("state");
  const auto& sta = col("stance");
  const auto& stp = col("steps");
  const auto& con_r = col("contact_right");
  const auto& con_l = col("contact_left");
  const auto& push_x = col("push_force_x_N");
  const auto& push_z = col("push_force_z_N");

  model::ModelData d;
  for (std::size_t i = 0; i < rows; i += stride_rows) {
    model::Vector7 q;
    q << base_x[i], base_z[i], pitch[i], (*q_draw[0])[i], (*q_draw[1])[i], (*q_draw[2])[i],
        (*q_draw[3])[i];
    model::forward_kinematics(model, q, d);
    t.push_back(rounded(time[i], 1e4));
    bx.push_back(rounded(base_x[i], 1e4));
    bz.push_back(rounded(base_z[i], 1e4));
    th.push_back(rounded(pitch[i], 1e4));
    for (int s = 0; s < 2; ++s) {
      const std::array<const model::Vector2*, 3> pts = {&d.hip_m[s], &d.knee_m[s],
                                                        &d.foot_center_m[s]};
      for (int k = 0; k < 3; ++k) {
        leg_pts[s][2 * k].push_back(rounded(pts[k]->x(), 1e4));
        leg_pts[s][2 * k + 1].push_back(rounded(pts[k]->y(), 1e4));
      }
    }
    // The boom speed is noisy at 1 kHz: the page shows its mean over the samples' interval.
    const std::size_t lo = i + 1 >= stride_rows ? i + 1 - stride_rows : 0;
    double sum = 0.0;
    for (std::size_t k = lo; k <= i; ++k) sum += base_xd[k];
    vact.push_back(rounded(sum / static_cast<double>(i - lo + 1), 1e4));
    vdes.push_back(rounded(v_des[i], 1e4));
    scmd.push_back(rounded(step_cmd[i], 1e4));
    slast.push_back(rounded(step_last[i], 1e4));
    px.push_back(rounded(push_x[i], 1e3));
    pz.push_back(rounded(push_z[i], 1e3));
    state.push_back(static_cast<int>(st[i]));
    stance.push_back(static_cast<int>(sta[i]));
    steps.push_back(static_cast<int>(stp[i]));
    cr.push_back(static_cast<int>(con_r[i]));
    cl.push_back(static_cast<int>(con_l[i]));
    for (int j = 0; j < kNumJoints; ++j) {
      qd_out[j].push_back(rounded((*q_des[j])[i], 1e4));
      q_out[j].push_back(rounded((*q_meas[j])[i], 1e4));
    }
  }
  const char* side_names[2] = {"right", "left"};
  const char* pt_names[6] = {"hip_x", "hip_z", "knee_x", "knee_z", "foot_x", "foot_z"};
  for (int s = 0; s < 2; ++s) {
    json leg;
    for (int k = 0; k < 6; ++k) leg[pt_names[k]] = leg_pts[s][k];
    legs[side_names[s]] = leg;
  }
  for (int j = 0; j < kNumJoints; ++j) {
    q_des_j[std::string(kJointNames[j])] = qd_out[j];
    q_j[std::string(kJointNames[j])] = q_out[j];
  }

  json terrain;
  terrain["depth_m"] = sim_params.terrain.depth_m;
  json materials = json::array();
  for (const auto& m : sim_params.terrain.materials) materials.push_back(m.name);
  terrain["materials"] = materials;
  json boxes = json::array(), grains = json::array();
  if (!sim_params.terrain.empty()) {
    // The same track the simulation built: same parameters, same seed stream.
    const sim::TerrainTrack track(sim_params.terrain, sim::terrain_seed(scenario.seed));
    for (const auto& b : track.boxes()) {
      boxes.push_back({rounded(b.x_m, 1e5), rounded(b.z_m, 1e5), rounded(b.half_x_m, 1e5),
                       rounded(b.half_z_m, 1e5), b.material});
    }
    for (const auto& g : track.grains()) {
      grains.push_back(
          {rounded(g.x_m, 1e5), rounded(g.z_m, 1e5), rounded(g.half_x_m, 1e5), g.material});
    }
  }
  terrain["boxes"] = boxes;
  terrain["grains"] = grains;

  json j;
  j["version"] = 1;
  j["scenario"] = scenario.name;
  j["description"] = scenario.description;
  j["rate_hz"] = std::round(1.0 / (cycle_s * static_cast<double>(stride_rows)));
  j["robot"] = {{"foot_radius_m", model.foot_radius_m}};
  j["terrain"] = terrain;
  const fs::path summary_file = run_dir / "summary.json";
  j["summary"] = fs::is_regular_file(summary_file)
                     ? json::parse(read_text(summary_file), nullptr, false)
                     : json::object();
  if (j["summary"].is_discarded()) j["summary"] = json::object();
  j["t"] = t;
  j["base_x"] = bx;
  j["base_z"] = bz;
  j["pitch"] = th;
  j["legs"] = legs;
  j["state"] = state;
  j["stance"] = stance;
  j["steps"] = steps;
  j["contact_r"] = cr;
  j["contact_l"] = cl;
  j["push_x"] = px;
  j["push_z"] = pz;
  j["v_des"] = vdes;
  j["v_act"] = vact;
  j["step_cmd"] = scmd;
  j["step_last"] = slast;
  j["q_des"] = q_des_j;
  j["q"] = q_j;
  return j.dump();
}

std::string fill_run_page(const std::string& template_html, const std::string& json_text) {
  const auto at = template_html.find(kDataPlaceholder);
  if (at == std::string::npos) {
    throw std::runtime_error("run page template has no data placeholder");
  }
  // Inside <script>, "</" could close the element; "<\/" is the same JSON string.
  std::string safe;
  safe.reserve(json_text.size());
  for (std::size_t i = 0; i < json_text.size(); ++i) {
    safe += json_text[i];
    if (json_text[i] == '<' && i + 1 < json_text.size() && json_text[i + 1] == '/') safe += '\\';
  }
  std::string out = template_html.substr(0, at);
  out += safe;
  out += template_html.substr(at + kDataPlaceholder.size());
  return out;
}

std::string load_run_page_template() {
  std::vector<fs::path> candidates = {STRIDE_RUNPAGE_TEMPLATE};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "runpage" / "runpage_template.html");
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return read_text(c);
  }
  throw std::runtime_error(std::string("run page template not built (") + STRIDE_RUNPAGE_TEMPLATE +
                           "): the build needs node and tools/web/node_modules "
                           "(./scripts/install-deps.sh), then rebuild");
}

std::size_t write_run_page(const fs::path& run_dir, const fs::path& out_file,
                           const RunPageOptions& options) {
  const std::string html = fill_run_page(load_run_page_template(), run_page_json(run_dir, options));
  if (out_file.has_parent_path()) fs::create_directories(out_file.parent_path());
  std::ofstream out(out_file, std::ios::binary);
  if (!out) throw std::runtime_error(out_file.string() + ": cannot write: " + std::strerror(errno));
  out << html;
  if (!out) throw std::runtime_error(out_file.string() + ": write failed");
  return html.size();
}

}  // namespace stride::web
