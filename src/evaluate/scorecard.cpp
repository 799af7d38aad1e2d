#include "evaluate/scorecard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "sweep/sweep_table.hpp"

namespace stride::evaluate {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

json read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return json();
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
}

std::optional<double> number_at(const json& j, std::initializer_list<const char*> path) {
  const json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return std::nullopt;
    at = &(*at)[key];
  }
  if (!at->is_number()) return std::nullopt;
  const double v = at->get<double>();
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

json number_or_null(std::optional<double> v) { return v ? json(*v) : json(nullptr); }

// The metrics a cell reports, each the mean over the trials that walked (a fallen run's speed
// and power describe the fall, not the controller), with how many trials that is.
struct MetricSpec {
  const char* name;
  std::initializer_list<const char*> path;
};
const MetricSpec kMetrics[] = {
    {"velocity_error_mps", {"velocity_error_mps"}},
    {"mean_velocity_mps", {"mean_velocity_mps"}},
    {"stance_slip_rms_mps", {"stance_slip_rms_mps"}},
    {"power_mean_W", {"power_mean_W"}},
    {"cot", {"cot"}},
    {"push_velocity_error_after_mps", {"push", "step_velocity_error_after_mps"}},
};

struct Tally {
  int trials = 0;  // judged
  int successes = 0;
  int missing = 0;
  int errors = 0;
  std::map<std::string, std::pair<double, int>> sums;  // metric -> (sum, n) over walked trials
  std::map<std::string, int> failures;                 // why -> count
};

Tally tally(const std::vector<const TrialVerdict*>& vs) {
  Tally t;
  for (const TrialVerdict* v : vs) {
    if (v->state == TrialVerdict::State::kMissing) {
      ++t.missing;
      continue;
    }
    if (v->state == TrialVerdict::State::kError) {
      ++t.errors;
      continue;
    }
    ++t.trials;
    t.successes += v->success;
    if (!v->success) ++t.failures[v->why];
    if (v->outcome != "walked") continue;
    for (const auto& m : kMetrics) {
      if (const auto x = number_at(v->summary, m.path)) {
        auto& [sum, n] = t.sums[m.name];
        sum += *x;
        ++n;
      }
    }
  }
  return t;
}

std::optional<double> rate_of(const Tally& t) {
  return t.trials > 0 ? std::optional<double>(static_cast<double>(t.successes) / t.trials)
                      : std::nullopt;
}

ordered_json interval_json(const Tally& t) {
  if (t.trials == 0) return nullptr;
  const Interval w = wilson_interval(t.successes, t.trials);
  return ordered_json::array({w.low, w.high});
}

ordered_json tally_json(const Tally& t) {
  ordered_json j;
  j["trials"] = t.trials;
  j["successes"] = t.successes;
  j["success_rate"] = number_or_null(rate_of(t));
  j["wilson95"] = interval_json(t);
  j["missing"] = t.missing;
  j["errors"] = t.errors;
  return j;
}

std::optional<double> metric_mean(const Tally& t, const std::string& name) {
  const auto it = t.sums.find(name);
  if (it == t.sums.end() || it->second.second == 0) return std::nullopt;
  return it->second.first / it->second.second;
}

// The largest force F of a direction's push cells of one kind such that every cell with force
// <= F succeeded in >= 95 % of its trials (and ran all of them); null if the weakest failed.
json force_95(const std::vector<std::pair<const Condition*, Tally>>& cells, const std::string& kind,
              std::optional<double> duration_s, const std::string& direction, int planned) {
  std::vector<std::pair<double, const Tally*>> forces;
  for (const auto& [c, t] : cells) {
    if (c->battery != "push" || c->words.at("type") != kind ||
        c->words.at("direction") != direction) {
      continue;
    }
    if (duration_s && std::abs(c->numbers.at("duration_s") - *duration_s) > 1e-9) continue;
    forces.push_back({c->numbers.at("force_N"), &t});
  }
  if (forces.empty()) return nullptr;
  std::sort(forces.begin(), forces.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  json best = nullptr;
  for (const auto& [f, t] : forces) {
    if (t->trials < planned || static_cast<double>(t->successes) < 0.95 * t->trials) break;
    best = f;
  }
  return best;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string md_value(const ordered_json& v, int digits = 3) {
  if (v.is_null()) return "—";
  if (v.is_number()) return fixed(v.get<double>(), digits);
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string md_rate(const ordered_json& cell) {
  const int n = cell.at("trials").get<int>();
  if (n == 0) return "not run";
  std::string s = std::to_string(cell.at("successes").get<int>()) + "/" + std::to_string(n);
  const auto& w = cell.at("wilson95");
  s += " (" + fixed(w[0].get<double>(), 2) + "–" + fixed(w[1].get<double>(), 2) + ")";
  if (cell.at("missing").get<int>() > 0) {
    s += ", " + std::to_string(cell.at("missing").get<int>()) + " not run";
  }
  if (cell.at("errors").get<int>() > 0) {
    s += ", " + std::to_string(cell.at("errors").get<int>()) + " errors";
  }
  return s;
}

}  // namespace

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials;
  const double p = successes / n;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

TrialVerdict judge(const Condition& condition, const json& summary) {
  TrialVerdict v;
  v.state = TrialVerdict::State::kJudged;
  v.summary = summary;
  v.outcome = summary.value("outcome", std::string());
  const SuccessRule& rule = condition.success;
  if (rule.fault_handled) {
    // null (no fair trial of the fault), absent or not a word: not a handled fault.
    const json* h = summary.contains("faults") && summary["faults"].is_object() &&
                            summary["faults"].contains("handled")
                        ? &summary["faults"]["handled"]
                        : nullptr;
    const std::string handled = h == nullptr     ? std::string("not reported")
                                : h->is_string() ? h->get<std::string>()
                                : h->is_null()   ? std::string("not judged (null)")
                                                 : std::string("not reported");
    v.success = handled == "recovered" || handled == "safe_state";
    if (!v.success) v.why = "fault " + handled;
    return v;
  }
  if (rule.must_walk && v.outcome != "walked") {
    v.why = v.outcome.empty() ? std::string("no outcome") : v.outcome;
    return v;
  }
  if (rule.max_velocity_error_mps) {
    const auto err = number_at(summary, {"velocity_error_mps"});
    if (!err) {
      v.why = "speed error not measured";
      return v;
    }
    if (*err > *rule.max_velocity_error_mps) {
      v.why = "speed error above " + fixed(*rule.max_velocity_error_mps, 3) + " m/s";
      return v;
    }
  }
  v.success = true;
  return v;
}

std::vector<TrialVerdict> read_verdicts(const std::vector<Trial>& trials, const fs::path& dir) {
  std::vector<TrialVerdict> out;
  out.reserve(trials.size());
  for (const auto& t : trials) {
    const fs::path cdir = sweep::cell_dir(dir, t.cell);
    const sweep::CellStatus status = sweep::cell_status(t.cell, cdir);
    TrialVerdict v;
    if (status.state == sweep::CellState::kDone) {
      const json summary = read_json(cdir / "summary.json");
      if (summary.is_object()) {
        v = judge(*t.condition, summary);
      } else {
        v.state = TrialVerdict::State::kError;
      }
    } else if (status.state == sweep::CellState::kFailed) {
      v.state = TrialVerdict::State::kError;
    }
    out.push_back(std::move(v));
  }
  return out;
}

ordered_json scorecard_json(const Spec& spec, const std::vector<Trial>& trials,
                            const std::vector<TrialVerdict>& verdicts,
                            const ScorecardContext& context) {
  ordered_json card;
  card["benchmark"] = spec.name;
  card["description"] = spec.description;
  card["file"] = spec.file.string();
  card["command"] = context.command;
  card["date"] = context.date;
  card["quick"] = spec.quick;
  card["trials_per_cell"] = spec.trials;
  card["seeds"] = {spec.seed_base, spec.seed_base + static_cast<std::uint64_t>(spec.trials) - 1};
  card["method"] = {
      {"success_rate", "successes / judged trials; wilson95 is the Wilson score interval (95 %)"},
      {"success",
       "walked to the end of the run (outcome walked), and where the cell states it, "
       "|mean speed - desired| over the run's last half <= max_velocity_error_mps; fault cells: "
       "the summary's faults.handled is recovered or safe_state"},
      {"metrics", "means over the trials that walked; null when none did"},
      {"held_push_95_N",
       "largest held force F with every held push of that direction up to F succeeding in >= "
       "95 % of its trials; null if the weakest did not"},
  };
  ordered_json controllers = ordered_json::array();
  for (const auto& ctrl : spec.controllers) {
    // Group this controller's verdicts by condition, in the benchmark's order.
    std::vector<std::pair<const Condition*, Tally>> cells;
    for (const auto& cond : spec.conditions) {
      std::vector<const TrialVerdict*> vs;
      for (std::size_t i = 0; i < trials.size(); ++i) {
        if (trials[i].controller->name == ctrl.name && trials[i].condition == &cond) {
          vs.push_back(&verdicts[i]);
        }
      }
      cells.push_back({&cond, tally(vs)});
    }
    ordered_json jc;
    jc["name"] = ctrl.name;
    jc["scenario"] = ctrl.scenario.label;
    ordered_json overrides = ordered_json::object();
    for (const auto& o : ctrl.overrides) overrides[o.key] = o.value;
    jc["overrides"] = overrides;

    // Headline.
    ordered_json h;
    h["held_push_95_N"] = {{"fore", force_95(cells, "held", std::nullopt, "fore", spec.trials)},
                           {"aft", force_95(cells, "held", std::nullopt, "aft", spec.trials)}};
    h["pulse_1s_95_N"] = {{"fore", force_95(cells, "pulse", 1.0, "fore", spec.trials)},
                          {"aft", force_95(cells, "pulse", 1.0, "aft", spec.trials)}};
    auto pooled = [&](const std::string& battery) {
      Tally p;
      bool any = false;
      for (const auto& [c, t] : cells) {
        if (c->battery != battery) continue;
        any = true;
        p.trials += t.trials;
        p.successes += t.successes;
        p.missing += t.missing;
        p.errors += t.errors;
      }
      return any ? std::optional<Tally>(p) : std::nullopt;
    };
    for (const auto& [key, battery] :
         std::vector<std::pair<std::string, std::string>>{{"terrain_success_rate", "terrain"},
                                                          {"randomized_success_rate", "mismatch"},
                                                          {"fault_handled_rate", "faults"}}) {
      const auto p = pooled(battery);
      h[key] = p ? number_or_null(rate_of(*p)) : json(nullptr);
      h[key.substr(0, key.size() - 5) + "_wilson95"] = p ? interval_json(*p) : ordered_json();
    }
    std::optional<double> speed_sum;
    int speed_n = 0;
    std::optional<double> cot_02;
    for (const auto& [c, t] : cells) {
      if (c->battery != "speed") continue;
      if (const auto e = metric_mean(t, "velocity_error_mps")) {
        speed_sum = speed_sum.value_or(0.0) + *e;
        ++speed_n;
      }
      if (std::abs(c->numbers.at("speed_mps") - 0.2) < 1e-9) cot_02 = metric_mean(t, "cot");
    }
    h["speed_error_mps"] = speed_n > 0 ? json(*speed_sum / speed_n) : json(nullptr);
    h["speed_error_speeds"] = speed_n;
    h["cot_at_0p2"] = number_or_null(cot_02);
    jc["headline"] = h;

    ordered_json jcells = ordered_json::array();
    for (const auto& [c, t] : cells) {
      ordered_json jcell;
      jcell["battery"] = c->battery;
      jcell["id"] = c->id;
      ordered_json condition = ordered_json::object();
      for (const auto& [k, v] : c->words) condition[k] = v;
      for (const auto& [k, v] : c->numbers) condition[k] = v;
      if (c->battery == "push" && !c->numbers.count("duration_s")) {
        condition["duration_s"] = nullptr;  // held
        condition["impulse_Ns"] = nullptr;
      }
      condition["run_s"] = c->duration_s;
      jcell["condition"] = condition;
      const ordered_json counts = tally_json(t);
      for (const auto& [k, v] : counts.items()) jcell[k] = v;
      ordered_json metrics;
      for (const auto& m : kMetrics) {
        metrics[m.name] = number_or_null(metric_mean(t, m.name));
      }
      const auto vn = t.sums.find("velocity_error_mps");
      metrics["walked_trials"] = vn == t.sums.end() ? 0 : vn->second.second;
      jcell["metrics"] = metrics;
      ordered_json why = ordered_json::object();
      for (const auto& [k, n] : t.failures) why[k] = n;
      jcell["failures"] = why;
      jcells.push_back(jcell);
    }
    jc["cells"] = jcells;
    controllers.push_back(jc);
  }
  card["controllers"] = controllers;
  return card;
}

std::string scorecard_markdown(const ordered_json& card) {
  std::ostringstream md;
  const auto& ctrls = card.at("controllers");
  md << "# Scorecard: benchmark " << card.at("benchmark").get<std::string>() << "\n\n";
  md << "`" << card.at("command").get<std::string>() << "` on "
     << card.at("date").get<std::string>()
     << (card.at("quick").get<bool>() ? " (quick battery)" : "") << ", "
     << card.at("trials_per_cell").get<int>() << " trials per cell, seeds "
     << card.at("seeds")[0].get<std::uint64_t>() << "–" << card.at("seeds")[1].get<std::uint64_t>()
     << ".\n\n";
  md << "Success: " << card.at("method").at("success").get<std::string>()
     << ". Rates are successes/trials with the Wilson 95 % interval in brackets; metrics are "
        "means over the trials that walked (— when none did or the battery was not run).\n\n";
  md << "## Headline\n\n| | ";
  for (const auto& c : ctrls) md << c.at("name").get<std::string>() << " | ";
  md << "\n|---|";
  for (std::size_t i = 0; i < ctrls.size(); ++i) md << "---|";
  md << "\n";
  auto row = [&](const std::string& label, auto&& value) {
    md << "| " << label << " | ";
    for (const auto& c : ctrls) md << value(c.at("headline")) << " | ";
    md << "\n";
  };
  row("largest held push, ≥ 95 %, fore / aft (N)", [](const auto& h) {
    return md_value(h["held_push_95_N"]["fore"], 0) + " / " +
           md_value(h["held_push_95_N"]["aft"], 0);
  });
  row("largest 1 s pulse, ≥ 95 %, fore / aft (N)", [](const auto& h) {
    return md_value(h["pulse_1s_95_N"]["fore"], 0) + " / " + md_value(h["pulse_1s_95_N"]["aft"], 0);
  });
  for (const auto& [key, label] : std::vector<std::pair<std::string, std::string>>{
           {"terrain_success", "terrain success rate"},
           {"randomized_success", "randomized-model success rate"},
           {"fault_handled", "faults handled"}}) {
    row(label, [&](const auto& h) {
      const auto& r = h[key + "_rate"];
      if (r.is_null()) return std::string("—");
      const auto& w = h[key + "_wilson95"];
      return fixed(r.template get<double>(), 2) + " (" + fixed(w[0].template get<double>(), 2) +
             "–" + fixed(w[1].template get<double>(), 2) + ")";
    });
  }
  row("speed error, mean over speeds (m/s)",
      [](const auto& h) { return md_value(h["speed_error_mps"]); });
  row("COT at 0.2 m/s", [](const auto& h) { return md_value(h["cot_at_0p2"], 2); });
  md << "\n";

  // One table per battery: a row per cell, a column per controller.
  const auto& first = ctrls.at(0).at("cells");
  std::vector<std::string> batteries;
  for (const auto& cell : first) {
    const std::string b = cell.at("battery").get<std::string>();
    if (std::find(batteries.begin(), batteries.end(), b) == batteries.end()) batteries.push_back(b);
  }
  for (const auto& b : batteries) {
    md << "## " << b << "\n\n| cell | ";
    for (const auto& c : ctrls) md << c.at("name").get<std::string>() << " | ";
    md << "\n|---|";
    for (std::size_t i = 0; i < ctrls.size(); ++i) md << "---|";
    md << "\n";
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (first[k].at("battery").get<std::string>() != b) continue;
      md << "| " << first[k].at("id").get<std::string>() << " | ";
      for (const auto& c : ctrls) {
        const auto& cell = c.at("cells")[k];
        const auto& m = cell.at("metrics");
        md << md_rate(cell);
        if (b == "push") {
          md << "; after " << md_value(m.at("push_velocity_error_after_mps")) << " m/s";
        } else if (b != "faults") {
          md << "; err " << md_value(m.at("velocity_error_mps")) << " m/s";
        }
        if (b == "speed") md << ", " << md_value(m.at("power_mean_W"), 1) << " W";
        if (b == "terrain") md << ", slip " << md_value(m.at("stance_slip_rms_mps")) << " m/s";
        if (b == "faults") {
          for (const auto& [why, n] : cell.at("failures").items()) {
            md << "; " << why << " ×" << n.get<int>();
          }
        }
        md << " | ";
      }
      md << "\n";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace stride::evaluate
