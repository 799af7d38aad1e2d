// The pictures of a simulated run, shared by `stride sim --video`, `stride render` and
// `stride view`: the render settings (the render file and its command-line overrides,
// PictureOptions, parsed in app/args.cpp) and a run filmed offscreen.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/args.hpp"
#include "render/render_params.hpp"
#include "runtime/run_folder.hpp"
#include "runtime/scenario.hpp"

namespace stride::app {

/// The render file (validated) with --set, --video-size and --fps applied.
render::PictureSettings load_pictures(const PictureOptions& options);

/// Runs the scenario with a video recorder, prints one line about the video (frames, size,
/// render speed) and returns the run's output. Throws std::runtime_error (no ffmpeg, no EGL,
/// encoding failed).
runtime::RunOutput run_with_video(const runtime::Scenario& scenario,
                                  const std::filesystem::path& out_dir,
                                  const render::RenderParams& params,
                                  const std::filesystem::path& video);

}  // namespace stride::app
