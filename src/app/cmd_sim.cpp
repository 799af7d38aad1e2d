#include <charconv>
#include <cmath>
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
    // A run without a step has no step length to print.
    const std::string step = std::isfinite(s.step_length_mean_m)
                                 ? ", step " + runtime::fixed3(s.step_length_mean_m) + " m"
                                 : std::string();
    std::printf("%s%s, RTF %.1fx%s%s\n", runtime::result_line(scenario.name, s).c_str(),
                step.c_str(), s.real_time_factor, log ? " -> " : "", log ? out_dir.c_str() : "");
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
