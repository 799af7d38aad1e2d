#include "app/pictures.hpp"

#include <cstdio>
#include <memory>

#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "render/video_recorder.hpp"
#include "sim/register_backend.hpp"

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
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, scenario);
  const std::unique_ptr<sim::MujocoBackend> backend =
      sim::make_mujoco_backend(builtin::backend_context(scenario));
  const std::unique_ptr<Controller> controller = builtin::make_controller(registry, scenario);
  if (video.has_parent_path()) fs::create_directories(video.parent_path());
  // Before the run folder is touched: a recorder that cannot start (no ffmpeg, no EGL) leaves it
  // as it was.
  render::VideoRecorder recorder(*backend, params, video, 1.0 / scenario.control_rate_hz);
  std::unique_ptr<runtime::RunFolder> folder;
  if (!out_dir.empty()) folder = std::make_unique<runtime::RunFolder>(out_dir, scenario);
  CycleSink* sinks[] = {&recorder};
  runtime::RunOptions options;
  options.folder = folder.get();
  options.sinks = sinks;
  const runtime::RunOutput out = runtime::run(scenario, *backend, *controller, options);
  recorder.finish();
  if (folder) folder->finish(out.summary);
  const render::RecorderStats& s = recorder.stats();
  std::printf("video: %ld frames %dx%d at %g fps -> %s (render %.0f fps, encode %.0f fps)\n",
              s.frames, params.width_px, params.height_px, params.fps, video.c_str(),
              s.render_s > 0.0 ? s.frames / s.render_s : 0.0,
              s.encode_s > 0.0 ? s.frames / s.encode_s : 0.0);
  return out;
}

}  // namespace stride::app
