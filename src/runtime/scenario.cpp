#include "runtime/scenario.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "log/mcap_log.hpp"
#include "runtime/csv_log.hpp"
#include "runtime/loop.hpp"

namespace stride::runtime {

namespace {

// A scenario that names no world or rig walks in the shipped ones (config/world/default.yaml,
// config/rig/default.yaml: the rig the propeller node drives).
void add_shared_sections(config::Config& c) {
  c.add_default_section("world", config::find_config_file("world/default.yaml"));
  c.add_default_section("rig", config::find_config_file("rig/default.yaml"));
}

}  // namespace

Scenario scenario_from_config(config::Config config) {
  Scenario s;
  s.config = std::move(config);
  add_shared_sections(s.config);
  const auto run = s.config.section("scenario");
  s.name = run.string("name");
  s.description = run.has("description") ? run.string("description") : "";
  s.duration_s = run.number("duration_s", 0.01, 36000.0);
  s.seed = static_cast<std::uint64_t>(run.integer("seed", 0, 2147483647));
  s.stop_at_s = run.number_or("stop_at_s", -1.0, -1.0, 36000.0);
  s.robot = model::parse_robot_description(s.config.section("robot"));
  s.gravity_mps2 = s.config.section("world").number("gravity_mps2", 0.1, 100.0);
  const auto controller = s.config.section("controller");
  s.controller_type = controller.has("type") ? controller.string("type") : "hlip";
  s.control_rate_hz = controller.number("rate_hz", 50.0, 10000.0);
  if (s.config.has("log.mcap")) {
    const auto mcap = s.config.section("log.mcap");
    s.mcap.chunk_bytes = static_cast<std::size_t>(mcap.integer("chunk_bytes", 4096, 1 << 28));
    s.mcap.chunk_max_s = mcap.number("chunk_max_s", 0.001, 3600.0);
    s.mcap.compression = mcap.choice("compression", {"zstd", "none"}) == "zstd"
                             ? stride::log::McapCompression::kZstd
                             : stride::log::McapCompression::kNone;
    s.mcap.zstd_level = mcap.integer("zstd_level", -7, 19);
  }
  return s;
}

std::filesystem::path resolve_scenario(const std::string& arg) {
  namespace fs = std::filesystem;
  if (fs::exists(arg)) return arg;
  const bool looks_like_path = arg.find('/') != std::string::npos || arg.ends_with(".yaml");
  std::vector<fs::path> dirs;
  for (const fs::path& d : config::config_dirs()) dirs.push_back(d / "scenarios");
  if (!looks_like_path) {
    for (const auto& d : dirs) {
      if (fs::exists(d / (arg + ".yaml"))) return d / (arg + ".yaml");
    }
  }
  std::string known;
  for (const auto& d : dirs) {
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() == ".yaml")
        known += (known.empty() ? "" : ", ") + e.path().stem().string();
    }
    if (!known.empty()) break;
  }
  throw config::ConfigError(arg + ": no such scenario file or name (known scenarios: " + known +
                            ")");
}

Scenario load_scenario(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  config::Config cfg = config::Config::load_file(path);
  // Before the overrides: `--set rig.horizontal.direction=-1` (and --push aft) must find the
  // rig a scenario runs with even when its file does not name one.
  add_shared_sections(cfg);
  for (const auto& o : overrides) cfg.set(o.key, o.value, o.source);
  return scenario_from_config(std::move(cfg));
}

Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<std::pair<std::string, std::string>>& sets) {
  std::vector<Override> overrides;
  for (const auto& [key, value] : sets) overrides.push_back({key, value});
  return load_scenario(path, overrides);
}

}  // namespace stride::runtime
