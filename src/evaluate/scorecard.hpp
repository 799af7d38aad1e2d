// Scoring an evaluation (`stride evaluate`, docs/benchmark.md): each trial's summary.json judged
// by its condition's success rule, cells as success rates with Wilson 95 % intervals, headline
// numbers per controller, written as scorecard.json and scorecard.md.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evaluate/benchmark.hpp"

namespace stride::evaluate {

/// Wilson score interval of a binomial proportion (z = 1.96 for 95 %). trials 0: [0, 1].
struct Interval {
  double low = 0.0;
  double high = 1.0;
};
Interval wilson_interval(int successes, int trials, double z = 1.959963984540054);

/// One trial judged.
struct TrialVerdict {
  enum class State : std::uint8_t {
    kMissing,  ///< not run (yet), or its folder belongs to another configuration
    kError,    ///< the child failed without a summary (a crash or a bad input): not a trial
    kJudged,   ///< has a summary and a verdict
  };
  State state = State::kMissing;
  bool success = false;
  std::string outcome;     ///< the summary's outcome ("walked", "fell", "fault", ...)
  std::string why;         ///< for a failure: what rule it broke
  nlohmann::json summary;  ///< the trial's summary.json
};

/// Judges one trial from its summary by the condition's rule (pure: no files).
TrialVerdict judge(const Condition& condition, const nlohmann::json& summary);

/// Reads and judges every trial under `dir` (DIR/cells/<id>).
std::vector<TrialVerdict> read_verdicts(const std::vector<Trial>& trials,
                                        const std::filesystem::path& dir);

/// Context written into the scorecard: what ran it.
struct ScorecardContext {
  std::string command;  ///< the command line
  std::string date;     ///< ISO 8601 (UTC)
};

/// The scorecard as JSON (see docs/benchmark.md for every field).
nlohmann::ordered_json scorecard_json(const Spec& spec, const std::vector<Trial>& trials,
                                      const std::vector<TrialVerdict>& verdicts,
                                      const ScorecardContext& context);

/// The same as a Markdown page: headline table (controllers side by side), then every battery.
std::string scorecard_markdown(const nlohmann::ordered_json& scorecard);

}  // namespace stride::evaluate
