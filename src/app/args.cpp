#include "app/args.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include "render/render_params.hpp"

namespace stride::app {
namespace {

using cli::CommandSpec;
using cli::OptionSpec;
using cli::ParsedCommand;

// "10", "0.01": a default as the help shows it.
std::string shown(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// --set keys that `stride bus` reads from the bus file (what bus::take_bus_sets takes out).
bool is_bus_key(const std::string& key) { return key.starts_with("bus."); }

OptionSpec duration_option() {
  return cli::text("--duration", "S", "simulated seconds (sets scenario.duration_s)");
}
OptionSpec seed_option() { return cli::text("--seed", "N", "random seed (sets scenario.seed)"); }

// --push DIR:FORCE_N[@START_S][/DURATION_S]: a push as a user would write it with --set.
constexpr const char* kPushGrammar = "DIR:FORCE_N[@START_S][/DURATION_S]";

// What --push stands for, in the help of the commands that take it.
constexpr const char* kPushNotes =
    "--push fore:3@15 is --set rig.horizontal.direction=1\n"
    "  --set 'sim.disturbances=[{propeller: horizontal, type: step, start_s: 15, magnitude_N: "
    "3}]';\n"
    "--push aft:3@15/0.2 mounts it the other way round (direction=-1) for a -3 N pulse of 0.2 s.\n"
    "A push beyond the rig's thrust curve is refused (docs/disturbances.md).\n";

OptionSpec push_option() {
  return cli::repeatable(cli::text(
      "--push", kPushGrammar,
      "a push by the rig's propellers: DIR fore, aft, up or down, FORCE_N > 0 from START_S "
      "(default 0), for DURATION_S (a pulse; none: held); all --push together replace "
      "sim.disturbances; aft and down mount the propeller the other way round "
      "(rig.<propeller>.direction=-1)"));
}

// One --push, read.
struct Push {
  std::string text;                              // as given, for messages and the override's source
  std::string propeller;                         // "horizontal" / "vertical"
  int direction = 1;                             // the mounting it needs
  std::string magnitude, start = "0", duration;  // YAML numbers; duration "" = held
};

// A number of a --push as YAML writes it back ("15", "0.2"): the shortest text that reads back as
// the same double, so config.yaml shows what was given.
struct PushNumber {
  double value = 0.0;
  std::string yaml;
};
std::optional<PushNumber> push_number(std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return PushNumber{v, std::string(buf, r.ptr)};
}

Push parse_push(const std::string& text, const std::string& path) {
  const auto fail = [&](const std::string& what) {
    return cli::UsageError(path, "--push " + text + ": " + what + " (expected " + kPushGrammar +
                                     ", e.g. fore:3@15/0.2)");
  };
  Push p;
  p.text = text;
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw fail("no ':' between the direction and the force");
  const std::string dir = text.substr(0, colon);
  if (dir == "fore" || dir == "aft") {
    p.propeller = "horizontal";
  } else if (dir == "up" || dir == "down") {
    p.propeller = "vertical";
  } else {
    throw fail("'" + dir + "' is not a direction: fore, aft, up or down");
  }
  p.direction = dir == "aft" || dir == "down" ? -1 : 1;
  std::string rest = text.substr(colon + 1);
  const auto slash = rest.find('/');
  if (slash != std::string::npos) {
    const auto d = push_number(std::string_view(rest).substr(slash + 1));
    if (!d) throw fail("the duration '" + rest.substr(slash + 1) + "' is not a number (s)");
    p.duration = d->yaml;
    rest.resize(slash);
  }
  const auto at = rest.find('@');
  if (at != std::string::npos) {
    const auto t = push_number(std::string_view(rest).substr(at + 1));
    if (!t) throw fail("the start '" + rest.substr(at + 1) + "' is not a number (s)");
    p.start = t->yaml;
    rest.resize(at);
  }
  const auto f = push_number(rest);
  if (!f) throw fail("the force '" + rest + "' is not a number (N)");
  // The direction word gives the sign: a signed force would say the direction twice.
  if (!(f->value > 0.0)) throw fail("the force must be > 0 N; " + dir + " gives its sign");
  p.magnitude = p.direction < 0 ? "-" + f->yaml : f->yaml;
  return p;
}

// Every --push of a command line as the --set overrides it stands for: the propellers' mounting
// and the whole sim.disturbances list, in the order the pushes were given. A propeller pushes one
// way only, so one run cannot push it both ways.
std::vector<runtime::Override> push_overrides(const std::vector<std::string>& texts,
                                              const std::string& path) {
  std::vector<Push> pushes;
  std::string source;
  for (const auto& t : texts) {
    pushes.push_back(parse_push(t, path));
    source += (source.empty() ? "--push " : " --push ") + t;
  }
  std::vector<runtime::Override> sets;
  std::string list;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const Push& p = pushes[i];
    const auto first = std::find_if(pushes.begin(), pushes.begin() + static_cast<long>(i),
                                    [&](const Push& q) { return q.propeller == p.propeller; });
    if (first == pushes.begin() + static_cast<long>(i)) {
      sets.push_back({"rig." + p.propeller + ".direction", std::to_string(p.direction), source});
    } else if (first->direction != p.direction) {
      throw cli::UsageError(path, "--push " + p.text + ": the " + p.propeller +
                                      " propeller pushes one way only, and --push " + first->text +
                                      " mounts it the other way (rig." + p.propeller +
                                      ".direction: " + std::to_string(first->direction) + ")");
    }
    list += std::string(list.empty() ? "" : ", ") + "{propeller: " + p.propeller +
            ", type: " + (p.duration.empty() ? "step" : "pulse") + ", start_s: " + p.start +
            ", magnitude_N: " + p.magnitude +
            (p.duration.empty() ? "" : ", duration_s: " + p.duration) + "}";
  }
  sets.push_back({"sim.disturbances", "[" + list + "]", source});
  return sets;
}

// The scenario overrides of --duration, --seed, --set and --push in command-line order, each
// naming its option as the source of its value (all --push together where the first one is).
// A --set whose key `divert` accepts goes to `diverted` instead (picture keys in sim and view,
// bus keys in the nodes).
std::vector<runtime::Override> scenario_overrides(
    const ParsedCommand& p, const std::function<bool(const std::string&)>& divert = {},
    KeyValues* diverted = nullptr) {
  std::vector<runtime::Override> sets;
  bool pushed = false;
  for (const auto& o : p.occurrences) {
    if (o.option == "--duration") {
      sets.push_back({"scenario.duration_s", o.value, "--duration"});
    } else if (o.option == "--seed") {
      sets.push_back({"scenario.seed", o.value, "--seed"});
    } else if (o.option == "--push") {
      if (pushed) continue;
      pushed = true;
      for (auto& s : push_overrides(p.values("--push"), p.path)) sets.push_back(std::move(s));
    } else if (o.option == "--set") {
      auto [key, value] = cli::split_key_value(o.value);
      if (divert && divert(key)) {
        diverted->emplace_back(std::move(key), std::move(value));
      } else {
        sets.push_back({std::move(key), std::move(value), "--set"});
      }
    }
  }
  return sets;
}

std::vector<OptionSpec> video_options() {
  return {cli::text("--video", "FILE.mp4", "also film the run offscreen (ffmpeg)"),
          cli::text("--video-size", "WxH", "video frame size (with --video)"),
          cli::text("--fps", "N", "video frames per second (with --video)"),
          cli::text("--render-config", "FILE",
                    "picture settings (default: config/render/default.yaml)")};
}

void take_picture_options(const ParsedCommand& p, PictureOptions& o) {
  o.video = p.value("--video");
  o.size = p.value("--video-size");
  o.fps = p.value("--fps");
  o.render_config = p.value("--render-config");
}

std::vector<OptionSpec> bus_options(const std::string& set_help) {
  return {cli::text("--bus", "FILE", "bus settings (default: config/bus/default.yaml)"),
          cli::key_value("--set", set_help)};
}

// --bus and --set bus.* of the tools that only talk on the bus (topic, bench dds).
NodeArgs bus_only_args(const ParsedCommand& p) {
  NodeArgs node;
  node.bus_file = p.value("--bus");
  for (const auto& value : p.values("--set")) {
    auto kv = cli::split_key_value(value);
    if (!is_bus_key(kv.first)) {
      throw cli::UsageError(p.path, "--set " + value + ": only bus.* keys apply here");
    }
    node.bus_sets.push_back(std::move(kv));
  }
  return node;
}

CommandSpec node_kind_command(const std::string& kind) {
  const std::string set_help = "override a scenario key; bus.* keys go to the bus settings";
  CommandSpec c;
  c.name = kind;
  if (kind == "propellers") {
    c.summary = "the disturbance rig: force requests on the bus -> propeller thrust";
    c.options = {cli::text("--hw", "FILE", "the rig's link (default: config/hw/default.yaml)"),
                 cli::text("--out", "DIR", "log both topics to DIR/log.mcap"),
                 cli::text("--bus", "FILE", "bus settings (default: config/bus/default.yaml)"),
                 cli::key_value("--set", "hw.propellers.*, rig.* (thrust curve) or bus.* key")};
    return c;
  }
  c.positionals = {{"scenario", "scenario file (.yaml) or name under config/scenarios/"}};
  c.options = {duration_option(), seed_option()};
  const auto bus = bus_options(set_help);
  c.options.insert(c.options.end(), bus.begin(), bus.end());
  // The pushes are the simulation's; the controller node takes them too, so that both halves
  // can be given the same overrides and resolve the same tree.
  if (kind == "sim" || kind == "controller") {
    c.options.push_back(push_option());
    c.notes = kPushNotes;
  }
  if (kind == "sim") {
    c.summary = "the simulation half of a lockstep run on DDS; writes the run folder";
    c.options.push_back(cli::text("--out", "DIR", "run folder (default: runs/<scenario name>)"));
    c.options.push_back(cli::flag("--no-log", "write no run folder"));
    c.options.push_back(cli::flag("--real-time", "pace the cycles to the wall clock"));
  } else if (kind == "controller") {
    c.summary = "the controller half of a lockstep run on DDS";
  } else {
    c.summary = "the real robot (stride hw) on the bus, for `stride node controller`";
    c.options.push_back(cli::text("--out", "DIR", "run folder (default: runs/<scenario name>_hw)"));
    c.options.push_back(cli::flag("--no-log", "write no run folder"));
    c.options.push_back(cli::flag("--dry-run", "never enable the motors"));
    c.options.push_back(
        cli::text("--hw", "FILE", "devices and settings (default: config/hw/default.yaml)"));
  }
  return c;
}

CommandSpec topic_verb_command(const std::string& verb) {
  CommandSpec c;
  c.name = verb;
  if (verb == "list") {
    c.summary = "the topics seen on the bus, with types, writers and readers";
    c.options = {
        cli::number_above("--seconds", "S", "how long to listen (default 3)", 0.0),
    };
  } else {
    c.summary = verb == "echo" ? "print a topic's messages (YAML, as ros2 topic echo)"
                               : "a topic's message rate (as ros2 topic hz)";
    c.positionals = {{"topic", "e.g. /joint_states (the leading / may be left out)"}};
    c.options = {cli::number_above("--seconds", "S", "stop after S seconds", 0.0),
                 cli::integer("--count", "N", "stop after N messages", 1)};
  }
  const auto bus = bus_options("a bus.* key");
  c.options.insert(c.options.end(), bus.begin(), bus.end());
  return c;
}

}  // namespace

// ---- stride sim ----

CommandSpec sim_command() {
  CommandSpec c;
  c.name = "sim";
  c.summary = "run a scenario headless in MuJoCo";
  c.positionals = {{"scenario", "scenario file (.yaml) or name under config/scenarios/"}};
  c.options = {duration_option(),
               seed_option(),
               cli::text("--out", "DIR", "run folder (default: runs/<scenario name>)"),
               cli::flag("--no-log", "write no run folder"),
               cli::key_value("--set", "override a scenario key (render.*, viewer.*: --video's)"),
               push_option()};
  const auto video = video_options();
  c.options.insert(c.options.end(), video.begin(), video.end());
  c.notes = std::string(kPushNotes) +
            "Writes DIR/summary.json, config.yaml, cycles.csv and log.mcap.\n"
            "Exit codes: 0 walked, 1 the robot fell, 2 bad input.";
  return c;
}

SimArgs parse_sim_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(sim_command(), "sim", args);
  SimArgs a;
  a.scenario = p.positional("scenario");
  a.sets = scenario_overrides(p, render::is_picture_key, &a.pictures.sets);
  a.out_dir = p.value("--out");
  a.log = !p.has("--no-log");
  take_picture_options(p, a.pictures);
  const PictureOptions& v = a.pictures;
  if (v.video.empty() &&
      (!v.size.empty() || !v.fps.empty() || !v.sets.empty() || !v.render_config.empty())) {
    throw cli::UsageError(p.path,
                          "--video-size, --fps, --render-config and --set render.* need "
                          "--video FILE");
  }
  return a;
}

// ---- stride view ----

CommandSpec view_command() {
  CommandSpec c;
  c.name = "view";
  c.summary = "the scenario live in a window, in real time (docs/viewer.md)";
  c.positionals = {{"scenario", "scenario file (.yaml) or name under config/scenarios/"}};
  c.options = {duration_option(),
               seed_option(),
               cli::key_value("--set",
                              "override a scenario key; render.* and viewer.* keys go to the "
                              "window's picture settings"),
               cli::text("--render-config", "FILE",
                         "picture settings (default: config/render/default.yaml)"),
               cli::number("--exit-after", "S", "quit after S seconds of wall-clock time", 0.0),
               push_option()};
  c.notes = kPushNotes;
  return c;
}

ViewArgs parse_view_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(view_command(), "view", args);
  ViewArgs a;
  a.scenario = p.positional("scenario");
  a.sets = scenario_overrides(p, render::is_picture_key, &a.pictures.sets);
  a.pictures.render_config = p.value("--render-config");
  if (p.has("--exit-after")) a.exit_after_s = p.number("--exit-after", 0.0);
  return a;
}

// ---- stride render ----

CommandSpec render_command() {
  CommandSpec c;
  c.name = "render";
  c.summary = "re-simulate a run from its config.yaml and film it";
  c.positionals = {{"run-dir", "a run folder written by stride sim"}};
  c.options = {cli::text("--out", "FILE.mp4", "the video (default: <run-dir>/video.mp4)"),
               cli::text("--video-size", "WxH", "video frame size"),
               cli::text("--fps", "N", "video frames per second"),
               cli::text("--render-config", "FILE",
                         "picture settings (default: config/render/default.yaml)"),
               cli::key_value("--set", "a render.* or viewer.* key"),
               // stride sim's name for the file: accepted only to say which option it is here.
               cli::hidden(cli::text("--video", "FILE", ""))};
  return c;
}

RenderArgs parse_render_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(render_command(), "render", args);
  if (p.has("--video")) throw cli::UsageError(p.path, "--video: stride render takes --out FILE");
  RenderArgs a;
  a.run_dir = p.positional("run-dir");
  take_picture_options(p, a.pictures);
  a.pictures.video = p.value("--out");
  for (const auto& value : p.values("--set")) {
    auto kv = cli::split_key_value(value);
    if (!render::is_picture_key(kv.first)) {
      throw cli::UsageError(p.path, "--set " + value +
                                        ": expected render.<key>=value or viewer.<key>=value "
                                        "(the run itself is fixed by its config.yaml)");
    }
    a.pictures.sets.push_back(std::move(kv));
  }
  return a;
}

// ---- stride bench, stride bench dds ----

CommandSpec bench_command() {
  const BenchArgs defaults;
  CommandSpec c;
  c.name = "bench";
  c.summary = "time the controller tick, the closed loop and bare mj_step";
  c.options = {
      cli::flag("--json", "one JSON object instead of aligned lines"),
      cli::text("--scenario", "NAME", "the scenario walked (default " + defaults.scenario + ")"),
      // Upper bound: an hour of simulated walking is already far past the 60 s budget.
      cli::number(
          "--seconds", "S",
          "simulated walking per timed window (default " + shown(defaults.settings.seconds) + ")",
          0.01, 3600.0),
      cli::integer("--repetitions", "N",
                   "timed repetitions, median reported (default " +
                       shown(defaults.settings.repetitions) + ")",
                   1, 1000)};
  c.subcommands = {bench_dds_command()};
  c.notes = "Exit codes: 0 ok, 1 the robot did not walk steadily, 2 bad input.";
  return c;
}

BenchArgs parse_bench_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(bench_command(), "bench", args);
  if (!p.subcommand.empty()) {
    throw std::logic_error("stride bench dds has its own entry in the command table");
  }
  BenchArgs a;
  a.json = p.has("--json");
  a.scenario = p.value("--scenario", a.scenario);
  a.settings.seconds = p.number("--seconds", a.settings.seconds);
  a.settings.repetitions =
      static_cast<int>(p.number("--repetitions", static_cast<double>(a.settings.repetitions)));
  return a;
}

CommandSpec bench_dds_command() {
  const BenchDdsArgs defaults;
  CommandSpec c;
  c.name = "dds";
  c.summary = "DDS latency between two processes (one hop, lockstep round trip)";
  c.options = {
      cli::number("--seconds", "S",
                  "measuring time of each part (default " + shown(defaults.seconds) + ")", 0.1,
                  3600.0),
      cli::number("--rate", "HZ", "messages per second (default " + shown(defaults.rate_hz) + ")",
                  1.0, 20000.0),
      cli::flag("--json", "one JSON object instead of text"),
      // The receiver starts itself again as the sender and as the echo.
      cli::hidden(cli::choice("--role", "ROLE", "", {"sender", "receiver", "echo"}))};
  const auto bus = bus_options("a bus.* key");
  c.options.insert(c.options.end(), bus.begin(), bus.end());
  return c;
}

BenchDdsArgs parse_bench_dds_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(bench_dds_command(), "bench dds", args);
  BenchDdsArgs a;
  a.seconds = p.number("--seconds", a.seconds);
  a.rate_hz = p.number("--rate", a.rate_hz);
  a.json = p.has("--json");
  a.role = p.value("--role", a.role);
  a.node = bus_only_args(p);
  for (const auto& o : p.occurrences) {
    if (o.option == "--bus" || o.option == "--set")
      a.bus_args.insert(a.bus_args.end(), {o.option, o.value});
  }
  return a;
}

// ---- stride sweep ----

// --shard I/N of sweep and evaluate.
static void parse_shard(const ParsedCommand& p, int& shard_index, int& shard_count) {
  if (!p.has("--shard")) return;
  const std::string shard = p.value("--shard");
  const auto slash = shard.find('/');
  const auto whole = [&](std::size_t from, std::size_t to, int& out) {
    const auto [end, ec] = std::from_chars(shard.data() + from, shard.data() + to, out);
    return from < to && ec == std::errc() && end == shard.data() + to;
  };
  int index = -1, count = 0;
  if (slash == std::string::npos || !whole(0, slash, index) ||
      !whole(slash + 1, shard.size(), count) || count < 1 || count > 1000000 || index < 0 ||
      index >= count) {
    throw cli::UsageError(
        p.path, "--shard " + shard + ": expected I/N, shard I of N with 0 <= I < N <= 1000000");
  }
  shard_index = index;
  shard_count = count;
}

static int jobs_or_threads(const ParsedCommand& p) {
  const int jobs = static_cast<int>(p.number("--jobs", 0.0));
  return jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

CommandSpec sweep_command() {
  CommandSpec c;
  c.name = "sweep";
  c.summary = "a grid of scenarios x parameters x seeds, in parallel, resumable";
  c.positionals = {{"sweep.yaml", "the sweep file"}};
  c.options = {
      cli::text("--out", "DIR", "sweep folder (default: runs/sweeps/<name>)"),
      cli::integer("--jobs", "N", "runs at once (default: one per hardware thread)", 1, 4096),
      cli::text("--shard", "I/N", "run only cells I, I+N, ... (0 <= I < N)"),
      cli::flag("--no-log", "cells without cycles.csv and log.mcap"),
      cli::flag("--dry-run", "list the cells and whether they are up to date"),
      cli::flag("--collect", "only merge the cells' results into the table")};
  c.notes =
      "Writes DIR/cells/<cell>/, DIR/table.csv and DIR/table.json.\n"
      "Exit codes: 0 every cell has a result, 1 a cell failed, 2 bad input, 130 interrupted.";
  return c;
}

SweepArgs parse_sweep_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(sweep_command(), "sweep", args);
  SweepArgs a;
  a.sweep_file = p.positional("sweep.yaml");
  a.out_dir = p.value("--out");
  a.jobs = jobs_or_threads(p);
  parse_shard(p, a.shard_index, a.shard_count);
  a.log = !p.has("--no-log");
  a.dry_run = p.has("--dry-run");
  a.collect = p.has("--collect");
  return a;
}

// ---- stride evaluate ----

CommandSpec evaluate_command() {
  CommandSpec c;
  c.name = "evaluate";
  c.summary = "score controllers on a benchmark: seeded trials, success rates with intervals";
  c.positionals = {{"benchmark.yaml", "the benchmark file (config/benchmarks/stride.yaml)"}};
  c.options = {
      cli::text("--controllers", "A,B", "controllers of the file, or scenarios to add"),
      cli::integer("--trials", "N", "trials per cell (default: the file's trials)", 1, 100000),
      cli::flag("--quick", "the file's quick battery: fewer cells and trials"),
      cli::text("--out", "DIR", "evaluation folder (default: runs/evaluations/<name>)"),
      cli::integer("--jobs", "N", "runs at once (default: one per hardware thread)", 1, 4096),
      cli::text("--shard", "I/N", "run only trials I, I+N, ... (0 <= I < N)"),
      cli::flag("--log", "keep each trial's cycles.csv and log.mcap"),
      cli::flag("--dry-run", "list the trials and whether they are up to date"),
      cli::flag("--collect", "only score the trials already run")};
  c.notes =
      "Writes DIR/cells/<trial>/, DIR/scorecard.json and DIR/scorecard.md (docs/benchmark.md).\n"
      "Exit codes: 0 scored, 1 a trial's run failed, 2 bad input, 130 interrupted.";
  return c;
}

EvaluateArgs parse_evaluate_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(evaluate_command(), "evaluate", args);
  EvaluateArgs a;
  a.benchmark_file = p.positional("benchmark.yaml");
  a.out_dir = p.value("--out");
  if (p.has("--out") && a.out_dir.empty()) throw cli::UsageError(p.path, "--out: empty folder");
  if (p.has("--controllers")) {
    const std::string list = p.value("--controllers");
    std::size_t from = 0;
    while (from <= list.size()) {
      const std::size_t comma = std::min(list.find(',', from), list.size());
      const std::string name = list.substr(from, comma - from);
      if (name.empty()) throw cli::UsageError(p.path, "--controllers " + list + ": an empty name");
      a.controllers.push_back(name);
      from = comma + 1;
    }
  }
  if (p.has("--trials")) a.trials = static_cast<int>(p.number("--trials", 1.0));
  a.quick = p.has("--quick");
  a.jobs = jobs_or_threads(p);
  parse_shard(p, a.shard_index, a.shard_count);
  a.log = p.has("--log");
  a.dry_run = p.has("--dry-run");
  a.collect = p.has("--collect");
  return a;
}

CommandSpec sweep_cell_command() {
  CommandSpec c;
  c.name = "--run-cell";
  c.summary = "one cell of a --no-log sweep (started by stride sweep)";
  c.positionals = {{"scenario.yaml", "the cell's scenario file"}};
  c.options = {cli::key_value("--set", "override a scenario key"), push_option(),
               cli::text("--out", "DIR", "the cell's folder")};
  return c;
}

SweepCellArgs parse_sweep_cell_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(sweep_cell_command(), "sweep --run-cell", args);
  SweepCellArgs a;
  a.scenario_path = p.positional("scenario.yaml");
  a.sets = scenario_overrides(p);
  a.out_dir = p.value("--out");
  if (a.out_dir.empty()) throw cli::UsageError(p.path, "missing --out DIR");
  return a;
}

// ---- stride report ----

CommandSpec report_command() {
  CommandSpec c;
  c.name = "report";
  c.summary = "figures (PNG, SVG) and index.html of a run or sweep folder";
  c.positionals = {{"run-or-sweep-dir", "a run folder (summary.json) or sweep folder (table.csv)"}};
  c.options = {cli::text("--out", "DIR", "where the report goes (default: <dir>/report)"),
               cli::number("--window-start", "S", "start of the zoomed time window", 0.0),
               cli::number("--window", "S", "length of the zoomed time window", 0.0)};
  c.notes = "Exit codes: 0 ok, 2 bad input, 3 the report script failed.";
  return c;
}

ReportArgs parse_report_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(report_command(), "report", args);
  ReportArgs a;
  a.dir = p.positional("run-or-sweep-dir");
  for (const auto& o : p.occurrences)
    a.passthrough.insert(a.passthrough.end(), {o.option, o.value});
  return a;
}

// ---- stride node ----

CommandSpec node_command() {
  CommandSpec c;
  c.name = "node";
  c.summary = "one process of a run on DDS (ROS 2 topics, docs/ros2.md)";
  c.subcommands = {node_kind_command("sim"), node_kind_command("controller"),
                   node_kind_command("hardware"), node_kind_command("propellers")};
  c.needs_subcommand = true;
  c.notes = "Exit codes: 0 ok, 1 the robot fell, 2 bad input, 3 a DDS peer went silent.";
  return c;
}

NodeArgs parse_node_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(node_command(), "node", args);
  NodeArgs a;
  a.kind = p.subcommand;
  a.scenario = p.positional("scenario");
  a.sets = scenario_overrides(p, is_bus_key, &a.bus_sets);
  a.bus_file = p.value("--bus");
  a.out_dir = p.value("--out");
  a.log = !p.has("--no-log");
  a.real_time = p.has("--real-time");
  a.hw_file = p.value("--hw");
  a.dry_run = p.has("--dry-run");
  return a;
}

// ---- stride launch ----

CommandSpec launch_command() {
  CommandSpec c;
  c.name = "launch";
  c.summary = "start a set of nodes; stop them all on Ctrl-C or when one fails";
  c.positionals = {{"launch.yaml", "the launch file (e.g. config/launch/sim_controller.yaml)"}};
  c.options = {cli::key_value(
      "--set", "override a key of the file, e.g. 'launch.nodes.0.extra_args=[--no-log]'")};
  return c;
}

LaunchArgs parse_launch_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(launch_command(), "launch", args);
  LaunchArgs a;
  a.file = p.positional("launch.yaml");
  for (const auto& value : p.values("--set")) a.sets.push_back(cli::split_key_value(value));
  return a;
}

// ---- stride topic ----

CommandSpec topic_command() {
  CommandSpec c;
  c.name = "topic";
  c.summary = "inspect DDS topics without ROS 2";
  c.subcommands = {topic_verb_command("list"), topic_verb_command("echo"),
                   topic_verb_command("hz")};
  c.needs_subcommand = true;
  return c;
}

TopicArgs parse_topic_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(topic_command(), "topic", args);
  TopicArgs a;
  a.verb = p.subcommand;
  a.topic = p.positional("topic");
  if (!a.topic.empty() && !a.topic.starts_with('/')) a.topic = "/" + a.topic;
  a.seconds = p.number("--seconds", a.seconds);
  a.count = static_cast<long>(p.number("--count", static_cast<double>(a.count)));
  a.node = bus_only_args(p);
  return a;
}

// ---- stride log ----

CommandSpec log_command() {
  CommandSpec info;
  info.name = "info";
  info.summary = "topics, types, message counts, time range and chunks of a log";
  info.positionals = {{"log.mcap", "a log written by stride"}};
  CommandSpec export_csv;
  export_csv.name = "export-csv";
  export_csv.summary = "one CSV per topic, fields flattened, units in the column names";
  export_csv.positionals = {{"log.mcap", "a log written by stride"}};
  export_csv.options = {
      cli::repeatable(cli::text("--topic", "T", "export this topic only")),
      cli::text("--out", "DIR", "where the CSV files go (default: csv/ next to the log)")};
  CommandSpec c;
  c.name = "log";
  c.summary = "read a run's log.mcap without Foxglove or ROS 2";
  c.subcommands = {info, export_csv};
  c.needs_subcommand = true;
  return c;
}

LogArgs parse_log_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(log_command(), "log", args);
  LogArgs a;
  a.verb = p.subcommand;
  a.log_file = p.positional("log.mcap");
  for (const auto& t : p.values("--topic")) a.topics.insert(t);
  a.out_dir = p.value("--out");
  return a;
}

// ---- stride page, stride serve ----

CommandSpec page_command() {
  const PageArgs defaults;
  CommandSpec c;
  c.name = "page";
  c.summary = "animated run page: the run replayed with its signals, one HTML file";
  c.positionals = {{"run-dir", "a run folder written by stride sim"}};
  c.options = {cli::text("--out", "FILE", "the page (default: <run-dir>/report/run.html)"),
               cli::number("--rate", "HZ",
                           "samples per second (default " + shown(defaults.options.rate_hz) + ")",
                           1.0, 1000.0)};
  return c;
}

PageArgs parse_page_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(page_command(), "page", args);
  PageArgs a;
  a.run_dir = p.positional("run-dir");
  a.out = p.value("--out");
  a.options.rate_hz = p.number("--rate", a.options.rate_hz);
  return a;
}

CommandSpec serve_command() {
  const ServeArgs defaults;
  CommandSpec c;
  c.name = "serve";
  c.summary = "static HTTP file server (default " + defaults.host + ":" +
              std::to_string(defaults.port) + ")";
  c.positionals = {{"dir", "the folder to serve"}};
  c.options = {
      cli::integer("--port", "N", "port (default " + std::to_string(defaults.port) + ")", 0, 65535),
      cli::text("--host", "ADDR", "address to listen on (default " + defaults.host + ")")};
  return c;
}

ServeArgs parse_serve_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(serve_command(), "serve", args);
  ServeArgs a;
  a.dir = p.positional("dir");
  a.host = p.value("--host", a.host);
  a.port = static_cast<int>(p.number("--port", a.port));
  return a;
}

// ---- stride hw ----

CommandSpec hw_command() {
  const std::string hw_help = "devices and settings (default: config/hw/default.yaml)";
  CommandSpec check;
  check.name = "check";
  check.summary = "probe every device of the robot";
  check.options = {
      cli::text("--hw", "FILE", hw_help),
      cli::key_value("--set", "override a hw key, e.g. hw.serial.device=/dev/ttyACM1")};
  CommandSpec calibrate = check;
  calibrate.name = "calibrate";
  calibrate.summary = "zero the encoders at the known pose, measure the gyro biases";
  CommandSpec c;
  c.name = "hw";
  c.summary = "the scenario on the real robot (docs/hardware.md)";
  c.positionals = {{"scenario", "scenario file (.yaml), name, or a hw run's config.yaml"}};
  c.options = {cli::flag("--dry-run", "never enable the motors"),
               duration_option(),
               cli::text("--out", "DIR", "run folder (default: runs/<scenario name>_hw)"),
               cli::flag("--no-log", "write no run folder"),
               cli::text("--hw", "FILE", hw_help),
               cli::key_value("--set", "override a scenario or hw key")};
  c.subcommands = {check, calibrate};
  c.notes = "Exit codes: 0 ok, 1 the robot fell or a fault stopped the run, 2 bad input.";
  return c;
}

HwArgs parse_hw_args(const std::vector<std::string>& args) {
  const ParsedCommand p = cli::parse(hw_command(), "hw", args);
  HwArgs a;
  a.target = p.subcommand.empty() ? p.positional("scenario") : p.subcommand;
  a.hw_file = p.value("--hw");
  a.out_dir = p.value("--out");
  a.dry_run = p.has("--dry-run");
  a.log = !p.has("--no-log");
  a.sets = scenario_overrides(p);
  return a;
}

}  // namespace stride::app
