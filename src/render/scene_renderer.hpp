// One MuJoCo scene of the robot on its track, drawn into the current OpenGL context: a camera
// that follows the boom along x, the whole terrain track (not only the pieces the physics holds
// near the robot), the external force on the pelvis as an arrow labelled in newtons, and a
// corner overlay. Used by the offscreen video recorder and the live viewer alike.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "core/interfaces.hpp"
#include "render/render_params.hpp"
#include "sim/terrain.hpp"

namespace stride::render {

/// What the corner text shows.
struct OverlayInfo {
  double time_s = 0.0;
  WalkState state = WalkState::kHold;
  Side stance = Side::kRight;
  double velocity_desired_mps = 0.0;
  double velocity_actual_mps = 0.0;  ///< filtered boom speed
  double last_step_length_m = 0.0;
  std::array<double, 2> push_N{};  ///< external force on the pelvis (x, z)
  const char* mode = nullptr;      ///< viewer state ("real time", "paused", ...); null: hidden
};

/// First-order low-pass for the shown speed (the boom speed ripples within each step).
class SpeedFilter {
 public:
  explicit SpeedFilter(double time_constant_s) : tau_s_(time_constant_s) {}
  double update(double v_mps, double dt_s);
  void reset() { started_ = false; }

 private:
  double tau_s_;
  double value_ = 0.0;
  bool started_ = false;
};

enum class RenderTarget { kOffscreen, kWindow };

class SceneRenderer {
 public:
  /// Needs a current OpenGL context. Uploads the model's textures; the offscreen framebuffer is
  /// offscreen_width_px x offscreen_height_px. `track` (optional, must outlive this) is drawn in
  /// full in place of the physics' pooled terrain geoms.
  SceneRenderer(const mjModel* model, const RenderParams& params, RenderTarget target,
                int offscreen_width_px, int offscreen_height_px,
                const sim::TerrainTrack* track = nullptr, int font_scale = mjFONTSCALE_100);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Builds the scene of (model, data): camera on the boom's x, terrain, force arrow (force_N on
  /// the pelvis, x and z). Only reads the simulation state.
  void update(const mjModel* model, const mjData* data, const std::array<double, 2>& force_N);
  /// Draws the last scene into `viewport` of the target framebuffer, with the overlay if given.
  void render(const mjrRect& viewport, const OverlayInfo* overlay = nullptr,
              const char* help_text = nullptr);
  /// The offscreen framebuffer's pixels as RGB rows top to bottom (video order); `rgb` holds
  /// 3 x width x height bytes.
  void read_rgb(std::span<unsigned char> rgb);
  /// Pixel (x right, y down) of a world point in the last rendered viewport; empty if the point
  /// is behind the camera.
  std::optional<std::array<double, 2>> project(const std::array<double, 3>& world_m) const;

  /// false: the robot's own geoms and sites are left out (tests compare against this).
  void set_robot_visible(bool visible) { robot_visible_ = visible; }
  mjvCamera& camera() { return camera_; }
  mjvScene& scene() { return scene_; }
  int offscreen_width_px() const { return offscreen_w_; }
  int offscreen_height_px() const { return offscreen_h_; }

 private:
  void add_terrain(const mjModel* model, double x_center_m);
  void add_force_arrow(const mjData* data, const std::array<double, 2>& force_N);
  mjvGeom* new_geom();

  RenderParams params_;
  RenderTarget target_;
  const sim::TerrainTrack* track_;
  int offscreen_w_, offscreen_h_;
  int pelvis_body_ = -1;
  double terrain_half_y_m_ = 0.0;
  double arrow_offset_y_m_ = 0.0;  // arrow drawn in front of the pelvis (towards the camera)
  std::vector<unsigned char> robot_geom_;    // per model geom: belongs to the robot
  std::vector<unsigned char> robot_site_;    // per model site
  std::vector<unsigned char> terrain_geom_;  // per model geom: a physics terrain pool slot
  std::array<float, 4> box_rgba_{}, grain_rgba_{};
  bool robot_visible_ = true;
  double aspect_ = 4.0 / 3.0;  // of the last viewport
  mjvCamera camera_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  std::vector<unsigned char> flip_;  // bottom-up rows as OpenGL returns them
};

/// Fills the overlay's two columns (labels, values) with fixed buffers (no allocation).
void format_overlay(const OverlayInfo& info, std::span<char> labels, std::span<char> values);

}  // namespace stride::render
