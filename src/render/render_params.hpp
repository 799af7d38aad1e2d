// Settings of the pictures of a run (config/render/default.yaml): the offscreen video and the
// live viewer. They never change the simulation, so they live outside the scenario tree.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "config/config.hpp"

namespace stride::render {

struct CameraParams {
  double distance_m = 1.2;
  double elevation_rad = -0.15;
  double azimuth_rad = 1.5708;
  double lookat_height_m = 0.25;
  double lookat_ahead_m = 0.0;
};

struct ForceArrowParams {
  double scale_m_per_N = 0.05;
  double width_m = 0.012;
  double min_force_N = 0.05;
};

struct VideoParams {
  std::string codec = "libx264";  ///< "libx264" or "mpeg4"
  int crf = 23;
  int mpeg4_quality = 4;
};

struct RenderParams {
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  CameraParams camera;
  bool shadows = false;
  bool reflections = false;
  int multisamples = 4;
  bool overlay = true;
  double speed_filter_s = 0.3;
  ForceArrowParams force_arrow;
  VideoParams video;
};

struct ViewerParams {
  int width_px = 960;
  int height_px = 720;
  int font_scale_percent = 150;
  double frame_hz = 60.0;
  double max_lag_s = 0.25;
  double push_force_N = 3.0;
  double speed_step_mps = 0.05;
  double slow_motion_factor = 0.25;
  double step_s = 0.01;
  double scroll_zoom = 0.05;
};

struct PictureSettings {
  RenderParams render;
  ViewerParams viewer;
};

/// Reads `render` and `viewer` of a resolved tree; rejects unknown keys and odd frame sizes.
PictureSettings parse_picture_settings(const config::Config& cfg);

/// Loads the render file and applies ("render.x.y" | "viewer.x", value) overrides. Throws
/// config::ConfigError naming file, key and allowed range.
PictureSettings load_picture_settings(const std::filesystem::path& path,
                                      const std::vector<std::pair<std::string, std::string>>& sets);

/// True for a --set key that belongs to the render file rather than the scenario.
bool is_picture_key(const std::string& dotted_key);

/// Parses "640x480" (even sizes between 16 and 4096); throws config::ConfigError naming `option`.
std::pair<int, int> parse_frame_size(const std::string& text, const std::string& option);

}  // namespace stride::render
