// `stride evaluate <benchmark.yaml>`: every controller of a benchmark under every condition, as
// seeded trials in parallel child processes (the sweep's runner: resumable, shardable), scored
// into DIR/scorecard.json and DIR/scorecard.md. See docs/benchmark.md.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <nlohmann/json.hpp>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "config/config.hpp"
#include "evaluate/benchmark.hpp"
#include "evaluate/scorecard.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/sweep_table.hpp"

namespace stride::app {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string command_line(const std::vector<std::string>& args) {
  std::string s = "stride evaluate";
  for (const auto& a : args) s += " " + a;
  return s;
}

// What the trial was, beside the child's own cell.json: controller, condition and draws.
void write_trial_record(const evaluate::Trial& t, const fs::path& dir) {
  nlohmann::ordered_json j;
  j["controller"] = t.controller->name;
  j["condition"] = t.condition->id;
  j["battery"] = t.condition->battery;
  j["trial"] = t.trial;
  j["seed"] = t.cell.seed;
  nlohmann::ordered_json draws = nlohmann::ordered_json::object();
  for (const auto& [k, v] : t.draws) draws[k] = v;
  j["draws"] = draws;
  sweep::write_atomically(dir / "trial.json", j.dump(2) + "\n");
}

int print_headlines(const nlohmann::ordered_json& card) {
  for (const auto& c : card.at("controllers")) {
    const auto& h = c.at("headline");
    auto num = [](const nlohmann::ordered_json& v, const char* fmt) {
      if (v.is_null()) return std::string("null");
      char buf[32];
      std::snprintf(buf, sizeof(buf), fmt, v.get<double>());
      return std::string(buf);
    };
    std::printf(
        "  %-14s held push 95%% fore/aft %s/%s N, 1 s pulse %s/%s N, terrain %s, randomized %s, "
        "faults %s, speed error %s m/s, COT@0.2 %s\n",
        c.at("name").get<std::string>().c_str(), num(h["held_push_95_N"]["fore"], "%.0f").c_str(),
        num(h["held_push_95_N"]["aft"], "%.0f").c_str(),
        num(h["pulse_1s_95_N"]["fore"], "%.0f").c_str(),
        num(h["pulse_1s_95_N"]["aft"], "%.0f").c_str(),
        num(h["terrain_success_rate"], "%.2f").c_str(),
        num(h["randomized_success_rate"], "%.2f").c_str(),
        num(h["fault_handled_rate"], "%.2f").c_str(), num(h["speed_error_mps"], "%.3f").c_str(),
        num(h["cot_at_0p2"], "%.2f").c_str());
  }
  return 0;
}

int run_evaluate(const EvaluateArgs& opt, const std::vector<std::string>& raw_args) {
  evaluate::LoadOptions load;
  load.quick = opt.quick;
  load.trials = opt.trials;
  load.controllers = opt.controllers;
  const evaluate::Spec spec = evaluate::load_benchmark(opt.benchmark_file, load);
  // Every trial's scenario is loaded here, so a bad override stops before the first run.
  const std::vector<evaluate::Trial> trials = evaluate::expand_trials(spec);
  const fs::path dir =
      fs::absolute(opt.out_dir.empty() ? fs::path("runs") / "evaluations" /
                                             (spec.name + (spec.quick ? "-quick" : ""))
                                       : fs::path(opt.out_dir));
  const bool sharded = opt.shard_count > 1;
  const std::string label = spec.name + (sharded ? " shard " + std::to_string(opt.shard_index) +
                                                       "/" + std::to_string(opt.shard_count)
                                                 : "");

  std::size_t failed = 0;
  bool interrupted = false;
  if (!opt.collect) {
    std::vector<sweep::Job> jobs;
    std::map<std::string, const evaluate::Trial*> by_id;
    std::size_t mine = 0, skipped = 0;
    for (const auto& t : trials) {
      if (t.cell.index % static_cast<std::size_t>(opt.shard_count) !=
          static_cast<std::size_t>(opt.shard_index)) {
        continue;
      }
      ++mine;
      const fs::path cdir = sweep::cell_dir(dir, t.cell);
      const bool done = sweep::cell_status(t.cell, cdir).state == sweep::CellState::kDone;
      if (opt.dry_run) {
        std::printf("%zu\t%s\t%s\n", t.cell.index, t.cell.id.c_str(),
                    done ? "up to date" : "to run");
      }
      if (done) {
        ++skipped;
        continue;
      }
      jobs.push_back({t.cell.id, cdir, sweep::child_args(t.cell, cdir, opt.log)});
      by_id[t.cell.id] = &t;
    }
    if (opt.dry_run) {
      std::fprintf(stderr,
                   "%s: %zu controllers x %zu conditions x %d trials; %zu of %zu trials "
                   "in this shard, %zu to run, %zu up to date -> %s\n",
                   label.c_str(), spec.controllers.size(), spec.conditions.size(), spec.trials,
                   mine, trials.size(), jobs.size(), skipped, dir.c_str());
      return 0;
    }
    std::fprintf(stderr,
                 "evaluate %s: %zu trials, %zu to run, skipped %zu (up to date), %d jobs "
                 "-> %s\n",
                 label.c_str(), mine, jobs.size(), skipped, opt.jobs, dir.c_str());
    sweep::RunOptions run_options;
    run_options.label = "evaluate";
    run_options.jobs = opt.jobs;
    run_options.total = mine;
    run_options.skipped = skipped;
    const sweep::RunReport report =
        sweep::run_jobs(jobs, run_options, [&](const sweep::Job& job, const sweep::JobResult& r) {
          const evaluate::Trial& t = *by_id.at(job.id);
          sweep::write_cell_record(t.cell, job.dir, r.exit_code);
          write_trial_record(t, job.dir);
        });
    for (const auto& r : report.finished) failed += r.exit_code != 0 && r.exit_code != 1;
    interrupted = report.interrupted;
  }

  // Every shard scores whatever trials exist, so the last shard to finish leaves the full card.
  const std::vector<evaluate::TrialVerdict> verdicts = evaluate::read_verdicts(trials, dir);
  const nlohmann::ordered_json card =
      evaluate::scorecard_json(spec, trials, verdicts, {command_line(raw_args), utc_now()});
  fs::create_directories(dir);
  sweep::write_atomically(dir / "scorecard.json", card.dump(2) + "\n");
  // The figures (stride report on this folder: success against impulse, terrain bars, the fault
  // table); the scorecard stands without them where matplotlib is missing.
  std::string markdown = evaluate::scorecard_markdown(card);
  if (!opt.dry_run && cmd_report({dir.string()}) == 0) {
    markdown +=
        "## Figures\n\nDrawn by `stride report` into report/ (index.html has the fault "
        "table).\n\n";
    for (const char* stem : {"eval_push_success", "eval_terrain", "eval_energy"}) {
      if (fs::exists(dir / "report" / (std::string(stem) + ".png"))) {
        markdown += std::string("![") + stem + "](report/" + stem + ".png)\n\n";
      }
    }
  } else {
    std::fprintf(stderr,
                 "evaluate: no figures (stride report failed); the scorecard is "
                 "complete without them\n");
  }
  sweep::write_atomically(dir / "scorecard.md", markdown);
  std::size_t judged = 0, missing = 0, errors = 0;
  for (const auto& v : verdicts) {
    judged += v.state == evaluate::TrialVerdict::State::kJudged;
    missing += v.state == evaluate::TrialVerdict::State::kMissing;
    errors += v.state == evaluate::TrialVerdict::State::kError;
  }
  std::printf("evaluate %s: %zu of %zu trials scored (%zu not run, %zu errors)%s -> %s\n",
              label.c_str(), judged, trials.size(), missing, errors,
              interrupted ? ", INTERRUPTED" : "", (dir / "scorecard.json").c_str());
  print_headlines(card);
  if (interrupted) return 130;
  return failed > 0 || errors > 0 ? 1 : 0;
}

}  // namespace

int cmd_evaluate(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  const EvaluateArgs opt = parse_evaluate_args(args);
  try {
    return run_evaluate(opt, args);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "stride evaluate: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride evaluate: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
