#include "render/video_recorder.hpp"

#include <chrono>
#include <cmath>

namespace stride::render {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

VideoRecorder::VideoRecorder(const sim::MujocoBackend& backend, const RenderParams& params,
                             const std::filesystem::path& out, double control_period_s)
    : backend_(backend),
      params_(params),
      period_s_(control_period_s),
      speed_(params.speed_filter_s),
      renderer_(backend.model(), params, RenderTarget::kOffscreen, params.width_px,
                params.height_px, &backend.terrain_track()),
      encoder_(EncoderOptions{out, params.width_px, params.height_px, params.fps, params.video}),
      rgb_(3 * static_cast<std::size_t>(params.width_px) * params.height_px) {}

VideoRecorder::~VideoRecorder() = default;

void VideoRecorder::write(const CycleRecord& record) {
  const Observation& obs = record.obs;
  const ControllerState& st = record.state;
  const Diagnostics* diag = record.diagnostics();
  const double v = diag != nullptr ? diag->base_xd_mps : obs.boom_forward_speed_mps;
  const double v_shown = speed_.update(v, period_s_);
  const long cycle = cycle_++;
  if (cycle < next_frame_cycle_) return;
  // Frame k shows the first cycle at or after k / fps (counted in cycles: the physics clock
  // drifts in its last digits).
  ++stats_.frames;
  next_frame_cycle_ = static_cast<long>(
      std::ceil(static_cast<double>(stats_.frames) / (params_.fps * period_s_) - 1e-6));

  const auto t0 = std::chrono::steady_clock::now();
  gl_.make_current();
  std::array<double, 2> force{};
  if (diag != nullptr) force = diag->push_force_N;
  renderer_.update(backend_.model(), backend_.data(), force);
  OverlayInfo info;
  info.time_s = obs.time_s;
  info.state = st.walk_state;
  info.stance = st.stance;
  info.velocity_desired_mps = st.velocity_desired_mps;
  info.velocity_actual_mps = v_shown;
  info.last_step_length_m = st.last_step_length_m;
  info.push_N = force;
  renderer_.render({0, 0, params_.width_px, params_.height_px}, params_.overlay ? &info : nullptr);
  renderer_.read_rgb(rgb_);
  const auto t1 = std::chrono::steady_clock::now();
  stats_.render_s += std::chrono::duration<double>(t1 - t0).count();
  encoder_.write_frame(rgb_);
  stats_.encode_s += seconds_since(t1);
}

void VideoRecorder::finish() { encoder_.finish(); }

}  // namespace stride::render
