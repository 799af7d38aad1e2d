// The command lines of the `stride` tool: for every command a plain struct of its parsed
// arguments, the cli::CommandSpec that describes its options (it parses them, prints --help and
// fills `stride help`) and the function that turns the words after the command into the struct.
//
// Parse functions throw cli::UsageError for a bad command line and cli::HelpRequested for
// --help / -h; cli::run_stride prints either. What they cannot know (scenario keys and ranges,
// files) is checked where it is used and reported as config::ConfigError.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.hpp"
#include "bench/bench_measure.hpp"
#include "runtime/scenario.hpp"
#include "web/run_page.hpp"

namespace stride::app {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

/// Video and picture options of `stride sim --video`, `stride render` and `stride view`.
struct PictureOptions {
  std::string video;          ///< --video FILE (sim) / --out FILE (render)
  std::string size;           ///< --video-size WxH
  std::string fps;            ///< --fps N
  std::string render_config;  ///< --render-config FILE (default: config/render/default.yaml)
  KeyValues sets;             ///< --set render.* / viewer.*
};

// ---- stride sim <scenario> ----
struct SimArgs {
  std::string scenario;                 ///< file or name
  std::vector<runtime::Override> sets;  ///< --duration, --seed, --set (not pictures), in order
  std::string out_dir;                  ///< --out DIR ("": runs/<scenario name>)
  bool log = true;                      ///< not --no-log
  PictureOptions pictures;  ///< --video, --video-size, --fps, --render-config, --set render.*
};
cli::CommandSpec sim_command();
SimArgs parse_sim_args(const std::vector<std::string>& args);

// ---- stride view <scenario> ----
struct ViewArgs {
  std::string scenario;
  std::vector<runtime::Override> sets;  ///< --duration, --seed, --set (not pictures), in order
  PictureOptions pictures;              ///< --render-config, --set render.* / viewer.*
  std::optional<double> exit_after_s;   ///< --exit-after S (wall-clock seconds)
};
cli::CommandSpec view_command();
ViewArgs parse_view_args(const std::vector<std::string>& args);

// ---- stride render <run-dir> ----
struct RenderArgs {
  std::string run_dir;
  PictureOptions pictures;  ///< video is --out FILE ("": <run-dir>/video.mp4)
};
cli::CommandSpec render_command();
RenderArgs parse_render_args(const std::vector<std::string>& args);

// ---- stride bench ----
struct BenchArgs {
  bool json = false;
  std::string scenario = "rigid_walk";
  bench::BenchSettings settings;  ///< --seconds, --repetitions
};
cli::CommandSpec bench_command();  ///< with `dds` as its sub-command
BenchArgs parse_bench_args(const std::vector<std::string>& args);

/// Options of the DDS commands: a scenario, its overrides and the bus settings.
struct NodeArgs {
  std::string kind;                     ///< stride node sim|controller|hardware|propellers
  std::string scenario;                 ///< file or name ("" for the propeller node)
  std::vector<runtime::Override> sets;  ///< --duration, --seed, --set (not bus.*), in order
  KeyValues bus_sets;                   ///< --set bus.<key>=...
  std::string bus_file;                 ///< --bus FILE (default file if "")
  std::string out_dir;                  ///< --out DIR
  bool log = true;                      ///< not --no-log
  bool real_time = false;  ///< --real-time: the sim node paces its cycles to the wall clock
  std::string hw_file;     ///< --hw FILE (hardware, propellers; "": config/hw/default.yaml)
  bool dry_run = false;    ///< --dry-run (hardware): the motors are never enabled
};

// ---- stride bench dds ----
struct BenchDdsArgs {
  double seconds = 5.0;
  double rate_hz = 1000.0;
  bool json = false;
  std::string role = "receiver";      ///< internal: the child processes are sender and echo
  std::vector<std::string> bus_args;  ///< --bus / --set bus.* as given (passed to the children)
  NodeArgs node;                      ///< the bus settings
};
cli::CommandSpec bench_dds_command();
BenchDdsArgs parse_bench_dds_args(const std::vector<std::string>& args);

// ---- stride sweep <sweep.yaml> ----
struct SweepArgs {
  std::string sweep_file;
  std::string out_dir;
  int jobs = 0;  ///< after parsing: --jobs, else one per hardware thread
  int shard_index = 0;
  int shard_count = 1;
  bool log = true;
  bool dry_run = false;
  bool collect = false;
};
cli::CommandSpec sweep_command();
SweepArgs parse_sweep_args(const std::vector<std::string>& args);

// ---- stride evaluate <benchmark.yaml> ----
struct EvaluateArgs {
  std::string benchmark_file;
  std::string out_dir;
  std::vector<std::string> controllers;  ///< --controllers a,b (empty: the file's)
  std::optional<int> trials;
  bool quick = false;
  int jobs = 0;  ///< after parsing: --jobs, else one per hardware thread
  int shard_index = 0;
  int shard_count = 1;
  bool log = false;
  bool dry_run = false;
  bool collect = false;
};
cli::CommandSpec evaluate_command();
EvaluateArgs parse_evaluate_args(const std::vector<std::string>& args);

/// `stride sweep --run-cell <scenario.yaml> [--set key=value]... --out DIR`: one cell of a
/// --no-log sweep (a child process of the sweep, not for users).
struct SweepCellArgs {
  std::string scenario_path;
  std::vector<runtime::Override> sets;
  std::string out_dir;
};
cli::CommandSpec sweep_cell_command();
SweepCellArgs parse_sweep_cell_args(const std::vector<std::string>& args);

// ---- stride report <run-or-sweep-dir> ----
struct ReportArgs {
  std::string dir;
  std::vector<std::string> passthrough;  ///< options handed to the report script as given
};
cli::CommandSpec report_command();
ReportArgs parse_report_args(const std::vector<std::string>& args);

// ---- stride node sim|controller|hardware|propellers ----
cli::CommandSpec node_command();
NodeArgs parse_node_args(const std::vector<std::string>& args);

// ---- stride launch <launch.yaml> ----
struct LaunchArgs {
  std::string file;
  KeyValues sets;  ///< --set launch.* keys of the file
};
cli::CommandSpec launch_command();
LaunchArgs parse_launch_args(const std::vector<std::string>& args);

// ---- stride topic list|echo|hz ----
struct TopicArgs {
  std::string verb;  ///< list, echo or hz
  std::string topic;
  double seconds = -1.0;  ///< --seconds (< 0: list listens 3 s, echo and hz until Ctrl-C)
  long count = -1;        ///< --count (< 0: no limit)
  NodeArgs node;          ///< the bus settings
};
cli::CommandSpec topic_command();
TopicArgs parse_topic_args(const std::vector<std::string>& args);

// ---- stride log info|export-csv <log.mcap> ----
struct LogArgs {
  std::string verb;  ///< info or export-csv
  std::string log_file;
  std::set<std::string> topics;  ///< export-csv --topic (empty: all)
  std::string out_dir;           ///< export-csv --out ("": csv/ next to the log)
};
cli::CommandSpec log_command();
LogArgs parse_log_args(const std::vector<std::string>& args);

// ---- stride page <run-dir> ----
struct PageArgs {
  std::string run_dir;
  std::string out;  ///< --out FILE ("": <run-dir>/report/run.html)
  web::RunPageOptions options;
};
cli::CommandSpec page_command();
PageArgs parse_page_args(const std::vector<std::string>& args);

// ---- stride serve <dir> ----
struct ServeArgs {
  std::string dir;
  std::string host = "127.0.0.1";
  int port = 8000;
};
cli::CommandSpec serve_command();
ServeArgs parse_serve_args(const std::vector<std::string>& args);

// ---- stride hw <scenario>|check|calibrate ----
struct HwArgs {
  std::string target;  ///< scenario, "check" or "calibrate"
  std::string hw_file;
  std::string out_dir;
  bool dry_run = false;
  bool log = true;
  std::vector<runtime::Override> sets;  ///< --duration, --set, in order
};
cli::CommandSpec hw_command();
HwArgs parse_hw_args(const std::vector<std::string>& args);

}  // namespace stride::app
