#include "app/video_command.hpp"

#include <cstdio>
#include <memory>

#include "config/config.hpp"
#include "render/video_recorder.hpp"

namespace stride::app {
namespace fs = std::filesystem;

render::PictureSettings load_pictures(const PictureOptions& o) {
  fs::path file = o.render_config;
  if (file.empty()) {
    file = config::find_config_file("render/default.yaml");
  }
  auto sets = o.sets;
  if (!o.size.empty()) {
    const auto [w, h] = render::parse_frame_size(o.size, "--video-size");
    sets.push_back({"render.width_px", std::to_string(w)});
    sets.push_back({"render.height_px", std::to_string(h)});
  }
  if (!o.fps.empty()) sets.push_back({"render.fps", o.fps});
  return render::load_picture_settings(file, sets);
}

runtime::RunOutput run_with_video(const runtime::Scenario& scenario, const fs::path& out_dir,
                                  const render::RenderParams& params, const fs::path& video) {
  if (video.has_parent_path()) fs::create_directories(video.parent_path());
  std::unique_ptr<render::VideoRecorder> recorder;
  const runtime::RunOutput out =
      runtime::run_simulation(scenario, out_dir, [&](sim::MujocoBackend& backend) {
        recorder = std::make_unique<render::VideoRecorder>(backend, params, video,
                                                           1.0 / scenario.controller.rate_hz);
        return recorder.get();
      });
  recorder->finish();
  const render::RecorderStats& s = recorder->stats();
  std::printf("video: %ld frames %dx%d at %g fps -> %s (render %.0f fps, encode %.0f fps)\n",
              s.frames, params.width_px, params.height_px, params.fps, video.c_str(),
              s.render_s > 0.0 ? s.frames / s.render_s : 0.0,
              s.encode_s > 0.0 ? s.frames / s.encode_s : 0.0);
  return out;
}

}  // namespace stride::app
