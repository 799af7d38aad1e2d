#include "sweep/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::sweep {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::Section;

constexpr std::int64_t kMaxSeed = 2147483647;  // scenario.seed's range
// Cell ids are folder names; keep well under the usual 255-byte limit.
constexpr std::size_t kMaxIdLength = 180;

// A scalar or a list of scalars/lists, as a list of YAML texts; fails on maps and empty lists.
std::vector<std::string> value_list(const Section& sweep, const std::string& key,
                                    const YAML::Node& node, const char* what) {
  std::vector<std::string> out;
  if (node.IsScalar()) {
    out.push_back(node.Scalar());
  } else if (node.IsSequence() && node.size() > 0) {
    for (const auto& e : node) {
      if (e.IsMap()) sweep.fail(key, std::string("must be ") + what + ", got a map element");
      out.push_back(yaml_text(e));
    }
  } else {
    sweep.fail(key, std::string("must be ") + what);
  }
  return out;
}

// Distinct ids need distinct folder names, so values must differ after filesystem_safe().
void reject_duplicates(const Section& sweep, const std::string& key,
                       const std::vector<std::string>& values) {
  std::set<std::string> seen;
  for (const auto& v : values) {
    if (!seen.insert(filesystem_safe(v)).second) {
      sweep.fail(key, "'" + v + "' appears twice (or two values map to one folder name)");
    }
  }
}

// Shortest dotted suffix of each key that no other key shares ("velocity_desired_mps" unless
// two swept keys end the same).
void assign_short_names(std::vector<Parameter>& params) {
  auto suffix = [](const std::string& key, int parts) {
    std::size_t pos = key.size();
    for (int i = 0; i < parts && pos != std::string::npos; ++i) {
      pos = pos == 0 ? std::string::npos : key.rfind('.', pos - 1);
    }
    return pos == std::string::npos ? key : key.substr(pos + 1);
  };
  for (auto& p : params) {
    for (int parts = 1;; ++parts) {
      const std::string s = suffix(p.key, parts);
      const bool unique = std::none_of(params.begin(), params.end(), [&](const Parameter& q) {
        return &q != &p && suffix(q.key, parts) == s;
      });
      if (unique || s == p.key) {
        p.short_name = filesystem_safe(s);
        break;
      }
    }
  }
}

ScenarioRef resolve_ref(const Section& sweep, const fs::path& sweep_file, const std::string& arg) {
  fs::path path;
  const bool looks_like_path = arg.find('/') != std::string::npos || arg.ends_with(".yaml");
  if (looks_like_path) {
    path = fs::path(arg).is_absolute() ? fs::path(arg) : sweep_file.parent_path() / arg;
    if (!fs::is_regular_file(path)) {
      sweep.fail("scenarios", "'" + arg + "': no such file (" + path.string() +
                                  "; paths are relative to the sweep file)");
    }
  } else {
    try {
      path = runtime::resolve_scenario(arg);
    } catch (const ConfigError& e) {
      sweep.fail("scenarios", e.what());
    }
  }
  return {path.stem().string(), fs::absolute(path).lexically_normal()};
}

}  // namespace

// A YAML value as the text `--set` parses back into the same node (flow style for lists).
std::string yaml_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out.SetSeqFormat(YAML::Flow);
  out.SetMapFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

// Letters, digits and ._+- stay; anything else (spaces, slashes, brackets) becomes '_'.
std::string filesystem_safe(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '+' || c == '-';
    out += keep ? c : '_';
  }
  // Strip brackets' leftovers at the ends ("[1, 2]" -> "1__2", not "_1__2_").
  const auto first = out.find_first_not_of('_');
  if (first == std::string::npos) return "_";
  return out.substr(first, out.find_last_not_of('_') - first + 1);
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

Spec load_spec(const fs::path& file) {
  Spec spec;
  spec.file = file;
  const config::Config cfg = config::Config::load_file(file);
  // The getters check types and ranges; the key sets are checked here because lists of
  // arbitrary length (scenarios, values, seeds) have no Section getter that marks them read.
  const Section root = cfg.section("");
  for (const auto& k : root.keys()) {
    if (k != "sweep") root.fail(k, "unknown key (a sweep file has one section: sweep)");
  }
  const Section sweep = cfg.section("sweep");
  static const std::set<std::string> kAllowed = {"name",       "description", "scenarios",
                                                 "parameters", "seeds",       "duration_s"};
  for (const auto& k : sweep.keys()) {
    if (!kAllowed.count(k)) {
      sweep.fail(k,
                 "unknown key (allowed: name, description, scenarios, parameters, seeds, "
                 "duration_s)");
    }
  }
  // The resolved tree (includes merged) as plain YAML, for the list-valued keys.
  const YAML::Node raw = YAML::Load(cfg.to_yaml())["sweep"];

  spec.name = sweep.string("name");
  if (spec.name.empty() || filesystem_safe(spec.name) != spec.name) {
    sweep.fail("name", "'" + spec.name + "' must be a folder name (letters, digits, ._+-)");
  }
  if (sweep.has("description")) sweep.string("description");

  if (!sweep.has("scenarios")) sweep.fail("scenarios", "missing (expected a list of scenarios)");
  const auto scenario_args =
      value_list(sweep, "scenarios", raw["scenarios"], "a non-empty list of scenario names/paths");
  for (const auto& arg : scenario_args) {
    spec.scenarios.push_back(resolve_ref(sweep, file, arg));
  }
  std::vector<std::string> labels;
  for (const auto& s : spec.scenarios) labels.push_back(s.label);
  reject_duplicates(sweep, "scenarios", labels);

  if (sweep.has("parameters") && !raw["parameters"].IsNull()) {
    const Section params = sweep.child("parameters");
    for (const auto& key : params.keys()) {
      Parameter p;
      p.key = key;
      p.values =
          value_list(params, key, raw["parameters"][key], "a value or a non-empty list of values");
      reject_duplicates(params, key, p.values);
      spec.parameters.push_back(std::move(p));
    }
    assign_short_names(spec.parameters);
  }

  if (sweep.has("seeds")) {
    const std::string range = "integers in [0, " + std::to_string(kMaxSeed) + "]";
    const auto seed_texts =
        value_list(sweep, "seeds", raw["seeds"], ("a non-empty list of " + range).c_str());
    for (const auto& text : seed_texts) {
      long long seed = -1;
      if (!YAML::convert<long long>::decode(YAML::Node(text), seed) || seed < 0 ||
          seed > kMaxSeed) {
        sweep.fail("seeds", "'" + text + "' is not one of " + range);
      }
      spec.seeds.push_back(static_cast<std::uint64_t>(seed));
    }
    reject_duplicates(sweep, "seeds", seed_texts);
  }
  if (sweep.has("duration_s")) {
    sweep.number("duration_s", 0.01, 36000.0);  // scenario.duration_s's range
    spec.duration_s = raw["duration_s"].Scalar();
  }
  for (const auto& p : spec.parameters) {
    if ((p.key == "scenario.seed" && !spec.seeds.empty()) ||
        (p.key == "scenario.duration_s" && spec.duration_s)) {
      sweep.child("parameters")
          .fail(p.key, "conflicts with sweep." +
                           std::string(p.key == "scenario.seed" ? "seeds" : "duration_s"));
    }
  }
  return spec;
}

std::vector<Cell> expand_cells(const Spec& spec) {
  std::vector<Cell> cells;
  // Odometer over the parameter values; the last parameter varies fastest.
  const registry::Registry registry = builtin::make_registry();
  std::size_t combos = 1;
  for (const auto& p : spec.parameters) combos *= p.values.size();
  for (const auto& scenario : spec.scenarios) {
    // Overrides name the sweep file, its key and the scenario in the errors of load_scenario.
    auto source = [&](const char* key) {
      return spec.file.string() + ": sweep." + key + " (scenario " + scenario.label + ")";
    };
    for (std::size_t combo = 0; combo < combos; ++combo) {
      std::vector<std::string> values(spec.parameters.size());
      std::size_t rest = combo;
      for (std::size_t k = spec.parameters.size(); k-- > 0;) {
        const auto& vals = spec.parameters[k].values;
        values[k] = vals[rest % vals.size()];
        rest /= vals.size();
      }
      const std::vector<std::optional<std::uint64_t>> seeds = [&] {
        std::vector<std::optional<std::uint64_t>> s(spec.seeds.begin(), spec.seeds.end());
        if (s.empty()) s.push_back(std::nullopt);
        return s;
      }();
      for (const auto& seed : seeds) {
        Cell c;
        c.index = cells.size();
        c.scenario = &scenario;
        c.values = values;
        for (std::size_t k = 0; k < values.size(); ++k) {
          c.overrides.push_back({spec.parameters[k].key, values[k], source("parameters")});
        }
        if (seed) c.overrides.push_back({"scenario.seed", std::to_string(*seed), source("seeds")});
        if (spec.duration_s) {
          c.overrides.push_back({"scenario.duration_s", *spec.duration_s, source("duration_s")});
        }
        const runtime::Scenario loaded = runtime::load_scenario(scenario.path, c.overrides);
        builtin::validate(registry, loaded);
        c.seed = loaded.seed;
        c.config_yaml = loaded.config.to_yaml();

        std::string id = scenario.label;
        for (std::size_t k = 0; k < values.size(); ++k) {
          id += "__" + spec.parameters[k].short_name + "=" + filesystem_safe(values[k]);
        }
        id += "__seed" + std::to_string(c.seed);
        if (id.size() > kMaxIdLength) {
          char hash[20];
          std::snprintf(hash, sizeof(hash), "__%016llx",
                        static_cast<unsigned long long>(fnv1a(id)));
          id = id.substr(0, kMaxIdLength - 18) + hash;
        }
        c.id = std::move(id);
        cells.push_back(std::move(c));
      }
    }
  }
  return cells;
}

std::vector<std::string> override_args(const Cell& cell) {
  // `--set scenario.seed=N` is what `--seed N` does in `stride sim`; one form keeps it simple.
  std::vector<std::string> args;
  for (const auto& o : cell.overrides) {
    args.push_back("--set");
    args.push_back(o.key + "=" + o.value);
  }
  return args;
}

std::vector<std::string> child_args(const Cell& cell, const fs::path& dir, bool log) {
  std::vector<std::string> args;
  if (log) {
    args = {"sim", cell.scenario->path.string()};
  } else {
    args = {"sweep", "--run-cell", cell.scenario->path.string()};
  }
  for (auto& a : override_args(cell)) args.push_back(std::move(a));
  args.push_back("--out");
  args.push_back(dir.string());
  return args;
}

}  // namespace stride::sweep
