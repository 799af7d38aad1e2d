// The `stride` option parser (app/cli.hpp) and every command's parse function (app/args.hpp),
// without running a command: what each command line turns into, and the one-line usage error
// every bad one gives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/args.hpp"
#include "app/cli.hpp"

namespace stride::app {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using Words = std::vector<std::string>;

// The message of the UsageError `parse` throws for `words` (fails the test if none is thrown).
template <typename Parse>
std::string UsageMessage(Parse parse, const Words& words, std::string* command = nullptr) {
  try {
    parse(words);
  } catch (const cli::UsageError& e) {
    if (command != nullptr) *command = e.command();
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    return message;
  }
  ADD_FAILURE() << "no UsageError";
  return "";
}

// The help text `parse` throws for `words` (fails the test if it does not ask for help).
template <typename Parse>
std::string HelpText(Parse parse, const Words& words) {
  try {
    parse(words);
  } catch (const cli::HelpRequested& h) {
    return h.text();
  }
  ADD_FAILURE() << "no HelpRequested";
  return "";
}

bool SameOverride(const runtime::Override& o, const std::string& key, const std::string& value,
                  const std::string& source) {
  return o.key == key && o.value == value && o.source == source;
}

// ---- the parser itself ----

TEST(CliParse, OverridesKeepCommandLineOrderAndNameTheirOption) {
  const SimArgs a = parse_sim_args({"rigid_walk", "--set", "controller.hlip.z0_m=0.3", "--duration",
                                    "3", "--seed", "7", "--set", "x.y=[1, 2]", "--duration", "4"});
  EXPECT_EQ(a.scenario, "rigid_walk");
  ASSERT_EQ(a.sets.size(), 5u);
  EXPECT_TRUE(SameOverride(a.sets[0], "controller.hlip.z0_m", "0.3", "--set"));
  EXPECT_TRUE(SameOverride(a.sets[1], "scenario.duration_s", "3", "--duration"));
  EXPECT_TRUE(SameOverride(a.sets[2], "scenario.seed", "7", "--seed"));
  EXPECT_TRUE(SameOverride(a.sets[3], "x.y", "[1, 2]", "--set"));
  EXPECT_TRUE(SameOverride(a.sets[4], "scenario.duration_s", "4", "--duration"));
}

TEST(CliParse, ValueMayStartWithADashAndContainEquals) {
  // A negative value is the option's value (the scenario check names the range later).
  const SimArgs a = parse_sim_args({"--duration", "-1", "--set=a.b=c=d", "rigid_walk"});
  ASSERT_EQ(a.sets.size(), 2u);
  EXPECT_TRUE(SameOverride(a.sets[0], "scenario.duration_s", "-1", "--duration"));
  EXPECT_TRUE(SameOverride(a.sets[1], "a.b", "c=d", "--set"));
  EXPECT_EQ(a.scenario, "rigid_walk");
}

TEST(CliParse, LastValueOfASingleOptionWins) {
  const SimArgs a = parse_sim_args({"rigid_walk", "--out", "a", "--out", "b"});
  EXPECT_EQ(a.out_dir, "b");
}

TEST(CliParse, DoubleDashEndsTheOptions) {
  const SimArgs a = parse_sim_args({"--no-log", "--", "-odd.yaml"});
  EXPECT_EQ(a.scenario, "-odd.yaml");
  EXPECT_FALSE(a.log);
}

TEST(CliParse, UnknownOptionIsNamedWithASuggestion) {
  std::string command;
  const std::string m = UsageMessage(parse_sim_args, {"rigid_walk", "--duraton", "3"}, &command);
  EXPECT_EQ(command, "sim");
  EXPECT_EQ(m, "--duraton: unknown option (did you mean --duration?)");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "-duration", "3"}),
            "-duration: unknown option (did you mean --duration?)");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--frobnicate"}),
            "--frobnicate: unknown option");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "-x"}), "-x: unknown option");
}

TEST(CliParse, MissingValueNamesTheOptionAndWhatItTakes) {
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--duration"}),
            "--duration: needs a value (S)");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--set"}),
            "--set: needs a value (key=value)");
}

TEST(CliParse, KeyValueNeedsAKeyAndAnEqualsSign) {
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--set", "controller.hlip.z0_m"}),
            "--set controller.hlip.z0_m: expected key=value");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--set", "=3"}),
            "--set =3: expected key=value");
}

TEST(CliParse, FlagTakesNoValue) {
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--no-log=3"}),
            "--no-log=3: a flag takes no value");
}

TEST(CliParse, MissingAndSurplusPositionals) {
  EXPECT_EQ(UsageMessage(parse_sim_args, {"--duration", "1"}), "missing <scenario>");
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "rigid_walk"}),
            "rigid_walk: unexpected argument");
}

TEST(CliParse, NumbersAreCheckedAgainstTheirRange) {
  for (const char* bad : {"abc", "-1", "nan", "inf", "", "1x", "0.001", "3601"}) {
    EXPECT_EQ(UsageMessage(parse_bench_args, {"--seconds", bad}),
              std::string("--seconds ") + bad + ": expected a number in [0.01, 3600]");
  }
  EXPECT_EQ(UsageMessage(parse_bench_args, {"--repetitions", "2.5"}),
            "--repetitions 2.5: expected an integer in [1, 1000]");
  EXPECT_EQ(UsageMessage(parse_topic_args, {"list", "--seconds", "0"}),
            "--seconds 0: expected a number > 0");
  EXPECT_EQ(UsageMessage(parse_view_args, {"rigid_walk", "--exit-after", "-1"}),
            "--exit-after -1: expected a number >= 0");
}

TEST(CliParse, HelpIsGeneratedFromTheSameDescription) {
  for (const char* flag : {"--help", "-h"}) {
    const std::string help = HelpText(parse_sim_args, {"rigid_walk", flag});
    EXPECT_THAT(help, HasSubstr("usage: stride sim"));
    for (const auto& o : sim_command().options) EXPECT_THAT(help, HasSubstr(o.name)) << o.name;
  }
  // Help wins over a bad command line: it is what the user asked for.
  EXPECT_THAT(HelpText(parse_sim_args, {"--help"}), HasSubstr("usage: stride sim"));
  EXPECT_THAT(HelpText(parse_sim_args, {"--bogus", "--help"}), HasSubstr("usage: stride sim"));
  // A sub-command's own help, with its own options only.
  const std::string node_sim = HelpText(parse_node_args, {"sim", "--help"});
  EXPECT_THAT(node_sim, HasSubstr("usage: stride node sim"));
  EXPECT_THAT(node_sim, HasSubstr("--real-time"));
  const std::string controller = HelpText(parse_node_args, {"controller", "-h"});
  EXPECT_THAT(controller, Not(HasSubstr("--real-time")));
  // Internal options are parsed but not shown.
  EXPECT_THAT(HelpText(parse_bench_dds_args, {"--help"}), Not(HasSubstr("--role")));
  EXPECT_THAT(cli::help_text(node_command(), "node"), HasSubstr("propellers"));
  EXPECT_THAT(cli::help_text(node_command(), "node", {"hardware"}), HasSubstr("--dry-run"));
}

TEST(CliParse, EveryCommandsHelpListsItsOptions) {
  const std::vector<std::pair<std::string, cli::CommandSpec>> specs = {
      {"sim", sim_command()},
      {"view", view_command()},
      {"render", render_command()},
      {"bench", bench_command()},
      {"bench dds", bench_dds_command()},
      {"sweep", sweep_command()},
      {"report", report_command()},
      {"launch", launch_command()},
      {"page", page_command()},
      {"serve", serve_command()},
      {"hw", hw_command()},
      {"sweep --run-cell", sweep_cell_command()}};
  for (const auto& [path, spec] : specs) {
    const std::string help = cli::help_text(spec, path);
    EXPECT_THAT(help, HasSubstr("usage: stride " + path)) << path;
    EXPECT_THAT(help, HasSubstr(spec.summary)) << path;
    for (const auto& o : spec.options) {
      if (!o.hidden) {
        EXPECT_THAT(help, HasSubstr(o.name)) << path << " " << o.name;
      }
    }
  }
  for (const auto& parent : {node_command(), topic_command(), log_command(), hw_command()}) {
    for (const auto& sub : parent.subcommands) {
      const std::string help = cli::help_text(parent, parent.name, {sub.name});
      EXPECT_THAT(help, HasSubstr("usage: stride " + parent.name + " " + sub.name));
      for (const auto& o : sub.options) EXPECT_THAT(help, HasSubstr(o.name)) << sub.name;
    }
  }
}

// ---- every command ----

TEST(SimArgs, DefaultsAndEveryOption) {
  const SimArgs d = parse_sim_args({"rigid_walk"});
  EXPECT_TRUE(d.log);
  EXPECT_EQ(d.out_dir, "");
  EXPECT_TRUE(d.sets.empty());
  EXPECT_EQ(d.pictures.video, "");

  const SimArgs a = parse_sim_args({"walk.yaml", "--out", "run", "--no-log", "--video", "v.mp4",
                                    "--video-size", "320x240", "--fps", "20", "--render-config",
                                    "r.yaml", "--set", "render.camera.distance_m=2", "--set",
                                    "controller.hlip.z0_m=0.3", "--set", "viewer.width_px=640"});
  EXPECT_EQ(a.scenario, "walk.yaml");
  EXPECT_EQ(a.out_dir, "run");
  EXPECT_FALSE(a.log);
  EXPECT_EQ(a.pictures.video, "v.mp4");
  EXPECT_EQ(a.pictures.size, "320x240");
  EXPECT_EQ(a.pictures.fps, "20");
  EXPECT_EQ(a.pictures.render_config, "r.yaml");
  // render.* and viewer.* go to the pictures, in order; the rest to the scenario.
  EXPECT_THAT(a.pictures.sets,
              ElementsAre(std::pair<std::string, std::string>("render.camera.distance_m", "2"),
                          std::pair<std::string, std::string>("viewer.width_px", "640")));
  ASSERT_EQ(a.sets.size(), 1u);
  EXPECT_TRUE(SameOverride(a.sets[0], "controller.hlip.z0_m", "0.3", "--set"));
}

TEST(SimArgs, PictureOptionsNeedVideo) {
  for (const Words& w :
       {Words{"rigid_walk", "--fps", "10"}, Words{"rigid_walk", "--video-size", "2x2"},
        Words{"rigid_walk", "--set", "render.fps=3"},
        Words{"rigid_walk", "--render-config", "r.yaml"}}) {
    EXPECT_THAT(UsageMessage(parse_sim_args, w), HasSubstr("need --video FILE"));
  }
}

TEST(ViewArgs, Options) {
  const ViewArgs d = parse_view_args({"rigid_walk"});
  EXPECT_FALSE(d.exit_after_s.has_value());
  const ViewArgs a = parse_view_args({"rigid_walk", "--exit-after", "2.5", "--seed", "3",
                                      "--render-config", "r.yaml", "--set", "viewer.width_px=320",
                                      "--set", "controller.hlip.z0_m=0.3"});
  ASSERT_TRUE(a.exit_after_s.has_value());
  EXPECT_DOUBLE_EQ(*a.exit_after_s, 2.5);
  EXPECT_EQ(a.pictures.render_config, "r.yaml");
  ASSERT_EQ(a.pictures.sets.size(), 1u);
  EXPECT_EQ(a.pictures.sets[0].first, "viewer.width_px");
  ASSERT_EQ(a.sets.size(), 2u);
  EXPECT_TRUE(SameOverride(a.sets[0], "scenario.seed", "3", "--seed"));
  // The window is not filmed: no video options.
  EXPECT_EQ(UsageMessage(parse_view_args, {"rigid_walk", "--video", "v.mp4"}),
            "--video: unknown option");
}

TEST(RenderArgs, OutIsTheVideoAndOnlyPictureKeysMaySet) {
  const RenderArgs a = parse_render_args({"run", "--out", "film.mp4", "--video-size", "160x120",
                                          "--fps", "10", "--set", "render.fps=10"});
  EXPECT_EQ(a.run_dir, "run");
  EXPECT_EQ(a.pictures.video, "film.mp4");
  EXPECT_EQ(a.pictures.size, "160x120");
  EXPECT_EQ(a.pictures.fps, "10");
  ASSERT_EQ(a.pictures.sets.size(), 1u);
  EXPECT_EQ(parse_render_args({"run"}).pictures.video, "");
  EXPECT_EQ(UsageMessage(parse_render_args, {"run", "--video", "v.mp4"}),
            "--video: stride render takes --out FILE");
  EXPECT_THAT(UsageMessage(parse_render_args, {"run", "--set", "controller.hlip.z0_m=0.3"}),
              HasSubstr("expected render.<key>=value or viewer.<key>=value"));
  EXPECT_EQ(UsageMessage(parse_render_args, {}), "missing <run-dir>");
}

TEST(BenchArgs, DefaultsAndOptions) {
  const BenchArgs d = parse_bench_args({});
  const BenchArgs defaults;
  EXPECT_FALSE(d.json);
  EXPECT_EQ(d.scenario, "rigid_walk");
  EXPECT_EQ(d.settings.seconds, defaults.settings.seconds);
  EXPECT_EQ(d.settings.repetitions, defaults.settings.repetitions);
  const BenchArgs a = parse_bench_args(
      {"--json", "--scenario", "push_recovery", "--seconds", "0.5", "--repetitions", "3"});
  EXPECT_TRUE(a.json);
  EXPECT_EQ(a.scenario, "push_recovery");
  EXPECT_DOUBLE_EQ(a.settings.seconds, 0.5);
  EXPECT_EQ(a.settings.repetitions, 3);
  EXPECT_EQ(UsageMessage(parse_bench_args, {"--bogus"}), "--bogus: unknown option");
  EXPECT_EQ(UsageMessage(parse_bench_args, {"extra"}), "extra: unknown sub-command, expected dds");
}

TEST(BenchDdsArgs, BusOptionsAreKeptForTheChildren) {
  const BenchDdsArgs d = parse_bench_dds_args({});
  EXPECT_EQ(d.role, "receiver");
  EXPECT_DOUBLE_EQ(d.seconds, 5.0);
  EXPECT_DOUBLE_EQ(d.rate_hz, 1000.0);
  const BenchDdsArgs a =
      parse_bench_dds_args({"--set", "bus.domain_id=7", "--seconds", "0.5", "--rate", "200",
                            "--json", "--bus", "b.yaml", "--role", "echo"});
  EXPECT_DOUBLE_EQ(a.seconds, 0.5);
  EXPECT_DOUBLE_EQ(a.rate_hz, 200.0);
  EXPECT_TRUE(a.json);
  EXPECT_EQ(a.role, "echo");
  EXPECT_THAT(a.bus_args, ElementsAre("--set", "bus.domain_id=7", "--bus", "b.yaml"));
  EXPECT_EQ(a.node.bus_file, "b.yaml");
  ASSERT_EQ(a.node.bus_sets.size(), 1u);
  EXPECT_EQ(a.node.bus_sets[0].first, "bus.domain_id");
  // What a child gets back (seconds and rate as std::to_string writes them) parses again.
  const BenchDdsArgs child =
      parse_bench_dds_args({"--role", "sender", "--seconds", std::to_string(a.seconds), "--rate",
                            std::to_string(a.rate_hz), "--set", "bus.domain_id=7"});
  EXPECT_DOUBLE_EQ(child.seconds, 0.5);
  EXPECT_EQ(UsageMessage(parse_bench_dds_args, {"--set", "controller.hlip.z0_m=0.3"}),
            "--set controller.hlip.z0_m=0.3: only bus.* keys apply here");
  EXPECT_EQ(UsageMessage(parse_bench_dds_args, {"--role", "x"}),
            "--role x: expected sender, receiver or echo");
  EXPECT_EQ(UsageMessage(parse_bench_dds_args, {"--rate", "0"}),
            "--rate 0: expected a number in [1, 20000]");
}

TEST(SweepArgs, DefaultsOptionsAndShards) {
  const SweepArgs d = parse_sweep_args({"s.yaml"});
  EXPECT_EQ(d.sweep_file, "s.yaml");
  EXPECT_EQ(d.jobs, std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  EXPECT_EQ(d.shard_index, 0);
  EXPECT_EQ(d.shard_count, 1);
  EXPECT_TRUE(d.log);
  const SweepArgs a = parse_sweep_args({"s.yaml", "--out", "o", "--jobs", "3", "--shard", "1/3",
                                        "--no-log", "--dry-run", "--collect"});
  EXPECT_EQ(a.out_dir, "o");
  EXPECT_EQ(a.jobs, 3);
  EXPECT_EQ(a.shard_index, 1);
  EXPECT_EQ(a.shard_count, 3);
  EXPECT_FALSE(a.log);
  EXPECT_TRUE(a.dry_run);
  EXPECT_TRUE(a.collect);
  for (const char* bad : {"2/2", "1", "a/b", "-1/2", "0/0", "1/2/3", "/2"}) {
    EXPECT_THAT(UsageMessage(parse_sweep_args, {"s.yaml", "--shard", bad}),
                StartsWith(std::string("--shard ") + bad + ": expected I/N"));
  }
  EXPECT_EQ(UsageMessage(parse_sweep_args, {"s.yaml", "--jobs", "0"}),
            "--jobs 0: expected an integer in [1, 4096]");
  EXPECT_EQ(UsageMessage(parse_sweep_args, {}), "missing <sweep.yaml>");
}

// ---- --push ----

// --push is shorthand for the --set overrides a user could write: the propeller's mounting and the
// whole sim.disturbances list, each naming the --push options as their source.
TEST(PushArgs, ExpandsToTheSetOverridesItStandsFor) {
  const SimArgs held = parse_sim_args({"rigid_walk", "--push", "fore:3@15"});
  ASSERT_EQ(held.sets.size(), 2u);
  EXPECT_TRUE(SameOverride(held.sets[0], "rig.horizontal.direction", "1", "--push fore:3@15"));
  EXPECT_TRUE(SameOverride(held.sets[1], "sim.disturbances",
                           "[{propeller: horizontal, type: step, start_s: 15, magnitude_N: 3}]",
                           "--push fore:3@15"));
  // aft: the propeller mounted the other way round, pushing -x; with a duration, a pulse.
  const SimArgs pulse = parse_sim_args({"rigid_walk", "--push", "aft:2.5@15/0.2"});
  ASSERT_EQ(pulse.sets.size(), 2u);
  EXPECT_TRUE(
      SameOverride(pulse.sets[0], "rig.horizontal.direction", "-1", "--push aft:2.5@15/0.2"));
  EXPECT_TRUE(SameOverride(
      pulse.sets[1], "sim.disturbances",
      "[{propeller: horizontal, type: pulse, start_s: 15, magnitude_N: -2.5, duration_s: 0.2}]",
      "--push aft:2.5@15/0.2"));
  // No start: from the beginning of the run.
  const SimArgs now = parse_sim_args({"rigid_walk", "--push", "up:1"});
  ASSERT_EQ(now.sets.size(), 2u);
  EXPECT_EQ(now.sets[1].value, "[{propeller: vertical, type: step, start_s: 0, magnitude_N: 1}]");
}

// Repeated, the pushes go into one list in their order, where the first --push stands; the
// other overrides keep their places around it.
TEST(PushArgs, RepeatedPushesFormOneListInOrder) {
  const SimArgs a =
      parse_sim_args({"rigid_walk", "--set", "controller.hlip.z0_m=0.3", "--push", "fore:2@1",
                      "--seed", "3", "--push", "down:1.5@2/0.1", "--push", "fore:1@4/1"});
  const std::string source = "--push fore:2@1 --push down:1.5@2/0.1 --push fore:1@4/1";
  ASSERT_EQ(a.sets.size(), 5u);
  EXPECT_TRUE(SameOverride(a.sets[0], "controller.hlip.z0_m", "0.3", "--set"));
  EXPECT_TRUE(SameOverride(a.sets[1], "rig.horizontal.direction", "1", source));
  EXPECT_TRUE(SameOverride(a.sets[2], "rig.vertical.direction", "-1", source));
  EXPECT_TRUE(SameOverride(a.sets[3], "sim.disturbances",
                           "[{propeller: horizontal, type: step, start_s: 1, magnitude_N: 2}, "
                           "{propeller: vertical, type: pulse, start_s: 2, magnitude_N: -1.5, "
                           "duration_s: 0.1}, "
                           "{propeller: horizontal, type: pulse, start_s: 4, magnitude_N: 1, "
                           "duration_s: 1}]",
                           source));
  EXPECT_TRUE(SameOverride(a.sets[4], "scenario.seed", "3", "--seed"));
}

TEST(PushArgs, BadShorthandIsOneLineNamingIt) {
  const std::string grammar = " (expected DIR:FORCE_N[@START_S][/DURATION_S], e.g. fore:3@15/0.2)";
  auto message = [](const std::string& push) {
    return UsageMessage(parse_sim_args, {"rigid_walk", "--push", push});
  };
  EXPECT_EQ(message("fore"), "--push fore: no ':' between the direction and the force" + grammar);
  EXPECT_EQ(message("left:3"),
            "--push left:3: 'left' is not a direction: fore, aft, up or down" + grammar);
  EXPECT_EQ(message("fore:3N"), "--push fore:3N: the force '3N' is not a number (N)" + grammar);
  EXPECT_EQ(message("aft:-3"),
            "--push aft:-3: the force must be > 0 N; aft gives its sign" + grammar);
  EXPECT_EQ(message("up:0"), "--push up:0: the force must be > 0 N; up gives its sign" + grammar);
  EXPECT_EQ(message("fore:3@soon"),
            "--push fore:3@soon: the start 'soon' is not a number (s)" + grammar);
  EXPECT_EQ(message("fore:3@1/"),
            "--push fore:3@1/: the duration '' is not a number (s)" + grammar);
  // The duration comes last.
  EXPECT_EQ(message("fore:3/0.2@1"),
            "--push fore:3/0.2@1: the duration '0.2@1' is not a number (s)" + grammar);
  // One propeller, one mounting per run.
  EXPECT_EQ(UsageMessage(parse_sim_args, {"rigid_walk", "--push", "fore:3@1", "--push", "aft:2@5"}),
            "--push aft:2@5: the horizontal propeller pushes one way only, and --push fore:3@1 "
            "mounts it the other way (rig.horizontal.direction: 1)");
}

// Wherever a simulated scenario's overrides are taken: stride view, the sim and controller
// nodes, a sweep's cells. Not where nothing would push (the real robot, the propeller node).
TEST(PushArgs, EveryCommandThatSimulatesTakesIt) {
  const Words push = {"--push", "up:2@1"};
  auto with = [&](Words w) {
    w.insert(w.end(), push.begin(), push.end());
    return w;
  };
  EXPECT_EQ(parse_view_args(with({"rigid_walk"})).sets.size(), 2u);
  EXPECT_EQ(parse_node_args(with({"sim", "rigid_walk"})).sets.size(), 2u);
  EXPECT_EQ(parse_node_args(with({"controller", "rigid_walk"})).sets.size(), 2u);
  const SweepCellArgs cell = parse_sweep_cell_args(with({"s.yaml", "--out", "c"}));
  ASSERT_EQ(cell.sets.size(), 2u);
  EXPECT_EQ(cell.sets[1].key, "sim.disturbances");
  EXPECT_THAT(UsageMessage(parse_node_args, with({"hardware", "rigid_walk"})),
              StartsWith("--push: unknown option"));
  EXPECT_THAT(UsageMessage(parse_node_args, with({"propellers"})),
              StartsWith("--push: unknown option"));
  EXPECT_THAT(UsageMessage(parse_hw_args, with({"rigid_walk"})),
              StartsWith("--push: unknown option"));
  EXPECT_THAT(cli::help_text(sim_command(), "sim"), HasSubstr("--push"));
  EXPECT_THAT(cli::help_text(sim_command(), "sim"), HasSubstr("rig.horizontal.direction=1"));
}

// The resolved tree of a --push is the tree of the --set overrides it stands for: config.yaml
// shows exactly what ran.
TEST(PushArgs, ResolvesToTheTreeOfItsSets) {
  const std::filesystem::path scenario =
      std::filesystem::path(STRIDE_CONFIG_DIR) / "scenarios" / "push_3N_adaptive.yaml";
  const runtime::Scenario pushed =
      runtime::load_scenario(scenario, parse_sim_args({"x", "--push", "aft:3@15/0.2"}).sets);
  const std::vector<runtime::Override> sets = {
      {"rig.horizontal.direction", "-1"},
      {"sim.disturbances",
       "[{propeller: horizontal, type: pulse, start_s: 15, magnitude_N: -3, duration_s: 0.2}]"}};
  const runtime::Scenario written = runtime::load_scenario(scenario, sets);
  EXPECT_EQ(pushed.config.to_yaml(), written.config.to_yaml());
  const auto d = pushed.config.section("sim").list("disturbances");
  ASSERT_EQ(d.size(), 1u);  // the scenario's own 3 N step is replaced
  EXPECT_EQ(d[0].string("type"), "pulse");
  EXPECT_DOUBLE_EQ(d[0].number("magnitude_N", -10, 10), -3.0);
  EXPECT_DOUBLE_EQ(d[0].number("duration_s", 0, 10), 0.2);
  EXPECT_DOUBLE_EQ(pushed.config.section("rig.horizontal").number("direction", -1, 1), -1.0);
  EXPECT_EQ(pushed.config.source_of("sim.disturbances.0.magnitude_N"), "--push aft:3@15/0.2");
}

TEST(SweepCellArgs, ScenarioOverridesAndFolder) {
  const SweepCellArgs a =
      parse_sweep_cell_args({"s.yaml", "--set", "scenario.seed=2", "--out", "cell"});
  EXPECT_EQ(a.scenario_path, "s.yaml");
  EXPECT_EQ(a.out_dir, "cell");
  ASSERT_EQ(a.sets.size(), 1u);
  EXPECT_TRUE(SameOverride(a.sets[0], "scenario.seed", "2", "--set"));
  EXPECT_EQ(UsageMessage(parse_sweep_cell_args, {"s.yaml"}), "missing --out DIR");
}

TEST(ReportArgs, OptionsGoToTheScriptAsGiven) {
  const ReportArgs a =
      parse_report_args({"run", "--window", "1", "--out", "elsewhere", "--window-start", "2.5"});
  EXPECT_EQ(a.dir, "run");
  EXPECT_THAT(a.passthrough,
              ElementsAre("--window", "1", "--out", "elsewhere", "--window-start", "2.5"));
  EXPECT_EQ(UsageMessage(parse_report_args, {"run", "--window", "soon"}),
            "--window soon: expected a number >= 0");
  EXPECT_EQ(UsageMessage(parse_report_args, {}), "missing <run-or-sweep-dir>");
}

TEST(NodeArgs, EachKindHasItsOwnOptions) {
  const NodeArgs sim = parse_node_args(
      {"sim", "rigid_walk", "--duration", "2", "--set", "bus.domain_id=3", "--set",
       "controller.hlip.z0_m=0.3", "--bus", "b.yaml", "--out", "run", "--no-log", "--real-time"});
  EXPECT_EQ(sim.kind, "sim");
  EXPECT_EQ(sim.scenario, "rigid_walk");
  ASSERT_EQ(sim.sets.size(), 2u);
  EXPECT_TRUE(SameOverride(sim.sets[0], "scenario.duration_s", "2", "--duration"));
  EXPECT_TRUE(SameOverride(sim.sets[1], "controller.hlip.z0_m", "0.3", "--set"));
  ASSERT_EQ(sim.bus_sets.size(), 1u);
  EXPECT_EQ(sim.bus_sets[0], (std::pair<std::string, std::string>("bus.domain_id", "3")));
  EXPECT_EQ(sim.bus_file, "b.yaml");
  EXPECT_EQ(sim.out_dir, "run");
  EXPECT_FALSE(sim.log);
  EXPECT_TRUE(sim.real_time);

  const NodeArgs controller = parse_node_args({"controller", "rigid_walk", "--seed", "4"});
  EXPECT_EQ(controller.kind, "controller");
  EXPECT_TRUE(controller.log);
  // What only the sim node does is not an option of the controller.
  for (const char* sim_only : {"--out", "--no-log", "--real-time"}) {
    EXPECT_THAT(UsageMessage(parse_node_args, {"controller", "rigid_walk", sim_only, "x"}),
                StartsWith(std::string(sim_only) + ": unknown option"));
  }

  const NodeArgs hardware = parse_node_args(
      {"hardware", "rigid_walk", "--dry-run", "--hw", "mine.yaml", "--set", "hw.serial.baud=9600"});
  EXPECT_EQ(hardware.kind, "hardware");
  EXPECT_TRUE(hardware.dry_run);
  EXPECT_EQ(hardware.hw_file, "mine.yaml");
  ASSERT_EQ(hardware.sets.size(), 1u);
  EXPECT_THAT(UsageMessage(parse_node_args, {"hardware", "rigid_walk", "--real-time"}),
              StartsWith("--real-time: unknown option"));

  const NodeArgs propellers =
      parse_node_args({"propellers", "--hw", "rig.yaml", "--out", "log", "--set", "sim.x=1"});
  EXPECT_EQ(propellers.kind, "propellers");
  EXPECT_EQ(propellers.scenario, "");
  EXPECT_EQ(propellers.hw_file, "rig.yaml");
  EXPECT_EQ(propellers.out_dir, "log");
  EXPECT_EQ(UsageMessage(parse_node_args, {"propellers", "rigid_walk"}),
            "rigid_walk: unexpected argument");
  EXPECT_THAT(UsageMessage(parse_node_args, {"sim", "rigid_walk", "--dry-run"}),
              StartsWith("--dry-run: unknown option"));
}

TEST(NodeArgs, KindIsRequiredAndNamed) {
  std::string command;
  EXPECT_EQ(UsageMessage(parse_node_args, {}, &command),
            "missing sub-command: sim, controller, hardware or propellers");
  EXPECT_EQ(command, "node");
  EXPECT_EQ(UsageMessage(parse_node_args, {"simm", "rigid_walk"}),
            "simm: unknown sub-command, expected sim, controller, hardware or propellers (did "
            "you mean sim?)");
  EXPECT_EQ(UsageMessage(parse_node_args, {"sim"}, &command), "missing <scenario>");
  EXPECT_EQ(command, "node sim");
  // One node per process: a second kind is a scenario name too many.
  EXPECT_EQ(UsageMessage(parse_node_args, {"sim", "rigid_walk", "controller"}),
            "controller: unexpected argument");
  // The options follow the kind.
  EXPECT_EQ(UsageMessage(parse_node_args, {"--out", "run", "sim", "rigid_walk"}),
            "--out: give it after `sim`");
}

TEST(LaunchArgs, FileAndOverrides) {
  const LaunchArgs a = parse_launch_args(
      {"l.yaml", "--set", "launch.nodes.0.extra_args=[--set, hw.serial.device=/dev/ttyACM1]"});
  EXPECT_EQ(a.file, "l.yaml");
  ASSERT_EQ(a.sets.size(), 1u);
  EXPECT_EQ(a.sets[0].first, "launch.nodes.0.extra_args");
  EXPECT_EQ(a.sets[0].second, "[--set, hw.serial.device=/dev/ttyACM1]");
  EXPECT_EQ(UsageMessage(parse_launch_args, {"l.yaml", "--set"}),
            "--set: needs a value (key=value)");
  EXPECT_EQ(UsageMessage(parse_launch_args, {}), "missing <launch.yaml>");
  EXPECT_EQ(UsageMessage(parse_launch_args, {"a.yaml", "b.yaml"}), "b.yaml: unexpected argument");
}

TEST(TopicArgs, VerbsTopicAndBus) {
  const TopicArgs list = parse_topic_args({"list", "--seconds", "3"});
  EXPECT_EQ(list.verb, "list");
  EXPECT_DOUBLE_EQ(list.seconds, 3.0);
  EXPECT_EQ(list.count, -1);
  const TopicArgs echo =
      parse_topic_args({"echo", "joint_states", "--count", "1", "--set", "bus.domain_id=5"});
  EXPECT_EQ(echo.verb, "echo");
  EXPECT_EQ(echo.topic, "/joint_states");
  EXPECT_EQ(echo.count, 1);
  EXPECT_DOUBLE_EQ(echo.seconds, -1.0);
  ASSERT_EQ(echo.node.bus_sets.size(), 1u);
  const TopicArgs hz = parse_topic_args({"hz", "/stride/observation", "--seconds", "2.5"});
  EXPECT_EQ(hz.topic, "/stride/observation");
  EXPECT_EQ(UsageMessage(parse_topic_args, {"echo"}), "missing <topic>");
  EXPECT_EQ(UsageMessage(parse_topic_args, {"list", "/joint_states"}),
            "/joint_states: unexpected argument");
  EXPECT_EQ(UsageMessage(parse_topic_args, {"hz", "/x", "--set", "a.b=1"}),
            "--set a.b=1: only bus.* keys apply here");
  EXPECT_EQ(UsageMessage(parse_topic_args, {"echo", "/x", "--count", "0"}),
            "--count 0: expected an integer >= 1");
  EXPECT_EQ(UsageMessage(parse_topic_args, {}), "missing sub-command: list, echo or hz");
}

TEST(LogArgs, InfoAndExport) {
  const LogArgs info = parse_log_args({"info", "run/log.mcap"});
  EXPECT_EQ(info.verb, "info");
  EXPECT_EQ(info.log_file, "run/log.mcap");
  const LogArgs csv = parse_log_args({"export-csv", "run/log.mcap", "--topic", "/imu", "--topic",
                                      "/joint_states", "--out", "csv"});
  EXPECT_EQ(csv.verb, "export-csv");
  EXPECT_THAT(csv.topics, ElementsAre("/imu", "/joint_states"));
  EXPECT_EQ(csv.out_dir, "csv");
  EXPECT_EQ(UsageMessage(parse_log_args, {"info"}), "missing <log.mcap>");
  EXPECT_EQ(UsageMessage(parse_log_args, {"info", "a.mcap", "b.mcap"}),
            "b.mcap: unexpected argument");
  EXPECT_EQ(UsageMessage(parse_log_args, {"frobnicate"}),
            "frobnicate: unknown sub-command, expected info or export-csv");
  EXPECT_EQ(UsageMessage(parse_log_args, {"info", "a.mcap", "--topic", "/imu"}),
            "--topic: unknown option");
}

TEST(PageAndServeArgs, Options) {
  const PageArgs page = parse_page_args({"run", "--rate", "100", "--out", "p.html"});
  EXPECT_EQ(page.run_dir, "run");
  EXPECT_EQ(page.out, "p.html");
  EXPECT_DOUBLE_EQ(page.options.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(parse_page_args({"run"}).options.rate_hz, web::RunPageOptions{}.rate_hz);
  EXPECT_EQ(UsageMessage(parse_page_args, {"run", "--rate", "0"}),
            "--rate 0: expected a number in [1, 1000]");

  const ServeArgs d = parse_serve_args({"."});
  EXPECT_EQ(d.host, "127.0.0.1");
  EXPECT_EQ(d.port, 8000);
  const ServeArgs a = parse_serve_args({".", "--port", "0", "--host", "::1"});
  EXPECT_EQ(a.port, 0);
  EXPECT_EQ(a.host, "::1");
  for (const char* bad : {"70000", "8.5", "-1", "http"}) {
    EXPECT_EQ(UsageMessage(parse_serve_args, {".", "--port", bad}),
              std::string("--port ") + bad + ": expected an integer in [0, 65535]");
  }
  EXPECT_EQ(UsageMessage(parse_serve_args, {}), "missing <dir>");
}

TEST(HwArgs, ScenarioCheckAndCalibrate) {
  const HwArgs run =
      parse_hw_args({"rigid_walk", "--dry-run", "--duration", "2", "--out", "run", "--no-log",
                     "--hw", "mine.yaml", "--set", "hw.serial.device=/dev/ttyACM1"});
  EXPECT_EQ(run.target, "rigid_walk");
  EXPECT_TRUE(run.dry_run);
  EXPECT_FALSE(run.log);
  EXPECT_EQ(run.out_dir, "run");
  EXPECT_EQ(run.hw_file, "mine.yaml");
  ASSERT_EQ(run.sets.size(), 2u);
  EXPECT_TRUE(SameOverride(run.sets[0], "scenario.duration_s", "2", "--duration"));
  EXPECT_TRUE(SameOverride(run.sets[1], "hw.serial.device", "/dev/ttyACM1", "--set"));

  const HwArgs check = parse_hw_args({"check", "--set", "hw.serial.device=/dev/ttyACM1"});
  EXPECT_EQ(check.target, "check");
  ASSERT_EQ(check.sets.size(), 1u);
  EXPECT_EQ(parse_hw_args({"calibrate", "--hw", "mine.yaml"}).hw_file, "mine.yaml");
  // The hw file may come first: both have it.
  EXPECT_EQ(parse_hw_args({"--hw", "mine.yaml", "check"}).hw_file, "mine.yaml");

  EXPECT_EQ(UsageMessage(parse_hw_args, {}),
            "missing <scenario> or a sub-command (check or calibrate)");
  EXPECT_EQ(UsageMessage(parse_hw_args, {"check", "--dry-run"}), "--dry-run: unknown option");
  EXPECT_EQ(UsageMessage(parse_hw_args, {"--dry-run", "check"}),
            "--dry-run: not an option of stride hw check");
  EXPECT_EQ(UsageMessage(parse_hw_args, {"rigid_walk", "check"}),
            "rigid_walk: unexpected argument");
}

// ---- the tool's dispatch ----

struct Tool {
  std::vector<cli::Command> commands;
  std::vector<Words> ran;  // what each run function was given

  Tool() {
    commands = {{"sim", sim_command(),
                 [this](const Words& w) {
                   ran.push_back(w);
                   parse_sim_args(w);
                   return 0;
                 }},
                {"bench", bench_command(),
                 [this](const Words& w) {
                   ran.push_back(w);
                   return 11;
                 }},
                {"bench dds", bench_dds_command(),
                 [this](const Words& w) {
                   ran.push_back(w);
                   return 12;
                 }},
                {"node", node_command(), [this](const Words& w) {
                   ran.push_back(w);
                   parse_node_args(w);
                   return 0;
                 }}};
  }

  int Run(const Words& words, std::string& out, std::string& err) {
    std::ostringstream o, e;
    const int code = cli::run_stride(commands, words, o, e);
    out = o.str();
    err = e.str();
    return code;
  }
};

TEST(RunStride, DispatchesToTheLongestMatchingCommand) {
  Tool tool;
  std::string out, err;
  EXPECT_EQ(tool.Run({"bench", "--json"}, out, err), 11);
  EXPECT_EQ(tool.Run({"bench", "dds", "--json"}, out, err), 12);
  ASSERT_EQ(tool.ran.size(), 2u);
  EXPECT_THAT(tool.ran[0], ElementsAre("--json"));
  EXPECT_THAT(tool.ran[1], ElementsAre("--json"));
}

TEST(RunStride, UsageErrorIsOneLineWithTheCommandAndAHint) {
  Tool tool;
  std::string out, err;
  EXPECT_EQ(tool.Run({"sim", "rigid_walk", "--duraton", "3"}, out, err), 2);
  EXPECT_EQ(out, "");
  EXPECT_EQ(err,
            "stride sim: --duraton: unknown option (did you mean --duration?) (see: stride sim "
            "--help)\n");
  EXPECT_EQ(tool.Run({"node", "sim"}, out, err), 2);
  EXPECT_EQ(err, "stride node sim: missing <scenario> (see: stride node sim --help)\n");
}

TEST(RunStride, HelpGoesToStdoutWithExitCodeZero) {
  Tool tool;
  std::string out, err;
  EXPECT_EQ(tool.Run({"sim", "--help"}, out, err), 0);
  EXPECT_THAT(out, HasSubstr("usage: stride sim"));
  EXPECT_EQ(err, "");
  EXPECT_EQ(tool.Run({"node", "hardware", "-h"}, out, err), 0);
  EXPECT_THAT(out, HasSubstr("usage: stride node hardware"));
  EXPECT_EQ(tool.Run({"help", "node", "hardware"}, out, err), 0);
  EXPECT_THAT(out, HasSubstr("--dry-run"));
  EXPECT_EQ(tool.Run({"help", "bench", "dds"}, out, err), 0);
  EXPECT_THAT(out, HasSubstr("usage: stride bench dds"));
  EXPECT_EQ(tool.ran.size(), 2u) << "help <command> runs nothing";
}

TEST(RunStride, CommandListIsGeneratedFromTheTable) {
  Tool tool;
  std::string out, err;
  for (const Words& w : {Words{"help"}, Words{"--help"}, Words{"-h"}}) {
    EXPECT_EQ(tool.Run(w, out, err), 0);
    EXPECT_THAT(out, StartsWith("usage: stride <command>"));
    for (const char* line : {"  sim <scenario> ", "  bench ", "  bench dds ",
                             "  node sim <scenario> ", "  node propellers "}) {
      EXPECT_THAT(out, HasSubstr(line));
    }
    EXPECT_THAT(out, HasSubstr(sim_command().summary));
    EXPECT_THAT(out, HasSubstr("exit codes: 0 ok, 1 the robot fell, 2 bad input"));
    EXPECT_EQ(err, "");
  }
  // "bench dds" is both bench's sub-command and a table entry: listed once.
  const auto first = out.find("  bench dds ");
  EXPECT_EQ(out.find("  bench dds ", first + 1), std::string::npos);
  // No command: the list, as an error.
  EXPECT_EQ(tool.Run({}, out, err), 2);
  EXPECT_EQ(out, "");
  EXPECT_THAT(err, StartsWith("usage: stride"));
}

TEST(RunStride, VersionIsTheProjectVersion) {
  Tool tool;
  std::string out, err;
  EXPECT_EQ(tool.Run({"--version"}, out, err), 0);
  EXPECT_EQ(out, std::string("stride ") + STRIDE_VERSION + "\n");
  EXPECT_EQ(cli::version_line(), std::string("stride ") + STRIDE_VERSION);
  EXPECT_THAT(cli::version_line(), ::testing::MatchesRegex("stride [0-9]+\\.[0-9]+\\.[0-9]+"));
}

TEST(RunStride, UnknownCommandSuggestsAKnownOne) {
  Tool tool;
  std::string out, err;
  EXPECT_EQ(tool.Run({"simm", "rigid_walk"}, out, err), 2);
  EXPECT_EQ(err, "stride: simm: unknown command (did you mean sim?) (see: stride help)\n");
  EXPECT_EQ(tool.Run({"--versoin"}, out, err), 2);
  EXPECT_THAT(err, HasSubstr("did you mean --version?"));
  EXPECT_EQ(tool.Run({"help", "frobnicate"}, out, err), 2);
  EXPECT_THAT(err, HasSubstr("frobnicate: unknown command"));
  EXPECT_TRUE(tool.ran.empty());
}

}  // namespace
}  // namespace stride::app
