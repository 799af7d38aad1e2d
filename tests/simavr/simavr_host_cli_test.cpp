// stride_simavr_host as hwhost's `stride hw --dry-run` uses it: starts, reports its pty and
// symlink, serves telemetry on the pty, and on SIGTERM exits 0 with its statistics and removes the
// symlink; bad options exit 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include "fil_support.hpp"

namespace {

struct Child {
  pid_t pid = -1;
  FILE* out = nullptr;
};

Child spawn(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[1]);
  return {pid, fdopen(fds[0], "r")};
}

std::string read_line(FILE* f) {
  char buf[512];
  return std::fgets(buf, sizeof buf, f) ? std::string(buf) : std::string();
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(SimavrHostCli, ServesThePtyAndExitsCleanlyOnSigterm) {
  const std::string link = "/tmp/stride-simavr-cli-test-" + std::to_string(getpid());
  Child c = spawn({STRIDE_SIMAVR_HOST, STRIDE_MC_ELF, "--link", link, "--encoder", "0:1000"});
  std::string line, pty;
  while (!(line = read_line(c.out)).empty()) {
    if (line.rfind("pty ", 0) == 0) pty = line.substr(4, line.size() - 5);
    if (line == "ready\n") break;
  }
  ASSERT_FALSE(pty.empty());
  ASSERT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(std::filesystem::read_symlink(link).string(), pty);
  {
    // Telemetry arrives on the link (the firmware streams it even disarmed).
    stride::fil::PtyPort port(link);
    stride::protocol::Decoder d = {};
    int telemetry = 0;
    for (int i = 0; i < 200 && telemetry < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      for (uint8_t b : port.read_available()) {
        telemetry += stride::protocol::decoder_push(d, b) == stride::protocol::kDecodeAccepted;
      }
    }
    EXPECT_GE(telemetry, 3);
  }
  kill(c.pid, SIGTERM);
  std::string rest;
  while (!(line = read_line(c.out)).empty()) rest += line;
  fclose(c.out);
  EXPECT_EQ(wait_exit(c.pid), 0) << rest;
  EXPECT_NE(rest.find("stopped: signal"), std::string::npos) << rest;
  EXPECT_NE(rest.find("marker  1 control cycle"), std::string::npos) << rest;
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
}

TEST(SimavrHostCli, BadInputExits2) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {STRIDE_SIMAVR_HOST},
           {STRIDE_SIMAVR_HOST, STRIDE_MC_ELF, "--encoder", "7:100"},
           {STRIDE_SIMAVR_HOST, "/nonexistent.elf"},
           {STRIDE_SIMAVR_HOST, STRIDE_MC_ELF, "--bogus"}}) {
    Child c = spawn(args);
    std::string all, line;
    while (!(line = read_line(c.out)).empty()) all += line;
    fclose(c.out);
    EXPECT_EQ(wait_exit(c.pid), 2) << all;
    EXPECT_NE(all.find("stride_simavr_host:"), std::string::npos) << all;
  }
}

}  // namespace
