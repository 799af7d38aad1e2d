#include <charconv>
#include <cstdio>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/pictures.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;

int cmd_sim(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  SimArgs parsed = parse_sim_args(args);
  const std::string& scenario_arg = parsed.scenario;
  std::string& out_dir = parsed.out_dir;
  const std::vector<runtime::Override>& sets = parsed.sets;
  const bool log = parsed.log;
  const PictureOptions& pictures = parsed.pictures;
  try {
    render::PictureSettings pics;
    if (!pictures.video.empty()) pics = load_pictures(pictures);  // bad keys fail before the run
    const runtime::Scenario scenario =
        runtime::load_scenario(runtime::resolve_scenario(scenario_arg), sets);
    if (out_dir.empty()) out_dir = (fs::path("runs") / scenario.name).string();
    const fs::path run_dir = log ? fs::path(out_dir) : fs::path();
    const runtime::RunOutput out =
        pictures.video.empty() ? builtin::run_simulation(scenario, run_dir)
                               : run_with_video(scenario, run_dir, pics.render, pictures.video);
    const auto& s = out.summary;
    const std::string_view outcome = runtime::headline(s.outcome);
    std::printf(
        "%s: %.*s after %.1f s%s, %d steps, v = %.3f m/s (desired %.3f, error %.3f), step %.3f "
        "m, RTF %.1fx%s%s\n",
        scenario.name.c_str(), static_cast<int>(outcome.size()), outcome.data(), s.duration_s,
        runtime::outcome_note(s).c_str(), s.steps, s.mean_velocity_mps, s.velocity_desired_mps,
        s.velocity_error_mps, s.step_length_mean_m, s.real_time_factor, log ? " -> " : "",
        log ? out_dir.c_str() : "");
    return s.outcome == runtime::Outcome::kWalked ? 0 : 1;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride sim: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
