// Offscreen rendering (EGL surfaceless) of a real run: the frames show the robot where the
// camera says it is, rendering changes nothing in the simulation, and the settings and the
// ffmpeg pipe fail with clear messages.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "builtin/builtin.hpp"
#include "config/config.hpp"
#include "model/mjcf.hpp"
#include "render/gl_context.hpp"
#include "render/render_params.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_encoder.hpp"
#include "runtime/scenario.hpp"
#include "sim/register_backend.hpp"

namespace stride::render {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kConfig = fs::path(STRIDE_CONFIG_DIR);
constexpr int kWidth = 320;
constexpr int kHeight = 240;

runtime::Scenario Scenario(const std::string& name, double duration_s,
                           std::vector<std::pair<std::string, std::string>> sets = {}) {
  sets.push_back({"scenario.duration_s", std::to_string(duration_s)});
  return runtime::load_scenario(kConfig / "scenarios" / (name + ".yaml"), sets);
}

RenderParams TestParams() {
  RenderParams p = load_picture_settings(kConfig / "render" / "default.yaml", {}).render;
  p.width_px = kWidth;
  p.height_px = kHeight;
  return p;
}

struct Image {
  std::vector<unsigned char> rgb = std::vector<unsigned char>(3 * kWidth * kHeight);
  const unsigned char* at(int x, int y) const { return &rgb[3 * (y * kWidth + x)]; }
};

/// One captured moment: the frame, the same frame without the robot, and where the camera
/// projects the robot's pitch axis and feet.
struct Capture {
  double time_s = 0.0;
  Image with_robot, without_robot;
  Image without_track;  // the track's pieces left out (only with FrameGrabber's `no_track`)
  std::vector<std::array<double, 2>> robot_px;  // pelvis, right foot, left foot
};

/// Grabs frames at the given cycles of a run.
class FrameGrabber final : public CycleSink {
 public:
  FrameGrabber(const sim::MujocoBackend& backend, std::vector<long> cycles, bool no_track = false)
      : backend_(backend),
        cycles_(std::move(cycles)),
        renderer_(backend.model(), TestParams(), RenderTarget::kOffscreen, kWidth, kHeight,
                  &backend.terrain_track()) {
    if (no_track) {
      trackless_ = std::make_unique<SceneRenderer>(backend.model(), TestParams(),
                                                   RenderTarget::kOffscreen, kWidth, kHeight);
    }
  }

  void write(const CycleRecord& record) override {
    const Observation& obs = record.obs;
    const long cycle = cycle_++;
    if (std::find(cycles_.begin(), cycles_.end(), cycle) == cycles_.end()) return;
    gl_.make_current();
    Capture c;
    c.time_s = obs.time_s;
    const mjModel* m = backend_.model();
    const mjData* d = backend_.data();
    renderer_.set_robot_visible(true);
    renderer_.update(m, d, {0.0, 0.0});
    renderer_.render({0, 0, kWidth, kHeight});
    renderer_.read_rgb(c.with_robot.rgb);
    const int pelvis = mj_name2id(m, mjOBJ_BODY, "pelvis");
    c.robot_px.push_back(
        renderer_.project({d->xpos[3 * pelvis], d->xpos[3 * pelvis + 1], d->xpos[3 * pelvis + 2]})
            .value());
    for (auto site : model::kMjcfFootSites) {
      const int s = mj_name2id(m, mjOBJ_SITE, std::string(site).c_str());
      c.robot_px.push_back(
          renderer_.project({d->site_xpos[3 * s], d->site_xpos[3 * s + 1], d->site_xpos[3 * s + 2]})
              .value());
    }
    renderer_.set_robot_visible(false);
    renderer_.update(m, d, {0.0, 0.0});
    renderer_.render({0, 0, kWidth, kHeight});
    renderer_.read_rgb(c.without_robot.rgb);
    if (trackless_) {
      trackless_->update(m, d, {0.0, 0.0});
      trackless_->render({0, 0, kWidth, kHeight});
      trackless_->read_rgb(c.without_track.rgb);
    }
    captures.push_back(std::move(c));
  }

  std::vector<Capture> captures;

 private:
  const sim::MujocoBackend& backend_;
  std::vector<long> cycles_;
  long cycle_ = 0;
  HeadlessGlContext gl_;
  SceneRenderer renderer_;
  std::unique_ptr<SceneRenderer> trackless_;
};

/// Runs a scenario on the simulated robot with a sink made for its back-end (the sink needs the
/// MuJoCo model and data), as `stride sim --video` does.
template <typename MakeSink>
runtime::RunOutput RunWith(const runtime::Scenario& s, MakeSink make_sink) {
  const registry::Registry registry = builtin::make_registry();
  builtin::validate(registry, s);
  const auto backend = sim::make_mujoco_backend(builtin::backend_context(s));
  const auto controller = builtin::make_controller(registry, s);
  CycleSink* sinks[] = {make_sink(*backend)};
  runtime::RunOptions options;
  options.sinks = sinks;
  return runtime::run(s, *backend, *controller, options);
}

int PixelDiff(const Image& a, const Image& b, int x, int y) {
  const unsigned char* p = a.at(x, y);
  const unsigned char* q = b.at(x, y);
  return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
}

/// Pixels within `radius` of (cx, cy) where the two images differ clearly.
int DifferingPixelsNear(const Image& a, const Image& b, double cx, double cy, int radius) {
  int n = 0;
  for (int y = std::max(0, int(cy) - radius); y <= std::min(kHeight - 1, int(cy) + radius); ++y)
    for (int x = std::max(0, int(cx) - radius); x <= std::min(kWidth - 1, int(cx) + radius); ++x)
      n += PixelDiff(a, b, x, y) > 30;
  return n;
}

double LuminanceStddev(const Image& img) {
  double sum = 0.0, sum2 = 0.0;
  const int n = kWidth * kHeight;
  for (int i = 0; i < n; ++i) {
    const double l = 0.3 * img.rgb[3 * i] + 0.59 * img.rgb[3 * i + 1] + 0.11 * img.rgb[3 * i + 2];
    sum += l;
    sum2 += l * l;
  }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

TEST(OffscreenRenderTest, ThreeFramesOfAWalkShowTheRobotWhereTheCameraProjectsIt) {
  // Held in the air (0.2 s), standing (0.7 s), stepping (1.4 s) at 1 kHz.
  const runtime::Scenario s = Scenario("rigid_walk", 1.5);
  std::unique_ptr<FrameGrabber> grabber;
  RunWith(s, [&](sim::MujocoBackend& backend) {
    grabber = std::make_unique<FrameGrabber>(backend, std::vector<long>{200, 700, 1400});
    return grabber.get();
  });
  ASSERT_EQ(grabber->captures.size(), 3u);
  for (const Capture& c : grabber->captures) {
    SCOPED_TRACE("t = " + std::to_string(c.time_s));
    // A picture, not a blank buffer.
    EXPECT_GT(LuminanceStddev(c.with_robot), 10.0);
    // The camera follows the robot: its pitch axis stays near the middle of the frame.
    EXPECT_NEAR(c.robot_px[0][0], 0.5 * kWidth, 0.15 * kWidth);
    for (const auto& px : c.robot_px) {
      EXPECT_GT(px[0], 0.0);
      EXPECT_LT(px[0], kWidth);
      EXPECT_GT(px[1], 0.0);
      EXPECT_LT(px[1], kHeight);
      // The robot's pixels are where its pelvis and feet project.
      EXPECT_GT(DifferingPixelsNear(c.with_robot, c.without_robot, px[0], px[1], 6), 20)
          << "at pixel " << px[0] << ", " << px[1];
    }
    // Feet below the pitch axis in the picture.
    EXPECT_GT(c.robot_px[1][1], c.robot_px[0][1] + 20);
    EXPECT_GT(c.robot_px[2][1], c.robot_px[0][1] + 20);
    // And nothing of the robot far from it: a corner is the same with and without.
    EXPECT_EQ(DifferingPixelsNear(c.with_robot, c.without_robot, 10, kHeight - 11, 10), 0);
    EXPECT_EQ(DifferingPixelsNear(c.with_robot, c.without_robot, kWidth - 11, kHeight - 11, 10), 0);
  }
  // The robot moves in the world between the frames, not in the picture (the camera follows).
  EXPECT_NE(grabber->captures[0].with_robot.rgb, grabber->captures[2].with_robot.rgb);
}

TEST(OffscreenRenderTest, RenderingChangesNothingInTheSimulation) {
  const runtime::Scenario s = Scenario("rigid_walk", 1.0);
  const runtime::RunOutput plain = builtin::run_simulation(s, "");
  std::unique_ptr<FrameGrabber> grabber;
  std::vector<long> every_100th;
  for (long c = 0; c < 1000; c += 100) every_100th.push_back(c);
  const runtime::RunOutput filmed = RunWith(s, [&](sim::MujocoBackend& b) {
    grabber = std::make_unique<FrameGrabber>(b, every_100th);
    return grabber.get();
  });
  EXPECT_EQ(grabber->captures.size(), every_100th.size());
  EXPECT_EQ(plain.loop.cycles, filmed.loop.cycles);
  EXPECT_EQ(plain.summary.distance_window_m, filmed.summary.distance_window_m);
  EXPECT_EQ(plain.summary.energy_window_J, filmed.summary.energy_window_J);
  EXPECT_EQ(plain.summary.joint_error_rms_rad, filmed.summary.joint_error_rms_rad);
}

TEST(OffscreenRenderTest, TheTerrainTrackIsDrawnBeyondThePhysicsWindow) {
  // On a chickpea track the renderer draws every visible piece, not only those the physics
  // keeps within TerrainTrack::kWindow_m of the robot: at the start (x = 0) the frame's right
  // edge shows track that no physics geom stands for.
  const runtime::Scenario terrain = Scenario("terrain_chickpeas", 0.01);
  std::unique_ptr<FrameGrabber> g;
  RunWith(terrain, [&](sim::MujocoBackend& be) {
    g = std::make_unique<FrameGrabber>(be, std::vector<long>{0}, true);
    return g.get();
  });
  ASSERT_EQ(g->captures.size(), 1u);
  const Capture& c = g->captures[0];
  // The right edge of the picture lies beyond the physics window.
  const double visible_half_width_m =
      TestParams().camera.distance_m *
      std::tan(22.5 * M_PI / 180.0) /* MuJoCo default fovy 45 deg */ * kWidth / kHeight;
  ASSERT_GT(visible_half_width_m - 0.05, sim::TerrainTrack::kWindow_m);
  const double feet_y = c.robot_px[1][1];
  int track_pixels = 0;
  for (int x = kWidth - 12; x < kWidth; ++x)
    for (int y = int(feet_y) - 20; y <= int(feet_y) + 20; ++y)
      track_pixels += PixelDiff(c.with_robot, c.without_track, x, y) > 30;
  EXPECT_GT(track_pixels, 40);
}

TEST(VideoEncoderTest, MissingFfmpegIsOneClearMessage) {
  EncoderOptions o;
  o.out = fs::path(::testing::TempDir()) / "never.mp4";
  o.ffmpeg = "/nonexistent/ffmpeg";
  try {
    FfmpegEncoder encoder(o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("not found"));
    EXPECT_THAT(e.what(), HasSubstr("apt-get install ffmpeg"));
  }
}

TEST(VideoEncoderTest, AnUnwritableOutputFailsAtTheLatestOnFinish) {
  if (find_executable("ffmpeg").empty()) GTEST_SKIP() << "no ffmpeg";
  EncoderOptions o;
  o.out = "/nonexistent-dir/out.mp4";
  o.width_px = 32;
  o.height_px = 32;
  const std::vector<unsigned char> frame(3 * 32 * 32, 128);
  EXPECT_THROW(
      {
        FfmpegEncoder encoder(o);
        for (int i = 0; i < 50; ++i) encoder.write_frame(frame);
        encoder.finish();
      },
      std::runtime_error);
}

TEST(RenderParamsTest, TheDefaultFileLoadsAndOverridesApply) {
  const PictureSettings p = load_picture_settings(
      kConfig / "render" / "default.yaml", {{"render.fps", "12"}, {"viewer.push_force_N", "5"}});
  EXPECT_EQ(p.render.fps, 12.0);
  EXPECT_EQ(p.viewer.push_force_N, 5.0);
  EXPECT_GT(p.render.width_px, 0);
}

TEST(RenderParamsTest, BadValuesNameTheKey) {
  const fs::path file = kConfig / "render" / "default.yaml";
  try {
    load_picture_settings(file, {{"render.width_px", "641"}});
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("render.width_px"));
    EXPECT_THAT(e.what(), HasSubstr("even"));
  }
  EXPECT_THROW(load_picture_settings(file, {{"render.camera.distnce_m", "1"}}),
               config::ConfigError);
  EXPECT_THROW(load_picture_settings(file, {{"render.video.codec", "vp9"}}), config::ConfigError);
  EXPECT_THROW(load_picture_settings(file, {{"render.fps", "0"}}), config::ConfigError);
}

TEST(RenderParamsTest, FrameSizes) {
  EXPECT_EQ(parse_frame_size("640x480", "--video-size"), std::make_pair(640, 480));
  for (const char* bad : {"640", "640x", "x480", "641x480", "640x480x3", "8x8", "640 x 480"}) {
    EXPECT_THROW(parse_frame_size(bad, "--video-size"), config::ConfigError) << bad;
  }
}

}  // namespace
}  // namespace stride::render
