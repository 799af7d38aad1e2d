#include "render/viewer.hpp"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace stride::render {
namespace {

// A signal handler can only reach static storage: SIGTERM/SIGINT set this, the viewer polls it.
volatile std::sig_atomic_t g_stop_signal = 0;
void on_viewer_stop_signal(int sig) { g_stop_signal = sig; }

constexpr const char* kHelp =
    "Space pause   Right step   S slow motion   R/Backspace reset   Up/Down speed\n"
    "J/L push x   I/K push z (held)   left drag orbit   right drag/scroll zoom   Esc quit";

ViewerWindow* self(GLFWwindow* w) {
  return static_cast<ViewerWindow*>(glfwGetWindowUserPointer(w));
}

std::string glfw_error() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text != nullptr ? text : "unknown GLFW error";
}

}  // namespace

ViewerWindow::ViewerWindow(const PictureSettings& settings, const ViewerOptions& options)
    : settings_(settings), options_(options), speed_(settings.render.speed_filter_s) {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw NoDisplayError(
        "no display (DISPLAY is not set): the viewer needs X11; run it under xvfb-run, or "
        "record a video with stride sim --video");
  }
  if (glfwInit() != GLFW_TRUE) {
    throw NoDisplayError("no display: cannot open DISPLAY=" + std::string(display) + " (" +
                         glfw_error() + ")");
  }
  glfwWindowHint(GLFW_SAMPLES, settings.render.multisamples);
  window_ = glfwCreateWindow(settings.viewer.width_px, settings.viewer.height_px,
                             options.title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    const std::string why = glfw_error();
    glfwTerminate();
    throw NoDisplayError("no display: cannot open a window on DISPLAY=" + std::string(display) +
                         " (" + why + ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // the loop paces itself; vsync would stall the physics
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    self(w)->on_key(key, action, mods);
  });
  glfwSetCursorPosCallback(window_,
                           [](GLFWwindow* w, double x, double y) { self(w)->on_mouse_move(x, y); });
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { self(w)->on_scroll(dy); });
  glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { self(w)->mark_dirty(); });
  glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->mark_dirty(); });
  g_stop_signal = 0;
  std::signal(SIGTERM, on_viewer_stop_signal);
  std::signal(SIGINT, on_viewer_stop_signal);
  opened_ = Clock::now();
}

ViewerWindow::~ViewerWindow() {
  renderer_.reset();  // needs the window's context
  glfwDestroyWindow(window_);
  glfwTerminate();
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
}

void ViewerWindow::attach(sim::MujocoBackend& backend, Controller& controller,
                          double control_period_s) {
  glfwMakeContextCurrent(window_);
  backend_ = &backend;
  controller_ = &controller;
  period_s_ = control_period_s;
  // Keep the camera the user has orbited to across resets.
  const bool had_renderer = renderer_ != nullptr;
  mjvCamera camera{};
  if (had_renderer) camera = renderer_->camera();
  renderer_.reset();
  renderer_ = std::make_unique<SceneRenderer>(
      backend.model(), settings_.render, RenderTarget::kWindow, settings_.viewer.width_px,
      settings_.viewer.height_px, &backend.terrain_track(), settings_.viewer.font_scale_percent);
  if (had_renderer) renderer_->camera() = camera;
  velocity_desired_mps_ = controller.velocity_desired_mps();
  manual_push_N_ = {0.0, 0.0};
  speed_.reset();
  step_cycles_left_ = 0;
  reset_requested_ = false;
  request_ = ViewerRequest::kNone;
  request_reason_ = {};
  info_ = OverlayInfo{};
  sim_time_s_ = 0.0;
  info_.velocity_desired_mps = velocity_desired_mps_;
  reanchor(0.0);
  next_draw_ = Clock::now();
  rate_wall_ = next_draw_;
  rate_sim_s_ = 0.0;
  achieved_rate_ = 1.0;
}

void ViewerWindow::detach() {
  renderer_.reset();
  backend_ = nullptr;
  controller_ = nullptr;
}

void ViewerWindow::reanchor(double sim_time_s) {
  anchor_wall_ = Clock::now();
  anchor_sim_s_ = sim_time_s;
}

void ViewerWindow::on_key(int key, int action, int) {
  dirty_ = true;
  if (action == GLFW_RELEASE) return;
  const bool press = action == GLFW_PRESS;
  switch (key) {
    case GLFW_KEY_SPACE:
      if (press) {
        paused_ = !paused_;
        step_cycles_left_ = 0;
        reanchor(sim_time_s_);
        rate_wall_ = Clock::now();
        rate_sim_s_ = sim_time_s_;
      }
      break;
    case GLFW_KEY_RIGHT:  // repeats while held
      if (paused_) {
        step_cycles_left_ = std::max<long>(1, std::lround(settings_.viewer.step_s / period_s_));
      }
      break;
    case GLFW_KEY_S:
      if (press) {
        slow_ = !slow_;
        reanchor(sim_time_s_);
      }
      break;
    case GLFW_KEY_R:
    case GLFW_KEY_BACKSPACE:
      if (press) reset_requested_ = true;
      break;
    case GLFW_KEY_UP:
      velocity_desired_mps_ += settings_.viewer.speed_step_mps;
      break;
    case GLFW_KEY_DOWN:
      velocity_desired_mps_ -= settings_.viewer.speed_step_mps;
      break;
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q:
      if (press) quit_requested_ = true;
      break;
    default:
      break;
  }
}

void ViewerWindow::on_mouse_move(double x, double y) {
  const double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (renderer_ == nullptr || backend_ == nullptr) return;
  int action = -1;
  if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
    action = mjMOUSE_ROTATE_V;
  } else if (glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
    action = mjMOUSE_ZOOM;
  }
  if (action < 0) return;
  dirty_ = true;
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (height <= 0) return;
  // Only orbit and zoom: the renderer puts the look-at point back on the robot every frame.
  mjv_moveCamera(backend_->model(), action, dx / height, dy / height, &renderer_->scene(),
                 &renderer_->camera());
}

void ViewerWindow::on_scroll(double dy) {
  dirty_ = true;
  if (renderer_ == nullptr || backend_ == nullptr) return;
  mjv_moveCamera(backend_->model(), mjMOUSE_ZOOM, 0.0, -settings_.viewer.scroll_zoom * dy,
                 &renderer_->scene(), &renderer_->camera());
}

void ViewerWindow::apply_inputs() {
  const auto held = [&](int key) { return glfwGetKey(window_, key) == GLFW_PRESS ? 1.0 : 0.0; };
  const double f = settings_.viewer.push_force_N;
  const std::array<double, 2> push = {f * (held(GLFW_KEY_L) - held(GLFW_KEY_J)),
                                      f * (held(GLFW_KEY_I) - held(GLFW_KEY_K))};
  if (push != manual_push_N_) dirty_ = true;
  manual_push_N_ = push;
  // The rig has no manual override: pushes go on the pelvis at the pitch axis, where the boom
  // applies the propellers' thrust too.
  backend_->set_pelvis_force(manual_push_N_[0], manual_push_N_[1]);
  if (controller_->velocity_desired_mps() != velocity_desired_mps_) {
    controller_->set_velocity_desired(velocity_desired_mps_);
  }
}

void ViewerWindow::poll() {
  glfwPollEvents();
  const bool timed_out =
      options_.exit_after_s >= 0.0 &&
      std::chrono::duration<double>(Clock::now() - opened_).count() >= options_.exit_after_s;
  if (g_stop_signal != 0 || glfwWindowShouldClose(window_) || quit_requested_ || timed_out) {
    request_ = ViewerRequest::kQuit;
    request_reason_ = g_stop_signal != 0               ? "Ctrl-C or SIGTERM"
                      : glfwWindowShouldClose(window_) ? "the window was closed"
                      : quit_requested_                ? "Esc or Q"
                                                       : "--exit-after reached";
    return;
  }
  if (reset_requested_) {
    reset_requested_ = false;
    request_ = ViewerRequest::kReset;
    request_reason_ = "reset with R or Backspace";
    return;
  }
  if (backend_ != nullptr) apply_inputs();
}

void ViewerWindow::draw(const char* mode) {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  if (renderer_ != nullptr && backend_ != nullptr && width > 0 && height > 0) {
    const Diagnostics* diag = backend_->diagnostics();
    std::array<double, 2> force = manual_push_N_;
    if (diag != nullptr) {
      force[0] += diag->push_force_N[0];
      force[1] += diag->push_force_N[1];
    }
    info_.push_N = force;
    info_.mode = mode;
    renderer_->update(backend_->model(), backend_->data(), force);
    renderer_->render({0, 0, width, height}, settings_.render.overlay ? &info_ : nullptr, kHelp);
  }
  glfwSwapBuffers(window_);
}

void ViewerWindow::write(const CycleRecord& record) {
  const Observation& obs = record.obs;
  const ControllerState& st = record.state;
  const Diagnostics* diag = record.diagnostics();
  sim_time_s_ = obs.time_s;
  info_.time_s = obs.time_s;
  info_.state = st.walk_state;
  info_.stance = st.stance;
  info_.velocity_desired_mps = st.velocity_desired_mps;
  info_.velocity_actual_mps =
      speed_.update(diag != nullptr ? diag->base_xd_mps : obs.boom_forward_speed_mps, period_s_);
  info_.last_step_length_m = st.last_step_length_m;
  if (step_cycles_left_ > 0) --step_cycles_left_;
}

void ViewerWindow::start() noexcept { reanchor(0.0); }

void ViewerWindow::wait(double due_s) noexcept {
  const double frame_s = 1.0 / settings_.viewer.frame_hz;
  // Paused: hold this cycle (drawing, answering keys) until unpaused or a step is asked for.
  // Nothing moves then, so it redraws only after input (orbit, keys, window exposed).
  dirty_ = true;
  while (paused_ && step_cycles_left_ == 0 && request_ == ViewerRequest::kNone) {
    if (dirty_) {
      dirty_ = false;
      draw("paused");
    }
    glfwWaitEventsTimeout(frame_s);
    poll();
    next_draw_ = Clock::now();
  }
  if (request_ != ViewerRequest::kNone) return;
  if (paused_) {
    draw_now("stepping");
    return;
  }
  const double rate = slow_ ? settings_.viewer.slow_motion_factor : 1.0;
  const auto target =
      anchor_wall_ + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>((due_s - anchor_sim_s_) / rate));
  const auto now = Clock::now();
  const double lag_s = std::chrono::duration<double>(now - target).count();
  if (now >= next_draw_) {
    // Behind the clock by more than a frame: run cycles undrawn to catch up, unless this
    // machine cannot keep up at all (then show it slower than real time).
    if (lag_s > settings_.viewer.max_lag_s) {
      draw_now(mode_text(rate));
      reanchor(due_s);
      return;
    }
    if (lag_s <= frame_s) draw_now(mode_text(rate));
  }
  if (target > Clock::now()) std::this_thread::sleep_until(target);
}

void ViewerWindow::draw_now(const char* mode) {
  const auto now = Clock::now();
  if (now < next_draw_) return;
  draw(mode);
  poll();
  next_draw_ = now + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(1.0 / settings_.viewer.frame_hz));
}

const char* ViewerWindow::mode_text(double rate) {
  // The achieved speed over about a second of wall time.
  const auto now = Clock::now();
  const double wall_s = std::chrono::duration<double>(now - rate_wall_).count();
  if (wall_s >= 1.0) {
    achieved_rate_ = (sim_time_s_ - rate_sim_s_) / wall_s;
    rate_wall_ = now;
    rate_sim_s_ = sim_time_s_;
  }
  std::snprintf(mode_, sizeof mode_, "%s (%.2fx)", rate < 1.0 ? "slow motion" : "real time",
                achieved_rate_);
  return mode_;
}

ViewerRequest ViewerWindow::idle() {
  const double frame_s = 1.0 / settings_.viewer.frame_hz;
  dirty_ = true;
  while (request_ == ViewerRequest::kNone) {
    if (dirty_) {
      dirty_ = false;
      draw(info_.state == WalkState::kFallen ? "fell: R to start over" : "ended: R to start over");
    }
    glfwWaitEventsTimeout(frame_s);
    poll();
  }
  const ViewerRequest r = request_;
  request_ = ViewerRequest::kNone;
  request_reason_ = {};
  return r;
}

}  // namespace stride::render
