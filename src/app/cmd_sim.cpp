#include <charconv>
#include <cstdio>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/video_command.hpp"
#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;

int cmd_sim(const std::vector<std::string>& args) {
  std::string scenario_arg, out_dir;
  std::vector<runtime::Override> sets;
  bool log = true;
  PictureOptions pictures;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&](const char* opt) -> std::string {
        if (i + 1 >= args.size()) throw config::ConfigError(std::string(opt) + ": needs a value");
        return args[++i];
      };
      if (a == "--duration") {
        sets.push_back({"scenario.duration_s", value("--duration"), "--duration"});
      } else if (a == "--seed") {
        sets.push_back({"scenario.seed", value("--seed"), "--seed"});
      } else if (a == "--out") {
        out_dir = value("--out");
      } else if (a == "--no-log") {
        log = false;
      } else if (a == "--set") {
        const std::string kv = value("--set");
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0) {
          throw config::ConfigError("--set " + kv + ": expected key=value");
        }
        if (render::is_picture_key(kv.substr(0, eq))) {
          pictures.sets.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
        } else {
          sets.push_back({kv.substr(0, eq), kv.substr(eq + 1), "--set"});
        }
      } else if (parse_picture_option(args, i, pictures)) {
      } else if (a.starts_with("--")) {
        throw config::ConfigError(a + ": unknown option (see: stride help)");
      } else if (scenario_arg.empty()) {
        scenario_arg = a;
      } else {
        throw config::ConfigError(a + ": unexpected argument (one scenario per run)");
      }
    }
    if (scenario_arg.empty()) {
      throw config::ConfigError("missing <scenario.yaml|name> (see: stride help)");
    }
    if (pictures.video.empty() && (!pictures.size.empty() || !pictures.fps.empty() ||
                                   !pictures.sets.empty() || !pictures.render_config.empty())) {
      throw config::ConfigError(
          "--video-size, --fps, --render-config and --set render.* need "
          "--video FILE");
    }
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
    std::printf(
        "%s: %s after %.1f s, %d steps, v = %.3f m/s (desired %.3f, error %.3f), step %.3f m, "
        "RTF %.1fx%s%s\n",
        scenario.name.c_str(), s.fell ? "FELL" : "walked", s.duration_s, s.steps,
        s.mean_velocity_mps, s.velocity_desired_mps, s.velocity_error_mps, s.step_length_mean_m,
        s.real_time_factor, log ? " -> " : "", log ? out_dir.c_str() : "");
    return s.fell ? 1 : 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride sim: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
