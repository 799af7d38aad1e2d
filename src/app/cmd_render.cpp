// `stride render <run-dir>`: films a finished run. Runs are deterministic per seed, so the run
// is simulated again from its config.yaml with a video recorder attached.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/video_command.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;

int cmd_render(const std::vector<std::string>& args) {
  std::string run_dir;
  PictureOptions pictures;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--out") {
        if (i + 1 >= args.size()) throw config::ConfigError("--out: needs a value");
        pictures.video = args[++i];
      } else if (a == "--video") {
        throw config::ConfigError("--video: stride render takes --out FILE");
      } else if (a == "--set") {
        if (i + 1 >= args.size()) throw config::ConfigError("--set: needs a value");
        const std::string kv = args[++i];
        const auto eq = kv.find('=');
        if (eq == std::string::npos || eq == 0 || !render::is_picture_key(kv.substr(0, eq))) {
          throw config::ConfigError("--set " + kv +
                                    ": expected render.<key>=value or viewer.<key>=value (the "
                                    "run itself is fixed by its config.yaml)");
        }
        pictures.sets.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
      } else if (parse_picture_option(args, i, pictures)) {
      } else if (a.starts_with("--")) {
        throw config::ConfigError(a + ": unknown option (see: stride help)");
      } else if (run_dir.empty()) {
        run_dir = a;
      } else {
        throw config::ConfigError(a + ": unexpected argument (one run folder)");
      }
    }
    if (run_dir.empty()) throw config::ConfigError("missing <run-dir> (see: stride help)");
    const fs::path config_file = fs::path(run_dir) / "config.yaml";
    if (!fs::exists(config_file)) {
      throw config::ConfigError(config_file.string() +
                                ": no such file (a run folder written by stride sim)");
    }
    if (pictures.video.empty()) pictures.video = (fs::path(run_dir) / "video.mp4").string();
    const render::PictureSettings pics = load_pictures(pictures);
    const runtime::Scenario scenario =
        runtime::scenario_from_config(config::Config::load_file(config_file));
    const runtime::RunOutput out = run_with_video(scenario, "", pics.render, pictures.video);
    std::printf("%s: re-simulated %.1f s (%s, %d steps)\n", scenario.name.c_str(),
                out.summary.duration_s, out.summary.fell ? "FELL" : "walked", out.summary.steps);
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "stride render: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride render: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace stride::app
