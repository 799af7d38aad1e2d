// Video files through Debian's ffmpeg: raw RGB frames go down a pipe into an ffmpeg child
// process (fork/exec), which encodes them (libx264 or mpeg4, yuv420p) into an .mp4.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <span>
#include <string>

#include "render/render_params.hpp"

namespace stride::render {

struct EncoderOptions {
  std::filesystem::path out;  ///< the video file (overwritten)
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  VideoParams video;
  std::string ffmpeg = "ffmpeg";  ///< a name looked up on PATH, or a path
};

/// Where `program` would be executed from: itself if it contains a '/', else the first
/// executable match on PATH; empty if there is none.
std::filesystem::path find_executable(const std::string& program);

class FfmpegEncoder {
 public:
  /// Starts ffmpeg. Throws std::runtime_error if ffmpeg is not installed or cannot start.
  explicit FfmpegEncoder(const EncoderOptions& options);
  /// Closes the pipe and waits for ffmpeg (never throws; use finish() to see errors).
  ~FfmpegEncoder();
  FfmpegEncoder(const FfmpegEncoder&) = delete;
  FfmpegEncoder& operator=(const FfmpegEncoder&) = delete;

  /// One frame: RGB rows top to bottom, 3 x width x height bytes. Throws std::runtime_error if
  /// ffmpeg has gone away.
  void write_frame(std::span<const unsigned char> rgb);
  /// Ends the stream and waits for ffmpeg; throws std::runtime_error if it failed.
  void finish();
  long frames() const { return frames_; }
  const EncoderOptions& options() const { return options_; }

 private:
  int close_and_wait() noexcept;  // ffmpeg's exit status (-1: killed or not started)

  EncoderOptions options_;
  int fd_ = -1;
  pid_t pid_ = -1;
  long frames_ = 0;
};

}  // namespace stride::render
