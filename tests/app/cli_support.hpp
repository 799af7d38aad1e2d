// Running the `stride` tool from a test as a user would: in a scratch directory of its own, with
// stdout and stderr captured. STRIDE_EXE is the tool's path (a compile definition of the test).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace stride::testing_support {

namespace fs = std::filesystem;

inline std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// What one command printed and returned.
struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// A fresh, empty directory TempDir()/<suite>/<current test name>.
inline fs::path FreshTestDir(const std::string& suite) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Keyed by the build's executable: two checkouts testing at once stay out of each other's
  // files, and a rerun of the same build still starts from (and cleans) its own old folder.
  const std::string build_key = std::to_string(std::hash<std::string>{}(STRIDE_EXE) % 1000000);
  const fs::path dir = fs::path(::testing::TempDir()) / (suite + "_" + build_key) / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Runs `[env] stride <args>` in `work` (the shell does the quoting of `args`).
inline CliRun RunStride(const fs::path& work, const std::string& args,
                        const std::string& env = "") {
  const std::string cmd = "cd '" + work.string() + "' && " + env + (env.empty() ? "" : " ") + "'" +
                          STRIDE_EXE + "' " + args + " > stdout.txt 2> stderr.txt";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(work / "stdout.txt");
  r.err = ReadFile(work / "stderr.txt");
  return r;
}

}  // namespace stride::testing_support
