#include "render/render_params.hpp"

#include <charconv>

namespace stride::render {
namespace {

constexpr int kMinSize_px = 16;
constexpr int kMaxSize_px = 4096;

int even_size(const config::Section& s, std::string_view key) {
  const int v = s.integer(key, kMinSize_px, kMaxSize_px);
  // libx264/yuv420p halves the chroma planes: an odd size cannot be encoded.
  if (v % 2 != 0) s.fail(key, "must be even (yuv420p video), got " + std::to_string(v));
  return v;
}

}  // namespace

PictureSettings parse_picture_settings(const config::Config& cfg) {
  PictureSettings out;
  const auto r = cfg.section("render");
  RenderParams& p = out.render;
  p.width_px = even_size(r, "width_px");
  p.height_px = even_size(r, "height_px");
  p.fps = r.number("fps", 1.0, 240.0);
  const auto c = r.child("camera");
  p.camera.distance_m = c.number("distance_m", 0.05, 100.0);
  p.camera.elevation_rad = c.number("elevation_rad", -1.57, 1.57);
  p.camera.azimuth_rad = c.number("azimuth_rad", -6.2832, 6.2832);
  p.camera.lookat_height_m = c.number("lookat_height_m", -10.0, 10.0);
  p.camera.lookat_ahead_m = c.number("lookat_ahead_m", -10.0, 10.0);
  p.shadows = r.boolean("shadows");
  p.reflections = r.boolean("reflections");
  p.multisamples = r.integer("multisamples", 0, 16);
  p.overlay = r.boolean("overlay");
  p.speed_filter_s = r.number("speed_filter_s", 0.0, 100.0);
  const auto a = r.child("force_arrow");
  p.force_arrow.scale_m_per_N = a.number("scale_m_per_N", 0.0, 10.0);
  p.force_arrow.width_m = a.number("width_m", 0.0005, 1.0);
  p.force_arrow.min_force_N = a.number("min_force_N", 0.0, 1000.0);
  const auto v = r.child("video");
  p.video.codec = v.choice("codec", {"libx264", "mpeg4"});
  p.video.crf = v.integer("crf", 0, 51);
  p.video.mpeg4_quality = v.integer("mpeg4_quality", 1, 31);

  const auto w = cfg.section("viewer");
  ViewerParams& q = out.viewer;
  q.width_px = w.integer("width_px", 64, kMaxSize_px);
  q.height_px = w.integer("height_px", 64, kMaxSize_px);
  q.font_scale_percent = w.integer("font_scale_percent", 50, 300);
  // MuJoCo has its fonts in these sizes only (mjtFontScale).
  if (q.font_scale_percent % 50 != 0) {
    w.fail("font_scale_percent", "must be one of 50, 100, 150, 200, 250, 300");
  }
  q.frame_hz = w.number("frame_hz", 1.0, 240.0);
  q.max_lag_s = w.number("max_lag_s", 0.01, 10.0);
  q.push_force_N = w.number("push_force_N", 0.0, 50.0);
  q.speed_step_mps = w.number("speed_step_mps", 0.001, 1.0);
  q.slow_motion_factor = w.number("slow_motion_factor", 0.01, 1.0);
  q.step_s = w.number("step_s", 1e-4, 10.0);
  q.scroll_zoom = w.number("scroll_zoom", 0.0, 1.0);
  cfg.check_all_used();
  return out;
}

PictureSettings load_picture_settings(
    const std::filesystem::path& path,
    const std::vector<std::pair<std::string, std::string>>& sets) {
  config::Config cfg = config::Config::load_file(path);
  for (const auto& [key, value] : sets) cfg.set(key, value, "--set");
  return parse_picture_settings(cfg);
}

bool is_picture_key(const std::string& k) {
  return k.starts_with("render.") || k.starts_with("viewer.");
}

std::pair<int, int> parse_frame_size(const std::string& text, const std::string& option) {
  const auto x = text.find('x');
  auto fail = [&]() -> std::pair<int, int> {
    throw config::ConfigError(option + " " + text + ": expected WxH with even sizes in [" +
                              std::to_string(kMinSize_px) + ", " + std::to_string(kMaxSize_px) +
                              "], e.g. 640x480");
  };
  if (x == std::string::npos) return fail();
  int w = 0, h = 0;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  auto r1 = std::from_chars(b, b + x, w);
  auto r2 = std::from_chars(b + x + 1, e, h);
  if (r1.ec != std::errc() || r1.ptr != b + x || r2.ec != std::errc() || r2.ptr != e) return fail();
  if (w < kMinSize_px || h < kMinSize_px || w > kMaxSize_px || h > kMaxSize_px || w % 2 || h % 2)
    return fail();
  return {w, h};
}

}  // namespace stride::render
