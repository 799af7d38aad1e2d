#include "render/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "model/mjcf.hpp"

namespace stride::render {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool starts_with(const char* s, std::string_view prefix) {
  return s != nullptr && std::string_view(s).starts_with(prefix);
}

std::array<float, 4> geom_rgba(const mjModel* m, const char* name) {
  const int g = mj_name2id(m, mjOBJ_GEOM, name);
  if (g < 0) return {0.5f, 0.5f, 0.5f, 1.0f};
  return {m->geom_rgba[4 * g], m->geom_rgba[4 * g + 1], m->geom_rgba[4 * g + 2],
          m->geom_rgba[4 * g + 3]};
}

}  // namespace

double SpeedFilter::update(double v, double dt) {
  if (!started_ || tau_s_ <= 0.0) {
    value_ = v;
    started_ = true;
    return value_;
  }
  value_ += (v - value_) * (dt / (tau_s_ + dt));
  return value_;
}

SceneRenderer::SceneRenderer(const mjModel* m, const RenderParams& params, RenderTarget target,
                             int offscreen_w, int offscreen_h, const sim::TerrainTrack* track,
                             int font_scale)
    : params_(params),
      target_(target),
      track_(track),
      offscreen_w_(offscreen_w),
      offscreen_h_(offscreen_h) {
  pelvis_body_ = mj_name2id(m, mjOBJ_BODY, std::string(model::kMjcfBodyNames[0]).c_str());
  if (pelvis_body_ < 0) throw std::runtime_error("renderer: the model has no pelvis body");
  const int pelvis_geom = mj_name2id(m, mjOBJ_GEOM, std::string(model::kMjcfBodyNames[0]).c_str());
  // In front of the pelvis box as the side camera sees it, so the arrow is not hidden inside.
  arrow_offset_y_m_ = pelvis_geom >= 0 ? -1.2 * m->geom_rbound[pelvis_geom] : 0.0;
  robot_geom_.assign(m->ngeom, 0);
  terrain_geom_.assign(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    robot_geom_[g] = m->body_rootid[m->geom_bodyid[g]] == pelvis_body_;
    terrain_geom_[g] = starts_with(mj_id2name(m, mjOBJ_GEOM, g), "terrain_");
  }
  robot_site_.assign(m->nsite, 0);
  for (int s = 0; s < m->nsite; ++s)
    robot_site_[s] = m->body_rootid[m->site_bodyid[s]] == pelvis_body_;
  box_rgba_ = geom_rgba(m, "terrain_box_0");
  // The pools' geoms span the track's width (their y half size).
  const int box0 = mj_name2id(m, mjOBJ_GEOM, "terrain_box_0");
  terrain_half_y_m_ = box0 >= 0 ? m->geom_size[3 * box0 + 1] : 0.0;
  grain_rgba_ = geom_rgba(m, "terrain_grain_0");

  mjv_defaultCamera(&camera_);
  camera_.type = mjCAMERA_FREE;
  camera_.distance = params_.camera.distance_m;
  camera_.azimuth = params_.camera.azimuth_rad * kRadToDeg;
  camera_.elevation = params_.camera.elevation_rad * kRadToDeg;
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  // Room for the model, the whole visible track and the arrow.
  const int track_pieces =
      track != nullptr ? static_cast<int>(track->boxes().size() + track->grains().size()) : 0;
  mjv_makeScene(m, &scene_, 2 * m->ngeom + m->nsite + track_pieces + 16);
  scene_.flags[mjRND_SHADOW] = params_.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = params_.reflections ? 1 : 0;

  // mjr_makeContext sizes the offscreen framebuffer from the model's visual settings, which
  // this renderer must not change on the simulation's model: a copy carries the size.
  mjModel* sized = mj_copyModel(nullptr, m);
  if (sized == nullptr) throw std::runtime_error("renderer: mj_copyModel failed");
  sized->vis.global.offwidth = offscreen_w;
  sized->vis.global.offheight = offscreen_h;
  sized->vis.quality.offsamples = params_.multisamples;
  mjr_defaultContext(&context_);
  mjr_makeContext(sized, &context_, font_scale);
  mj_deleteModel(sized);
  if (context_.offWidth != offscreen_w || context_.offHeight != offscreen_h) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("renderer: could not make a " + std::to_string(offscreen_w) + "x" +
                             std::to_string(offscreen_h) + " offscreen framebuffer");
  }
  mjr_setBuffer(target == RenderTarget::kOffscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
  aspect_ = static_cast<double>(offscreen_w) / offscreen_h;
  flip_.resize(3 * static_cast<std::size_t>(offscreen_w) * offscreen_h);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

mjvGeom* SceneRenderer::new_geom() {
  if (scene_.ngeom >= scene_.maxgeom) return nullptr;
  return &scene_.geoms[scene_.ngeom++];
}

void SceneRenderer::update(const mjModel* m, const mjData* d, const std::array<double, 2>& force) {
  const double x = d->xpos[3 * pelvis_body_];
  camera_.lookat[0] = x + params_.camera.lookat_ahead_m;
  camera_.lookat[1] = 0.0;
  camera_.lookat[2] = params_.camera.lookat_height_m;
  // mjv_updateScene takes mjData* for its scratch stack only; it changes no simulation state.
  mjv_updateScene(m, const_cast<mjData*>(d), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  int kept = 0;
  for (int i = 0; i < scene_.ngeom; ++i) {
    const mjvGeom& g = scene_.geoms[i];
    bool drop = false;
    if (g.objtype == mjOBJ_GEOM && g.objid >= 0) {
      drop = terrain_geom_[g.objid] || (!robot_visible_ && robot_geom_[g.objid]);
    } else if (g.objtype == mjOBJ_SITE && g.objid >= 0) {
      drop = !robot_visible_ && robot_site_[g.objid];
    }
    if (!drop) scene_.geoms[kept++] = g;
  }
  scene_.ngeom = kept;
  add_terrain(m, camera_.lookat[0]);
  if (robot_visible_) add_force_arrow(d, force);
}

void SceneRenderer::add_terrain(const mjModel* m, double x_center) {
  if (track_ == nullptr || track_->empty()) return;
  // Half the visible width at the far edge of the track (the perspective widens it there).
  const double tan_half_fovy = std::tan(0.5 * m->vis.global.fovy / kRadToDeg);
  const double half_y = terrain_half_y_m_;
  const double half_width = (camera_.distance + 2.0 * half_y) * tan_half_fovy * aspect_;
  const mjtNum across[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};  // capsule axis (local z) along y
  auto visible = [&](const sim::TerrainPiece& p) {
    return std::abs(p.x_m - x_center) <= half_width + p.half_x_m;
  };
  for (const auto& p : track_->boxes()) {
    if (!visible(p)) continue;
    mjvGeom* g = new_geom();
    if (g == nullptr) return;
    const mjtNum size[3] = {p.half_x_m, half_y, p.half_z_m};
    const mjtNum pos[3] = {p.x_m, 0.0, p.z_m};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, box_rgba_.data());
    g->category = mjCAT_STATIC;
  }
  for (const auto& p : track_->grains()) {
    if (!visible(p)) continue;
    mjvGeom* g = new_geom();
    if (g == nullptr) return;
    const mjtNum size[3] = {p.half_x_m, half_y, 0.0};
    const mjtNum pos[3] = {p.x_m, 0.0, p.z_m};
    mjv_initGeom(g, mjGEOM_CAPSULE, size, pos, across, grain_rgba_.data());
    g->category = mjCAT_STATIC;
  }
}

void SceneRenderer::add_force_arrow(const mjData* d, const std::array<double, 2>& f) {
  const double magnitude = std::hypot(f[0], f[1]);
  if (magnitude < params_.force_arrow.min_force_N || magnitude <= 0.0) return;
  mjvGeom* g = new_geom();
  if (g == nullptr) return;
  const double* p = d->xpos + 3 * pelvis_body_;  // the pitch axis, where the boom applies it
  const double s = params_.force_arrow.scale_m_per_N;
  const float rgba[4] = {1.0f, 0.2f, 0.6f, 1.0f};
  mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
  mjv_makeConnector(g, mjGEOM_ARROW, params_.force_arrow.width_m, p[0], arrow_offset_y_m_, p[2],
                    p[0] + s * f[0], arrow_offset_y_m_, p[2] + s * f[1]);
  std::snprintf(g->label, sizeof g->label, "%.1f N", magnitude);
}

void SceneRenderer::render(const mjrRect& viewport, const OverlayInfo* overlay,
                           const char* help_text) {
  if (viewport.height > 0) aspect_ = static_cast<double>(viewport.width) / viewport.height;
  mjr_setBuffer(target_ == RenderTarget::kOffscreen ? mjFB_OFFSCREEN : mjFB_WINDOW, &context_);
  mjr_render(viewport, &scene_, &context_);
  if (overlay != nullptr) {
    char labels[256], values[256];
    format_overlay(*overlay, labels, values);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels, values, &context_);
  }
  if (help_text != nullptr) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, help_text, nullptr, &context_);
  }
}

void SceneRenderer::read_rgb(std::span<unsigned char> rgb) {
  const std::size_t row = 3 * static_cast<std::size_t>(offscreen_w_);
  if (rgb.size() < row * offscreen_h_) throw std::invalid_argument("read_rgb: buffer too small");
  const mjrRect full = {0, 0, offscreen_w_, offscreen_h_};
  mjr_readPixels(flip_.data(), nullptr, full, &context_);
  for (int y = 0; y < offscreen_h_; ++y) {
    std::memcpy(rgb.data() + row * y, flip_.data() + row * (offscreen_h_ - 1 - y), row);
  }
}

std::optional<std::array<double, 2>> SceneRenderer::project(const std::array<double, 3>& w) const {
  const mjvGLCamera c = mjv_averageCamera(&scene_.camera[0], &scene_.camera[1]);
  const double f[3] = {c.forward[0], c.forward[1], c.forward[2]};
  const double u[3] = {c.up[0], c.up[1], c.up[2]};
  const double r[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2],
                       f[0] * u[1] - f[1] * u[0]};
  const double dv[3] = {w[0] - c.pos[0], w[1] - c.pos[1], w[2] - c.pos[2]};
  const double xc = dv[0] * r[0] + dv[1] * r[1] + dv[2] * r[2];
  const double yc = dv[0] * u[0] + dv[1] * u[1] + dv[2] * u[2];
  const double zc = dv[0] * f[0] + dv[1] * f[1] + dv[2] * f[2];
  if (zc <= c.frustum_near) return std::nullopt;
  // The frustum mjr_render sets up: glFrustum(center -+ half width, bottom, top, near, far).
  const double half_h = 0.5 * (c.frustum_top - c.frustum_bottom);
  const double half_w = half_h * aspect_;
  const double mid_y = 0.5 * (c.frustum_top + c.frustum_bottom);
  const double ndc_x = (c.frustum_near * xc / zc - c.frustum_center) / half_w;
  const double ndc_y = (c.frustum_near * yc / zc - mid_y) / half_h;
  // The last viewport is the whole offscreen buffer for videos; the viewer projects nothing.
  return std::array<double, 2>{0.5 * (ndc_x + 1.0) * offscreen_w_,
                               0.5 * (1.0 - ndc_y) * offscreen_h_};
}

void format_overlay(const OverlayInfo& i, std::span<char> labels, std::span<char> values) {
  std::snprintf(labels.data(), labels.size(), "%s",
                i.mode != nullptr
                    ? "time\nstate\nstance\nv desired\nv actual\nlast step\npush x / z\nmode"
                    : "time\nstate\nstance\nv desired\nv actual\nlast step\npush x / z");
  const std::string_view st = name(i.state);
  const std::string_view side = name(i.stance);
  const int n =
      std::snprintf(values.data(), values.size(),
                    "%.3f s\n%.*s\n%.*s\n%.3f m/s\n%.3f m/s\n%.3f m\n%+.1f / %+.1f N", i.time_s,
                    static_cast<int>(st.size()), st.data(), static_cast<int>(side.size()),
                    side.data(), i.velocity_desired_mps, i.velocity_actual_mps,
                    i.last_step_length_m, i.push_N[0], i.push_N[1]);
  if (i.mode != nullptr && n > 0 && static_cast<std::size_t>(n) < values.size()) {
    std::snprintf(values.data() + n, values.size() - n, "\n%s", i.mode);
  }
}

}  // namespace stride::render
