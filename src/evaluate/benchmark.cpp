#include "evaluate/benchmark.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "builtin/builtin.hpp"
#include "config/config.hpp"

namespace stride::evaluate {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::Section;

constexpr std::int64_t kMaxSeed = 2147483647;  // scenario.seed's range

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

void check_keys(const Section& s, const std::set<std::string>& allowed) {
  for (const auto& k : s.keys()) {
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      s.fail(k, "unknown key (allowed: " + list + ")");
    }
  }
}

// A battery's settings, with its `quick:` block replacing keys when --quick is given.
struct BatteryView {
  Section main;
  std::optional<Section> quick;
  const Section& at(const std::string& key) const {
    return quick && quick->has(key) ? *quick : main;
  }
  bool has(const std::string& key) const { return at(key).has(key); }
  double number(const std::string& key, double min, double max) const {
    return at(key).number(key, min, max);
  }
  double number_or(const std::string& key, double fallback, double min, double max) const {
    return at(key).number_or(key, fallback, min, max);
  }
  std::vector<std::string> words(const std::string& key) const { return at(key).strings(key); }
  std::vector<Section> list(const std::string& key) const { return at(key).list(key); }
};

BatteryView battery_view(const Section& bench, const std::string& name, bool quick,
                         std::set<std::string> allowed) {
  BatteryView v{bench.child(name), std::nullopt};
  allowed.insert("quick");
  check_keys(v.main, allowed);
  if (v.main.has("quick")) {
    const Section q = v.main.child("quick");
    allowed.erase("quick");
    check_keys(q, allowed);
    if (quick) v.quick = q;
  }
  return v;
}

// A list of numbers in [min, max]; `words` are also allowed as entries (e.g. "held").
std::vector<std::string> number_words(const BatteryView& b, const std::string& key, double min,
                                      double max, const std::set<std::string>& words = {}) {
  const Section& s = b.at(key);
  std::vector<std::string> out = s.strings(key);
  if (out.empty()) s.fail(key, "must be a non-empty list");
  std::set<std::string> seen;
  for (const auto& t : out) {
    if (!seen.insert(t).second) s.fail(key, "'" + t + "' appears twice");
    if (words.count(t)) continue;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v) || v < min || v > max) {
      std::string w;
      for (const auto& x : words) w += " or '" + x + "'";
      s.fail(key, "'" + t + "' is not a number in [" + number_text(min) + ", " + number_text(max) +
                      "]" + w);
    }
  }
  return out;
}

double to_number(const std::string& t) { return std::strtod(t.c_str(), nullptr); }

std::array<double, 2> range2(const Section& s, const std::string& key, double min, double max) {
  const auto v = s.numbers(key, 2, min, max);
  if (v[0] > v[1]) s.fail(key, "[low, high] must have low <= high");
  return {v[0], v[1]};
}

// `set: {key: value}`: overrides as YAML text, in file order.
std::vector<runtime::Override> set_overrides(const Section& owner, const YAML::Node& raw_owner,
                                             const std::string& source) {
  std::vector<runtime::Override> out;
  if (!owner.has("set")) return out;
  const Section set = owner.child("set");
  for (const auto& key : set.keys()) {
    out.push_back({key, sweep::yaml_text(raw_owner["set"][key]), source + ".set." + key});
  }
  return out;
}

// The speed key of a scenario's controller: `controller.<type>.velocity_desired_mps`, or the
// H-LIP's for a controller built on it (hlip_policy reads the H-LIP's keys).
std::string speed_key_of(const fs::path& scenario) {
  const runtime::Scenario s = runtime::load_scenario(scenario, std::vector<runtime::Override>{});
  const std::string key = "controller." + s.controller_type + ".velocity_desired_mps";
  const std::string hlip_key = "controller.hlip.velocity_desired_mps";
  if (!s.config.has(key) && s.config.has(hlip_key)) return hlip_key;
  if (!s.config.has(key)) {
    throw ConfigError(scenario.string() + ": controller type '" + s.controller_type + "' has no " +
                      key + "; add it to a benchmark file's controllers with its speed_key");
  }
  return key;
}

sweep::ScenarioRef scenario_ref(const Section& s, const std::string& key, const fs::path& file) {
  const std::string arg = s.string(key);
  fs::path path;
  if (arg.find('/') != std::string::npos || arg.ends_with(".yaml")) {
    path = fs::path(arg).is_absolute() ? fs::path(arg) : file.parent_path() / arg;
    if (!fs::is_regular_file(path)) {
      s.fail(key, "'" + arg + "': no such file (paths are relative to the benchmark file)");
    }
  } else {
    try {
      path = runtime::resolve_scenario(arg);
    } catch (const ConfigError& e) {
      s.fail(key, e.what());
    }
  }
  return {path.stem().string(), fs::absolute(path).lexically_normal()};
}

void add_speed(Spec& spec, const BatteryView& b) {
  const double duration = b.number("duration_s", 1.0, 36000.0);
  const double tol = b.number("max_velocity_error_mps", 0.0, 10.0);
  for (const auto& t : number_words(b, "speeds_mps", -2.0, 2.0)) {
    Condition c;
    c.battery = "speed";
    c.id = sweep::filesystem_safe("speed_" + t);
    c.numbers["speed_mps"] = to_number(t);
    c.duration_s = duration;
    c.success.max_velocity_error_mps = tol;
    spec.conditions.push_back(std::move(c));
  }
}

void add_push(Spec& spec, const BatteryView& b) {
  const double duration = b.number("duration_s", 1.0, 36000.0);
  const double speed = b.number("speed_mps", -2.0, 2.0);
  const double start = b.number("start_s", 0.0, duration);
  const double window = b.number("phase_window_s", 0.0, 60.0);
  const auto directions = b.words("directions");
  for (const auto& d : directions) {
    if (d != "fore" && d != "aft" && d != "up" && d != "down") {
      b.at("directions").fail("directions", "'" + d + "' is not one of fore, aft, up, down");
    }
  }
  const auto durations = number_words(b, "durations_s", 0.001, 3600.0, {"held"});
  const std::optional<double> tol =
      b.has("max_velocity_error_mps")
          ? std::optional<double>(b.number("max_velocity_error_mps", 0.0, 10.0))
          : std::nullopt;
  const auto forces = number_words(b, "forces_N", 0.0, 1000.0);
  for (const auto& dir : directions) {
    const bool horizontal = dir == "fore" || dir == "aft";
    const bool negative = dir == "aft" || dir == "down";
    const std::string axis = horizontal ? "horizontal" : "vertical";
    for (const auto& dur : durations) {
      const bool held = dur == "held";
      if (!held && start + window + to_number(dur) > duration) {
        b.at("durations_s")
            .fail("durations_s", dur + " s: the latest push (start_s + phase_window_s + it) " +
                                     "ends after duration_s");
      }
      for (const auto& f : forces) {
        Condition c;
        c.battery = "push";
        c.id = sweep::filesystem_safe("push_" + (held ? std::string("held") : dur + "s") + "_" +
                                      dir + "_" + f + "N");
        const double force = to_number(f);
        c.numbers["speed_mps"] = speed;
        c.numbers["force_N"] = force;
        if (!held) {
          c.numbers["duration_s"] = to_number(dur);
          c.numbers["impulse_Ns"] = force * to_number(dur);
        }
        c.words["direction"] = dir;
        c.words["type"] = held ? "held" : "pulse";
        // A propeller thrusts one way: an aft (down) push is the propeller mounted reversed.
        c.overrides.push_back({"rig." + axis + ".direction", negative ? "-1" : "1",
                               spec.file.string() + ": benchmark.push.directions"});
        const std::string magnitude = number_text(negative ? -force : force);
        c.push_template = "[{propeller: " + axis + ", type: " + (held ? "step" : "pulse") +
                          ", start_s: {start}, magnitude_N: " + magnitude +
                          (held ? std::string() : ", duration_s: " + dur) + "}]";
        c.draw = Condition::Draw::kPushPhase;
        c.push_start_s = start;
        c.push_window_s = window;
        c.duration_s = duration;
        c.success.max_velocity_error_mps = tol;
        spec.conditions.push_back(std::move(c));
      }
    }
  }
}

void add_terrain(Spec& spec, const BatteryView& b) {
  const double duration = b.number("duration_s", 1.0, 36000.0);
  const double speed = b.number("speed_mps", -2.0, 2.0);
  const std::string src = spec.file.string() + ": benchmark.terrain";
  const std::optional<double> tol =
      b.has("max_velocity_error_mps")
          ? std::optional<double>(b.number("max_velocity_error_mps", 0.0, 10.0))
          : std::nullopt;
  auto base = [&](const std::string& id, const std::string& material) {
    Condition c;
    c.battery = "terrain";
    c.id = sweep::filesystem_safe("terrain_" + id);
    c.numbers["speed_mps"] = speed;
    c.words["material"] = material;
    c.overrides.push_back({"sim.terrain.blocks", "[" + material + "]", src});
    c.duration_s = duration;
    c.success.max_velocity_error_mps = tol;
    return c;
  };
  if (b.has("materials")) {
    for (const auto& m : b.words("materials")) spec.conditions.push_back(base(m, m));
  }
  if (b.has("ladder")) {
    for (const auto& rung : b.list("ladder")) {
      check_keys(rung, {"name", "material", "grain_radius_m", "grain_height_m", "friction"});
      Condition c = base(rung.string("name"), rung.string("material"));
      const std::string mat = "sim.terrain.materials." + c.words["material"] + ".";
      for (const char* key : {"grain_radius_m", "grain_height_m", "friction"}) {
        if (!rung.has(key)) continue;
        const double v = rung.number(key, 0.0, 10.0);
        c.numbers[key] = v;
        c.overrides.push_back({mat + key, number_text(v), src + ".ladder"});
      }
      c.words["ladder"] = rung.string("name");
      spec.conditions.push_back(std::move(c));
    }
  }
}

void add_mismatch(Spec& spec, const BatteryView& b) {
  Condition c;
  c.battery = "mismatch";
  c.id = "mismatch_randomized";
  c.numbers["speed_mps"] = b.number("speed_mps", -2.0, 2.0);
  c.duration_s = b.number("duration_s", 1.0, 36000.0);
  c.success.max_velocity_error_mps = b.number("max_velocity_error_mps", 0.0, 10.0);
  c.draw = Condition::Draw::kModel;
  const Section r = b.at("ranges").child("ranges");
  check_keys(
      r, {"mass_scale", "inertia_scale", "com_offset_m", "link_length_scale",
          "motor_constant_scale", "rotor_inertia_scale", "coulomb_friction_scale", "latency_s"});
  ModelRanges& m = spec.model_ranges;
  m.mass_scale = range2(r, "mass_scale", 0.1, 10.0);
  m.inertia_scale = range2(r, "inertia_scale", 0.1, 10.0);
  m.com_offset_m = r.number("com_offset_m", 0.0, 0.1);
  m.link_length_scale = range2(r, "link_length_scale", 0.5, 2.0);
  m.motor_constant_scale = range2(r, "motor_constant_scale", 0.1, 10.0);
  m.rotor_inertia_scale = range2(r, "rotor_inertia_scale", 0.0, 100.0);
  m.coulomb_friction_scale = range2(r, "coulomb_friction_scale", 0.0, 100.0);
  m.latency_s = range2(r, "latency_s", 0.0, 0.064);
  spec.conditions.push_back(std::move(c));
}

void add_faults(Spec& spec, const BatteryView& b, const YAML::Node& raw_battery) {
  const double duration = b.number("duration_s", 1.0, 36000.0);
  const double speed = b.number("speed_mps", -2.0, 2.0);
  const bool quick_cases = b.quick && b.quick->has("cases");
  const YAML::Node raw_cases = quick_cases ? raw_battery["quick"]["cases"] : raw_battery["cases"];
  const auto cases = b.list("cases");
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Section& cs = cases[i];
    check_keys(cs, {"name", "set"});
    Condition c;
    c.battery = "faults";
    const std::string name = cs.string("name");
    if (name.empty() || sweep::filesystem_safe(name) != name || !names.insert(name).second) {
      cs.fail("name", "'" + name + "' must be a unique folder name (letters, digits, ._+-)");
    }
    c.id = "faults_" + name;
    c.words["fault"] = name;
    c.numbers["speed_mps"] = speed;
    c.overrides = set_overrides(cs, raw_cases[i], spec.file.string() + ": " + cs.path());
    c.duration_s = duration;
    c.success.must_walk = false;
    c.success.fault_handled = true;
    spec.conditions.push_back(std::move(c));
  }
}

double uniform(std::mt19937_64& rng, const std::array<double, 2>& r) {
  // Raw 64-bit output, so the draws do not depend on the standard library's distributions.
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return r[0] + (r[1] - r[0]) * u;
}

}  // namespace

std::string push_disturbance(const Condition& c, double start_s) {
  std::string out = c.push_template;
  const auto at = out.find("{start}");
  if (at != std::string::npos) out.replace(at, 7, number_text(start_s));
  return out;
}

Spec load_benchmark(const fs::path& file, const LoadOptions& options) {
  Spec spec;
  spec.file = file;
  spec.quick = options.quick;
  const config::Config cfg = config::Config::load_file(file);
  const Section root = cfg.section("");
  for (const auto& k : root.keys()) {
    if (k != "benchmark") root.fail(k, "unknown key (a benchmark file has one section: benchmark)");
  }
  const Section bench = cfg.section("benchmark");
  check_keys(bench, {"name", "description", "trials", "seed_base", "quick", "controllers", "speed",
                     "push", "terrain", "mismatch", "faults"});
  const YAML::Node raw = YAML::Load(cfg.to_yaml())["benchmark"];
  spec.name = bench.string("name");
  if (spec.name.empty() || sweep::filesystem_safe(spec.name) != spec.name) {
    bench.fail("name", "'" + spec.name + "' must be a folder name (letters, digits, ._+-)");
  }
  if (bench.has("description")) spec.description = bench.string("description");
  spec.trials = bench.integer("trials", 1, 100000);
  if (bench.has("quick")) {
    const Section q = bench.child("quick");
    check_keys(q, {"trials"});
    if (options.quick) spec.trials = q.integer("trials", 1, 100000);
  }
  if (options.trials) spec.trials = *options.trials;
  spec.seed_base = static_cast<std::uint64_t>(bench.integer("seed_base", 0, 1000000000));
  if (static_cast<std::int64_t>(spec.seed_base) + spec.trials > kMaxSeed) {
    bench.fail("seed_base", "seed_base + trials exceeds the largest seed");
  }

  // Controllers: the file's, then any scenario --controllers names that the file does not.
  std::vector<ControllerEntry> known;
  const auto entries = bench.list("controllers");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Section& e = entries[i];
    check_keys(e, {"name", "scenario", "speed_key", "set"});
    ControllerEntry c;
    c.name = e.string("name");
    if (c.name.empty() || sweep::filesystem_safe(c.name) != c.name) {
      e.fail("name", "'" + c.name + "' must be a folder name (letters, digits, ._+-)");
    }
    for (const auto& k : known) {
      if (k.name == c.name) e.fail("name", "'" + c.name + "' appears twice");
    }
    c.scenario = scenario_ref(e, "scenario", file);
    c.speed_key = e.has("speed_key") ? e.string("speed_key") : speed_key_of(c.scenario.path);
    c.overrides = set_overrides(e, raw["controllers"][i], file.string() + ": " + e.path());
    known.push_back(std::move(c));
  }
  if (options.controllers.empty()) {
    spec.controllers = known;
  } else {
    for (const auto& want : options.controllers) {
      const auto it = std::find_if(known.begin(), known.end(),
                                   [&](const ControllerEntry& k) { return k.name == want; });
      if (it != known.end()) {
        spec.controllers.push_back(*it);
        continue;
      }
      ControllerEntry c;
      fs::path path;
      try {
        path = runtime::resolve_scenario(want);
      } catch (const ConfigError&) {
        std::string names;
        for (const auto& k : known) names += (names.empty() ? "" : ", ") + k.name;
        throw ConfigError("--controllers: '" + want + "' is neither a controller of " +
                          file.string() + " (" + names + ") nor a scenario name or file");
      }
      c.scenario = {path.stem().string(), fs::absolute(path).lexically_normal()};
      c.name = sweep::filesystem_safe(c.scenario.label);
      c.speed_key = speed_key_of(c.scenario.path);
      spec.controllers.push_back(std::move(c));
    }
  }
  if (spec.controllers.empty()) bench.fail("controllers", "must name at least one controller");

  if (bench.has("speed")) {
    add_speed(spec, battery_view(bench, "speed", options.quick,
                                 {"duration_s", "speeds_mps", "max_velocity_error_mps"}));
  }
  if (bench.has("push")) {
    add_push(spec,
             battery_view(bench, "push", options.quick,
                          {"duration_s", "speed_mps", "start_s", "phase_window_s", "directions",
                           "durations_s", "forces_N", "max_velocity_error_mps"}));
  }
  if (bench.has("terrain")) {
    add_terrain(spec, battery_view(bench, "terrain", options.quick,
                                   {"duration_s", "speed_mps", "materials", "ladder",
                                    "max_velocity_error_mps"}));
  }
  if (bench.has("mismatch")) {
    add_mismatch(spec,
                 battery_view(bench, "mismatch", options.quick,
                              {"duration_s", "speed_mps", "max_velocity_error_mps", "ranges"}));
  }
  if (bench.has("faults")) {
    add_faults(spec,
               battery_view(bench, "faults", options.quick, {"duration_s", "speed_mps", "cases"}),
               raw["faults"]);
  }
  if (spec.conditions.empty()) bench.fail("speed", "the benchmark has no battery");
  return spec;
}

ModelDraw draw_model_error(const ModelRanges& m, std::mt19937_64& rng, const std::string& source) {
  ModelDraw d;
  const std::string me = "sim.model_error.";
  auto put = [&](const std::string& key, double v, const std::string& name) {
    d.draws[name] = v;
    d.overrides.push_back({me + key, number_text(v), source});
  };
  for (const char* body : {"pelvis", "right_thigh", "right_shin", "left_thigh", "left_shin"}) {
    const std::string b = std::string("bodies.") + body + ".";
    put(b + "mass_scale", uniform(rng, m.mass_scale), std::string(body) + ".mass_scale");
    put(b + "inertia_scale", uniform(rng, m.inertia_scale), std::string(body) + ".inertia_scale");
    const double cx = uniform(rng, {-m.com_offset_m, m.com_offset_m});
    const double cz = uniform(rng, {-m.com_offset_m, m.com_offset_m});
    d.draws[std::string(body) + ".com_offset_x_m"] = cx;
    d.draws[std::string(body) + ".com_offset_z_m"] = cz;
    d.overrides.push_back(
        {me + b + "com_offset_m", "[" + number_text(cx) + ", 0, " + number_text(cz) + "]", source});
  }
  put("thigh_length_scale", uniform(rng, m.link_length_scale), "thigh_length_scale");
  put("shin_length_scale", uniform(rng, m.link_length_scale), "shin_length_scale");
  put("motor_constant_scale", uniform(rng, m.motor_constant_scale), "motor_constant_scale");
  put("rotor_inertia_scale", uniform(rng, m.rotor_inertia_scale), "rotor_inertia_scale");
  put("coulomb_friction_scale", uniform(rng, m.coulomb_friction_scale), "coulomb_friction_scale");
  // Whole milliseconds: the link's latency is a whole number of 1 kHz control periods.
  const double latency = std::round(uniform(rng, m.latency_s) * 1e3) / 1e3;
  d.draws["link_latency_s"] = latency;
  d.overrides.push_back({"sim.motors.link_latency_s", number_text(latency), source});
  return d;
}

std::vector<Trial> expand_trials(const Spec& spec) {
  std::vector<Trial> trials;
  const registry::Registry registry = builtin::make_registry();
  const std::string src = spec.file.string() + ": benchmark";
  for (const auto& ctrl : spec.controllers) {
    for (const auto& cond : spec.conditions) {
      for (int k = 0; k < spec.trials; ++k) {
        Trial t;
        t.controller = &ctrl;
        t.condition = &cond;
        t.trial = k;
        sweep::Cell& cell = t.cell;
        cell.index = trials.size();
        cell.scenario = &ctrl.scenario;
        cell.overrides = ctrl.overrides;
        if (cond.numbers.count("speed_mps")) {
          cell.overrides.push_back(
              {ctrl.speed_key, number_text(cond.numbers.at("speed_mps")), src + " speed_mps"});
        }
        cell.overrides.insert(cell.overrides.end(), cond.overrides.begin(), cond.overrides.end());
        // Draws depend on the condition and the trial, not the controller: every controller
        // meets the same pushes and the same robots (common random numbers).
        std::mt19937_64 rng(sweep::fnv1a(spec.name + "/" + cond.id + "/" + std::to_string(k)));
        if (cond.draw == Condition::Draw::kPushPhase) {
          const double start =
              uniform(rng, {cond.push_start_s, cond.push_start_s + cond.push_window_s});
          const double rounded = std::round(start * 1e4) / 1e4;
          t.draws["push_start_s"] = rounded;
          cell.overrides.push_back({"sim.disturbances", push_disturbance(cond, rounded),
                                    src + ".push (start drawn per trial)"});
        } else if (cond.draw == Condition::Draw::kModel) {
          const auto drawn = draw_model_error(spec.model_ranges, rng, src + ".mismatch (drawn)");
          t.draws.insert(drawn.draws.begin(), drawn.draws.end());
          cell.overrides.insert(cell.overrides.end(), drawn.overrides.begin(),
                                drawn.overrides.end());
        }
        const std::uint64_t seed = spec.seed_base + static_cast<std::uint64_t>(k);
        cell.overrides.push_back({"scenario.seed", std::to_string(seed), src + ".seed_base"});
        cell.overrides.push_back(
            {"scenario.duration_s", number_text(cond.duration_s), src + " duration_s"});
        const runtime::Scenario loaded = runtime::load_scenario(ctrl.scenario.path, cell.overrides);
        // Building the run checks every key once per controller and condition (the trials of a
        // condition differ only in drawn values, whose ranges the file's checks bound).
        if (k == 0) builtin::validate(registry, loaded);
        cell.seed = loaded.seed;
        cell.config_yaml = loaded.config.to_yaml();
        char tid[16];
        std::snprintf(tid, sizeof(tid), "__t%03d", k);
        cell.id = ctrl.name + "__" + cond.id + tid;
        trials.push_back(std::move(t));
      }
    }
  }
  return trials;
}

}  // namespace stride::evaluate
