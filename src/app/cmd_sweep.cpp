// `stride sweep <sweep.yaml>`: a grid of simulation runs in parallel child processes, resumable,
// shardable over machines, merged into one table. See docs/sweep.md.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/sweep_spec.hpp"
#include "sweep/sweep_table.hpp"

namespace stride::app {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

// The child of a --no-log sweep: `stride sim --no-log` writes no run folder at all, but a cell
// needs config.yaml and summary.json, so this runs the simulation without the per-cycle CSV
// and writes what `stride sim --out` writes except cycles.csv.
//   stride sweep --run-cell <scenario.yaml> [--set key=value]... --out DIR
int run_cell(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const SweepCellArgs parsed = parse_sweep_cell_args(args);
  const std::string& scenario_path = parsed.scenario_path;
  const std::string& out_dir = parsed.out_dir;
  const std::vector<runtime::Override>& sets = parsed.sets;
  try {
    const runtime::Scenario scenario = runtime::load_scenario(scenario_path, sets);
    const registry::Registry registry = builtin::make_registry();
    const builtin::Built run = builtin::build(registry, scenario, "sim");
    runtime::RunFolder folder(out_dir, scenario, runtime::RunFolderOptions{false});
    runtime::RunOptions options;
    options.folder = &folder;
    const runtime::RunOutput out = runtime::run(scenario, *run.backend, *run.controller, options);
    const auto& s = out.summary;
    folder.finish(s);  // a summary.json means the run finished
    std::printf("%s -> %s\n", runtime::result_line(scenario.name, s).c_str(), out_dir.c_str());
    return s.outcome == runtime::Outcome::kWalked ? 0 : 1;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "stride sweep --run-cell: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride sweep --run-cell: error: %s\n", e.what());
    return 2;
  }
}

int run_sweep(const SweepArgs& opt) {
  const sweep::Spec spec = sweep::load_spec(opt.sweep_file);
  // Every cell is loaded here, so a typo in any of them stops the sweep before the first run.
  const std::vector<sweep::Cell> cells = sweep::expand_cells(spec);
  const fs::path dir = fs::absolute(opt.out_dir.empty() ? fs::path("runs") / "sweeps" / spec.name
                                                        : fs::path(opt.out_dir));
  const bool sharded = opt.shard_count > 1;
  const std::string label = spec.name + (sharded ? " shard " + std::to_string(opt.shard_index) +
                                                       "/" + std::to_string(opt.shard_count)
                                                 : "");

  if (opt.collect && !opt.dry_run) {
    const sweep::TableCounts counts = sweep::write_table(spec, cells, dir);
    std::printf("%s: collected %zu of %zu cells (%zu without a result) -> %s\n", spec.name.c_str(),
                counts.rows, cells.size(), counts.missing, (dir / "table.csv").c_str());
    return 0;
  }

  std::vector<const sweep::Cell*> mine;
  std::vector<sweep::Job> jobs;
  std::size_t skipped = 0;
  for (const auto& cell : cells) {
    if (cell.index % static_cast<std::size_t>(opt.shard_count) !=
        static_cast<std::size_t>(opt.shard_index)) {
      continue;
    }
    mine.push_back(&cell);
    const fs::path cdir = sweep::cell_dir(dir, cell);
    const bool done = sweep::cell_status(cell, cdir).state == sweep::CellState::kDone;
    if (opt.dry_run) {
      std::printf("%zu\t%s\t%s\n", cell.index, cell.id.c_str(), done ? "up to date" : "to run");
    }
    if (done) {
      ++skipped;
    } else {
      jobs.push_back({cell.id, cdir, sweep::child_args(cell, cdir, opt.log)});
    }
  }
  if (opt.dry_run) {
    std::fprintf(stderr, "%s: %zu of %zu cells, %zu to run, %zu up to date -> %s\n", label.c_str(),
                 mine.size(), cells.size(), jobs.size(), skipped, dir.c_str());
    return 0;
  }

  std::fprintf(stderr, "sweep %s: %zu cells, %zu to run, skipped %zu (up to date), %d jobs -> %s\n",
               label.c_str(), mine.size(), jobs.size(), skipped, opt.jobs, dir.c_str());
  std::map<std::string, const sweep::Cell*> by_id;
  for (const auto* c : mine) by_id[c->id] = c;
  sweep::RunOptions run_options;
  run_options.jobs = opt.jobs;
  run_options.total = mine.size();
  run_options.skipped = skipped;
  const sweep::RunReport report =
      sweep::run_jobs(jobs, run_options, [&](const sweep::Job& job, const sweep::JobResult& r) {
        sweep::write_cell_record(*by_id.at(job.id), job.dir, r.exit_code);
      });

  std::size_t fell = 0, failed = 0;
  for (const auto& r : report.finished) {
    fell += r.exit_code == 1;
    failed += r.exit_code != 0 && r.exit_code != 1;
  }
  // Every shard merges whatever cells exist, so the last shard to finish leaves the full table.
  const sweep::TableCounts counts = sweep::write_table(spec, cells, dir);
  std::printf(
      "%s: %zu cells, ran %zu, skipped %zu (up to date), %zu fell, %zu failed%s -> %s (%zu of "
      "%zu cells)\n",
      label.c_str(), mine.size(), report.finished.size(), skipped, fell, failed,
      report.interrupted ? ", INTERRUPTED" : "", (dir / "table.csv").c_str(), counts.rows,
      cells.size());
  if (report.interrupted) return 130;
  return failed > 0 ? 1 : 0;
}

}  // namespace

int cmd_sweep(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "--run-cell") {
    return run_cell(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const SweepArgs opt = parse_sweep_args(args);
  try {
    return run_sweep(opt);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "stride sweep: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride sweep: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
