// The live viewer (stride view): a GLFW window that plays three parts of the ordinary loop -- a
// sink (each cycle it takes the user's input: desired speed, pushes; it redraws the scene at
// frame_hz), the pacer (real time, slow motion, or held while paused) and a stop source (reset
// and quit are requests the loop polls; the loop then stops the back-end).
#pragma once

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/interfaces.hpp"
#include "render/render_params.hpp"
#include "render/scene_renderer.hpp"
#include "sim/mujoco_backend.hpp"

struct GLFWwindow;

namespace stride::render {

/// There is no display to open a window on (the message says why, in one line).
class NoDisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// What the user asked for when a run ended or was stopped.
enum class ViewerRequest : std::uint8_t {
  kNone,   ///< nothing yet
  kReset,  ///< start the scenario over (R / Backspace)
  kQuit,   ///< window closed, Esc, SIGTERM/SIGINT or --exit-after
};

struct ViewerOptions {
  std::string title = "stride";
  double exit_after_s = -1.0;  ///< quit after this much wall-clock time (< 0: never)
};

class ViewerWindow final : public CycleSink, public Pacer, public StopSource {
 public:
  /// Opens the window. Throws NoDisplayError without a display (no DISPLAY, glfwInit or window
  /// creation failed).
  ViewerWindow(const PictureSettings& settings, const ViewerOptions& options);
  ~ViewerWindow() override;
  ViewerWindow(const ViewerWindow&) = delete;
  ViewerWindow& operator=(const ViewerWindow&) = delete;

  /// Shows this back-end and controller (both must outlive the attachment, until detach()).
  void attach(sim::MujocoBackend& backend, Controller& controller, double control_period_s);
  void detach();

  /// One loop cycle: input, drawing.
  void write(const CycleRecord& record) override;
  /// Pacing: real time, slow motion, or held while paused (drawing and answering keys).
  void start() noexcept override;
  void wait(double due_s) noexcept override;
  /// The user asked to reset or quit: the operator's request, never a fault.
  bool stop_requested() const noexcept override { return request_ != ViewerRequest::kNone; }
  StopKind stop_kind() const noexcept override { return StopKind::kOperator; }
  /// Which request it was ("window closed", "reset (R)", ...).
  std::string_view stop_reason() const noexcept override { return request_reason_; }
  /// After the loop has ended (duration reached, fallen, or stopped): keeps drawing and answering
  /// keys until the user resets or quits, and says which (clearing the request).
  ViewerRequest idle();

  /// Simulated time of the last cycle shown.
  double sim_time_s() const { return sim_time_s_; }
  /// The desired speed as the keys have set it.
  double velocity_desired_mps() const { return velocity_desired_mps_; }

  // Input (called by the GLFW callbacks).
  void on_key(int key, int action, int mods);
  void on_mouse_move(double x, double y);
  void on_scroll(double dy);
  void mark_dirty() { dirty_ = true; }

 private:
  using Clock = std::chrono::steady_clock;
  void draw(const char* mode);
  void draw_now(const char* mode);  // draw + poll, at most frame_hz
  const char* mode_text(double rate);
  void poll();  // events, quit/reset requests
  void apply_inputs();
  void reanchor(double sim_time_s);

  PictureSettings settings_;
  ViewerOptions options_;
  GLFWwindow* window_ = nullptr;
  Clock::time_point opened_;
  std::unique_ptr<SceneRenderer> renderer_;
  sim::MujocoBackend* backend_ = nullptr;
  Controller* controller_ = nullptr;
  double period_s_ = 0.001;
  SpeedFilter speed_;
  OverlayInfo info_;
  // user state
  bool paused_ = false;
  bool slow_ = false;
  long step_cycles_left_ = 0;
  bool reset_requested_ = false;
  bool quit_requested_ = false;
  ViewerRequest request_ = ViewerRequest::kNone;
  std::string_view request_reason_;  // a literal: why request_ was set
  double velocity_desired_mps_ = 0.0;
  std::array<double, 2> manual_push_N_{};
  double last_x_ = 0.0, last_y_ = 0.0;
  // pacing
  Clock::time_point anchor_wall_;
  double anchor_sim_s_ = 0.0;
  Clock::time_point next_draw_;
  double sim_time_s_ = 0.0;
  Clock::time_point rate_wall_;
  double rate_sim_s_ = 0.0;
  double achieved_rate_ = 1.0;
  char mode_[64] = {};
  bool dirty_ = true;  // paused / ended: redraw on the next chance
};

}  // namespace stride::render
