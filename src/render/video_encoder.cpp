#include "render/video_encoder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace stride::render {
namespace fs = std::filesystem;

fs::path find_executable(const std::string& program) {
  if (program.find('/') != std::string::npos) {
    return ::access(program.c_str(), X_OK) == 0 ? fs::path(program) : fs::path();
  }
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const fs::path candidate =
        fs::path(end > begin ? dirs.substr(begin, end - begin) : ".") / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    begin = end + 1;
  }
  return {};
}

FfmpegEncoder::FfmpegEncoder(const EncoderOptions& o) : options_(o) {
  const fs::path exe = find_executable(o.ffmpeg);
  if (exe.empty()) {
    throw std::runtime_error(o.ffmpeg +
                             " not found on PATH: video needs Debian's ffmpeg "
                             "(apt-get install ffmpeg)");
  }
  char size[32], rate[32], quality[16];
  std::snprintf(size, sizeof size, "%dx%d", o.width_px, o.height_px);
  std::snprintf(rate, sizeof rate, "%.6g", o.fps);
  std::vector<std::string> args = {
      exe.string(), "-hide_banner", "-loglevel", "error", "-nostdin",   "-y", "-f",
      "rawvideo",   "-pix_fmt",     "rgb24",     "-s",    size,         "-r", rate,
      "-i",         "pipe:0",       "-an",       "-c:v",  o.video.codec};
  if (o.video.codec == "libx264") {
    std::snprintf(quality, sizeof quality, "%d", o.video.crf);
    args.insert(args.end(), {"-preset", "veryfast", "-crf", quality});
  } else {
    std::snprintf(quality, sizeof quality, "%d", o.video.mpeg4_quality);
    args.insert(args.end(), {"-q:v", quality});
  }
  args.insert(args.end(), {"-pix_fmt", "yuv420p", "-r", rate, o.out.string()});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("video: pipe failed: ") + std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    throw std::runtime_error(std::string("video: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec. stdin = the pipe, stdout = /dev/null,
    // stderr stays ours so that ffmpeg's error lines reach the user.
    ::dup2(pipe_fd[0], STDIN_FILENO);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fd[0]);
  fd_ = pipe_fd[1];
  pid_ = pid;
}

FfmpegEncoder::~FfmpegEncoder() { close_and_wait(); }

void FfmpegEncoder::write_frame(std::span<const unsigned char> rgb) {
  const std::size_t frame = 3 * static_cast<std::size_t>(options_.width_px) * options_.height_px;
  if (rgb.size() != frame) throw std::invalid_argument("video: frame has the wrong size");
  if (fd_ < 0) throw std::runtime_error("video: the encoder is closed");
  // A dead ffmpeg makes write() raise SIGPIPE, which would kill stride: block it for this
  // thread, take the EPIPE, and swallow the pending signal.
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  std::size_t done = 0;
  int error = 0;
  while (done < frame) {
    const ssize_t n = ::write(fd_, rgb.data() + done, frame - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (error == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  if (error != 0) {
    const int status = close_and_wait();
    throw std::runtime_error("video: ffmpeg stopped taking frames (" +
                             std::string(std::strerror(error)) + ", exit status " +
                             std::to_string(status) + ") writing " + options_.out.string());
  }
  ++frames_;
}

int FfmpegEncoder::close_and_wait() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ <= 0) return -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void FfmpegEncoder::finish() {
  if (pid_ <= 0) return;
  const int status = close_and_wait();
  if (status == 127) throw std::runtime_error("video: could not execute " + options_.ffmpeg);
  if (status != 0) {
    throw std::runtime_error("video: ffmpeg failed (exit status " + std::to_string(status) +
                             ") writing " + options_.out.string());
  }
}

}  // namespace stride::render
