// `stride sim --video`, `stride render` and `stride view` as a user runs them: the videos are
// what ffprobe says they are, and the failures (no ffmpeg, no display, bad options) are one line
// with exit code 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "../app/cli_support.hpp"

namespace stride {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::CountLines;
using testing_support::FreshTestDir;
using testing_support::ReadFile;
using testing_support::RunStride;

/// ffprobe's key=value lines for the first video stream (frames counted by decoding).
std::map<std::string, std::string> Probe(const fs::path& video) {
  const fs::path out = video.string() + ".probe";
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,r_frame_rate,pix_fmt,nb_read_frames -of default=nw=1 '" +
      video.string() + "' > '" + out.string() + "' 2>&1";
  std::map<std::string, std::string> kv;
  if (std::system(cmd.c_str()) != 0) return kv;
  std::string text = ReadFile(out);
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string line = text.substr(pos, end - pos);
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
    pos = end + 1;
  }
  return kv;
}

bool HaveFfmpeg() {
  return std::system("command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null") == 0;
}

TEST(SimVideoTest, WritesAnMp4OfTheRequestedSizeRateAndLength) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "Debian's ffmpeg is not installed";
  const fs::path work = FreshTestDir("render_cli");
  const auto r = RunStride(
      work,
      "sim rigid_walk --duration 1 --no-log --video out/walk.mp4 --video-size 320x240 --fps 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("video: 20 frames 320x240 at 20 fps"));
  const auto p = Probe(work / "out" / "walk.mp4");
  EXPECT_EQ(p.at("codec_name"), "h264");
  EXPECT_EQ(p.at("width"), "320");
  EXPECT_EQ(p.at("height"), "240");
  EXPECT_EQ(p.at("r_frame_rate"), "20/1");
  EXPECT_EQ(p.at("pix_fmt"), "yuv420p");
  // One frame per 1/fps of simulated time: 1 s at 20 fps.
  EXPECT_EQ(p.at("nb_read_frames"), "20");
}

TEST(SimVideoTest, Mpeg4FromTheRenderSettings) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "Debian's ffmpeg is not installed";
  const fs::path work = FreshTestDir("render_cli");
  const auto r = RunStride(work,
                           "sim rigid_walk --duration 0.5 --no-log --video v.mp4 --video-size "
                           "160x120 --fps 10 --set render.video.codec=mpeg4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = Probe(work / "v.mp4");
  EXPECT_EQ(p.at("codec_name"), "mpeg4");
  EXPECT_EQ(p.at("nb_read_frames"), "5");
}

TEST(SimVideoTest, WithoutFfmpegItSaysSoInOneLineAndLeavesTheRunFolderAlone) {
  const fs::path work = FreshTestDir("render_cli");
  fs::create_directories(work / "empty-path");
  fs::create_directories(work / "run");
  std::ofstream(work / "run" / "cycles.csv") << "an earlier run\n";
  const auto r = RunStride(work, "sim rigid_walk --duration 0.1 --out run --video v.mp4",
                           "PATH='" + (work / "empty-path").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("ffmpeg not found"));
  EXPECT_FALSE(fs::exists(work / "v.mp4"));
  EXPECT_EQ(ReadFile(work / "run" / "cycles.csv"), "an earlier run\n");
  EXPECT_FALSE(fs::exists(work / "run" / "config.yaml"));
}

TEST(SimVideoTest, BadVideoOptionsAreRejectedBeforeTheRun) {
  const fs::path work = FreshTestDir("render_cli");
  struct Case {
    const char* args;
    const char* message;
  } cases[] = {
      {"--video v.mp4 --video-size 641x480", "--video-size 641x480"},
      {"--video v.mp4 --fps 0", "render.fps"},
      {"--video v.mp4 --set render.camera.distnce_m=2", "distnce_m"},
      {"--fps 10", "need --video"},
  };
  for (const Case& c : cases) {
    const auto r = RunStride(work, std::string("sim rigid_walk --no-log ") + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(CountLines(r.err), 1) << c.args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
  }
}

TEST(RenderCommandTest, RefilmsARunFolderFromItsConfig) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "Debian's ffmpeg is not installed";
  const fs::path work = FreshTestDir("render_cli");
  ASSERT_EQ(RunStride(work, "sim rigid_walk --duration 0.6 --out run").exit_code, 0);
  const auto r = RunStride(work, "render run --video-size 160x120 --fps 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("rigid_walk: re-simulated 0.6 s"));
  const auto p = Probe(work / "run" / "video.mp4");
  EXPECT_EQ(p.at("width"), "160");
  EXPECT_EQ(p.at("height"), "120");
  EXPECT_EQ(p.at("nb_read_frames"), "6");

  const auto missing = RunStride(work, "render no-such-run");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(CountLines(missing.err), 1);
  EXPECT_THAT(missing.err, HasSubstr("no-such-run/config.yaml"));
  const auto scenario_key = RunStride(work, "render run --set controller.hlip.z0_m=0.3");
  EXPECT_EQ(scenario_key.exit_code, 2);
  EXPECT_THAT(scenario_key.err, HasSubstr("render.<key>"));
}

TEST(ViewCommandTest, WithoutADisplayItSaysSoInOneLineAndExits2) {
  const fs::path work = FreshTestDir("render_cli");
  const auto r = RunStride(work, "view rigid_walk", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no display"));
  EXPECT_EQ(r.out, "");
  // A display that is not there: the same, naming it.
  const auto bad = RunStride(work, "view rigid_walk", "DISPLAY=:93");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(CountLines(bad.err), 1) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("no display"));
  EXPECT_THAT(bad.err, HasSubstr(":93"));
}

TEST(ViewCommandTest, BadArgumentsBeforeAnyWindow) {
  const fs::path work = FreshTestDir("render_cli");
  for (const char* args : {"view", "view rigid_walk --exit-after -1",
                           "view rigid_walk --set viewer.push_force_N=500", "view nope"}) {
    const auto r = RunStride(work, args, "env -u DISPLAY");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(CountLines(r.err), 1) << args << ": " << r.err;
    EXPECT_THAT(r.err, ::testing::Not(HasSubstr("no display"))) << args;
  }
}

}  // namespace
}  // namespace stride
