// A sink that films a simulated run: every 1/fps of simulated time it renders the
// MuJoCo state offscreen (EGL, no display) and hands the frame to ffmpeg.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "core/interfaces.hpp"
#include "render/gl_context.hpp"
#include "render/render_params.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_encoder.hpp"
#include "sim/mujoco_backend.hpp"

namespace stride::render {

/// Where the time of a recording went (for the render speed report).
struct RecorderStats {
  long frames = 0;
  double render_s = 0.0;  ///< scene update + render + read back
  double encode_s = 0.0;  ///< writing frames into ffmpeg's pipe (includes waiting for it)
};

class VideoRecorder final : public CycleSink {
 public:
  /// Starts ffmpeg and the offscreen renderer for `backend`'s model, which must outlive the
  /// recording (finish() may come later). Throws std::runtime_error (no ffmpeg, no EGL).
  VideoRecorder(const sim::MujocoBackend& backend, const RenderParams& params,
                const std::filesystem::path& out, double control_period_s);
  ~VideoRecorder() override;

  void write(const CycleRecord& record) override;
  /// Ends the video and waits for ffmpeg; throws std::runtime_error if encoding failed.
  void finish();
  const RecorderStats& stats() const { return stats_; }

 private:
  const sim::MujocoBackend& backend_;
  RenderParams params_;
  double period_s_;
  long cycle_ = 0;
  long next_frame_cycle_ = 0;
  SpeedFilter speed_;
  HeadlessGlContext gl_;  // before the renderer: it needs the current context
  SceneRenderer renderer_;
  FfmpegEncoder encoder_;
  std::vector<unsigned char> rgb_;
  RecorderStats stats_;
};

}  // namespace stride::render
