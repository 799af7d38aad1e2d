// A sweep file (`stride sweep <sweep.yaml>`): a grid of scenarios x parameter values x seeds,
// validated with the config machinery and expanded into cells, each the exact input of one
// `stride sim` run.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/scenario.hpp"

namespace stride::sweep {

/// One swept key of the resolved scenario tree and its values (YAML text, as `--set` takes it).
struct Parameter {
  std::string key;         ///< dotted path, e.g. "controller.hlip.velocity_desired_mps"
  std::string short_name;  ///< the shortest unique dotted suffix of `key`, used in cell ids
  std::vector<std::string> values;
};

struct ScenarioRef {
  std::string label;           ///< the file's stem: the `scenario` column and cell id prefix
  std::filesystem::path path;  ///< absolute, so children do not depend on their working dir
};

/// The parsed sweep file.
struct Spec {
  std::filesystem::path file;
  std::string name;
  std::vector<ScenarioRef> scenarios;
  std::vector<Parameter> parameters;
  std::vector<std::uint64_t> seeds;       ///< empty: each scenario's own `scenario.seed`
  std::optional<std::string> duration_s;  ///< YAML text overriding `scenario.duration_s`
};

/// One run of the grid.
struct Cell {
  std::size_t index = 0;  ///< position in the stable grid order (what --shard splits on)
  std::string id;         ///< filesystem-safe, unique within the sweep
  const ScenarioRef* scenario = nullptr;
  std::vector<std::string> values;  ///< one per Spec::parameters entry
  std::uint64_t seed = 0;
  /// The overrides in the order the child applies them: parameters, then seed, then duration.
  std::vector<runtime::Override> overrides;
  std::string config_yaml;  ///< the resolved config.yaml the child will write
};

/// A YAML value as the text `--set` parses back into the same node (flow style for lists).
std::string yaml_text(const YAML::Node& node);
/// Letters, digits and ._+- stay; anything else becomes '_' (leading/trailing '_' stripped).
std::string filesystem_safe(std::string_view text);
/// 64-bit FNV-1a of the text (stable across platforms and runs: ids, derived seeds).
std::uint64_t fnv1a(std::string_view text);

/// Loads and validates a sweep file. Throws config::ConfigError (one line: file, key, allowed).
Spec load_spec(const std::filesystem::path& file);

/// The grid in stable order: scenarios, then parameters (first key outermost), then seeds.
/// Loads every cell's scenario with its overrides, so a bad key or value in any cell throws
/// config::ConfigError before anything runs.
std::vector<Cell> expand_cells(const Spec& spec);

/// `--set key=value`, `--seed N`, `--duration S` arguments reproducing `cell.overrides`.
std::vector<std::string> override_args(const Cell& cell);

/// argv[1..] of the stride child that runs `cell` into `dir`: `sim` (cycles.csv and log.mcap)
/// when `log`, else `sweep --run-cell` (config.yaml and summary.json only).
std::vector<std::string> child_args(const Cell& cell, const std::filesystem::path& dir, bool log);

}  // namespace stride::sweep
