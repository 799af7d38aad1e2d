// `stride render <run-dir>`: films a finished run. Runs are deterministic per seed, so the run
// is simulated again from its config.yaml with a video recorder attached.
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "app/args.hpp"
#include "app/commands.hpp"
#include "app/pictures.hpp"
#include "config/config.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {
namespace fs = std::filesystem;

int cmd_render(const std::vector<std::string>& args) {
  // A bad command line and --help go up to cli::run_stride, which answers both for every command.
  RenderArgs parsed = parse_render_args(args);
  const std::string& run_dir = parsed.run_dir;
  PictureOptions& pictures = parsed.pictures;
  try {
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
    const std::string_view outcome = runtime::headline(out.summary.outcome);
    std::printf("%s: re-simulated %.1f s (%.*s, %d steps)\n", scenario.name.c_str(),
                out.summary.duration_s, static_cast<int>(outcome.size()), outcome.data(),
                out.summary.steps);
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
