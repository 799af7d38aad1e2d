// `stride report` as a user runs it: the real executable on a short run folder and on a
// synthetic sweep folder (a table.csv written here), its exit codes (0 written, 2 bad input:
// no data, or /usr/bin/python3 without matplotlib) and the files it writes (valid PNGs, SVGs,
// a self-contained index.html naming every figure). Skipped when Debian's python3-matplotlib
// is not installed, except the test of that very message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const fs::path kConfigDir = STRIDE_CONFIG_DIR;
const std::string kRigidWalk = (kConfigDir / "scenarios" / "rigid_walk.yaml").string();
const std::vector<std::string> kRunFigures = {"fig5_output_tracking", "fig5_joint_tracking",
                                              "fig6_velocity", "fig7_step_length"};
constexpr std::uintmax_t kMinPngBytes = 10000;  // a blank or broken figure is far smaller
constexpr std::uint32_t kMinPngSide = 200;      // pixels

using stride::testing_support::CliRun;
using stride::testing_support::CountLines;
using stride::testing_support::ReadFile;

int CountOccurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

bool HasMatplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib, numpy' > /dev/null 2>&1") == 0;
}

/// A PNG file: the signature, an IHDR chunk of a sizeable image, a non-trivial file size.
void ExpectValidPng(const fs::path& path) {
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  const std::string png = ReadFile(path);
  EXPECT_GE(png.size(), kMinPngBytes) << path;
  ASSERT_GE(png.size(), 24u) << path;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(png.substr(12, 4), "IHDR") << path;
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  EXPECT_GE(be32(16), kMinPngSide) << path << " width";
  EXPECT_GE(be32(20), kMinPngSide) << path << " height";
}

void ExpectValidSvg(const fs::path& path) {
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  const std::string svg = ReadFile(path);
  EXPECT_THAT(svg, StartsWith("<?xml")) << path;
  EXPECT_THAT(svg, HasSubstr("<svg")) << path;
  EXPECT_THAT(svg, HasSubstr("</svg>")) << path;
}

/// index.html: every figure as <img src="X.png"> (and a link to X.svg) with a caption, one <img>
/// per figure, the status line the page's script fills in, and nothing fetched from the network.
void ExpectIndexShows(const fs::path& dir, const std::vector<std::string>& figures) {
  const std::string html = ReadFile(dir / "index.html");
  ASSERT_THAT(html, StartsWith("<!DOCTYPE html>"));
  for (const auto& f : figures) {
    EXPECT_THAT(html, HasSubstr("<img src=\"" + f + ".png\"")) << f;
    EXPECT_THAT(html, HasSubstr("<a href=\"" + f + ".svg\">")) << f;
    ExpectValidPng(dir / (f + ".png"));
    ExpectValidSvg(dir / (f + ".svg"));
  }
  const int n = static_cast<int>(figures.size());
  EXPECT_EQ(CountOccurrences(html, "<img "), n);
  EXPECT_EQ(CountOccurrences(html, "<figcaption>"), n);
  EXPECT_THAT(html, HasSubstr("data-figures=\"" + std::to_string(n) + "\""));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("http://")));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("https://")));
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override { work = stride::testing_support::FreshTestDir("stride_report_test"); }

  /// Runs `[env] stride <args>` in the scratch directory (the shell does the quoting).
  CliRun Stride(const std::string& args, const std::string& env = "") const {
    return stride::testing_support::RunStride(work, args, env);
  }

  static void ExpectBadInput(const CliRun& r) {
    EXPECT_EQ(r.exit_code, 2) << "stderr: " << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << "stderr: " << r.err;
    EXPECT_THAT(r.err, StartsWith("stride report: "));
    EXPECT_EQ(r.out, "");
  }

  fs::path work;
};

#define SKIP_WITHOUT_MATPLOTLIB()                                                     \
  if (!HasMatplotlib())                                                               \
  GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib/numpy (Debian packages " \
                  "python3-matplotlib python3-numpy)"

// Today's run folder gives the tracking, velocity and step-length figures; --out moves them.
TEST_F(ReportTest, RunFolderGivesFiguresAndPage) {
  SKIP_WITHOUT_MATPLOTLIB();
  ASSERT_EQ(Stride("sim '" + kRigidWalk + "' --duration 4 --out run").exit_code, 0);
  const CliRun r = Stride("report run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_THAT(r.out, StartsWith("report: " + std::to_string(kRunFigures.size()) + " figures"));
  ExpectIndexShows(work / "run" / "report", kRunFigures);
  const std::string html = ReadFile(work / "run" / "report" / "index.html");
  EXPECT_THAT(html, HasSubstr("Run summary (summary.json)"));
  EXPECT_THAT(html, HasSubstr("mean_velocity_mps"));
  EXPECT_THAT(html, HasSubstr("m/s"));
  // The animated run page (stride page) sits next to the figures and the index links it.
  EXPECT_TRUE(fs::is_regular_file(work / "run" / "report" / "run.html"));
  EXPECT_THAT(html, HasSubstr("<a href=\"run.html\">"));

  const CliRun moved = Stride("report run --out elsewhere --window-start 2.5 --window 1");
  ASSERT_EQ(moved.exit_code, 0) << moved.err;
  ExpectIndexShows(work / "elsewhere", kRunFigures);
  EXPECT_THAT(ReadFile(work / "elsewhere" / "index.html"), HasSubstr("t = 2.50–3.50 s"));
}

// A sweep folder with only a table (two designs, three speeds, two seeds; one fallen cell and a
// COT that is empty at 0 m/s, as the sweep writes null) gives the power/COT figure.
TEST_F(ReportTest, SweepTableGivesPowerAndCotFigure) {
  SKIP_WITHOUT_MATPLOTLIB();
  fs::create_directories(work / "sweep");
  std::ofstream table(work / "sweep" / "table.csv");
  table << "cell,scenario,seed,controller.hlip.velocity_desired_mps,exit_code,fell,"
           "mean_velocity_mps,power_mean_W,cot,cot_mechanical\n";
  for (const char* design : {"design_a", "design_b"}) {
    for (int seed : {1, 2}) {
      for (double v : {-0.2, 0.0, 0.2}) {
        const bool fell = std::string(design) == "design_b" && v > 0.1 && seed == 2;
        const double power = 12.0 + 30.0 * v * v + seed * 0.2;
        const std::string cot = v == 0.0 ? "" : std::to_string(3.0 / std::abs(v) / 10.0);
        table << design << "_" << v << "_" << seed << "," << design << "," << seed << "," << v
              << "," << (fell ? 1 : 0) << "," << (fell ? "true" : "false") << "," << v << ","
              << power << "," << cot << "," << cot << "\n";
      }
    }
  }
  table.close();
  const CliRun r = Stride("report sweep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("report: 1 figures"));
  ExpectIndexShows(work / "sweep" / "report", {"fig8_power_cot"});
  const std::string html = ReadFile(work / "sweep" / "report" / "index.html");
  EXPECT_THAT(html, HasSubstr("design_a"));
  EXPECT_THAT(html, HasSubstr("design_b"));
  EXPECT_THAT(html, HasSubstr("Sweep cells (table.csv)"));
}

TEST_F(ReportTest, FolderWithoutDataIsBadInput) {
  fs::create_directories(work / "empty");
  const CliRun r = Stride("report empty");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("summary.json"));
  EXPECT_THAT(r.err, HasSubstr("table.csv"));
  EXPECT_FALSE(fs::exists(work / "empty" / "report")) << "nothing may be written";

  ExpectBadInput(Stride("report no_such_dir"));
  ExpectBadInput(Stride("report"));
  ExpectBadInput(Stride("report empty --bogus"));
  ExpectBadInput(Stride("report empty --window soon"));
}

// A matplotlib that cannot be imported (shadowed here through PYTHONPATH, as if the Debian
// package were missing) gives one line naming the packages to install.
TEST_F(ReportTest, MissingMatplotlibNamesDebianPackages) {
  fs::create_directories(work / "run");
  std::ofstream(work / "run" / "summary.json") << "{}\n";
  fs::create_directories(work / "shadow" / "matplotlib");
  std::ofstream(work / "shadow" / "matplotlib" / "__init__.py")
      << "raise ImportError('matplotlib hidden by report_test')\n";
  const CliRun r = Stride("report run", "PYTHONPATH='" + (work / "shadow").string() + "'");
  ExpectBadInput(r);
  EXPECT_THAT(r.err, HasSubstr("/usr/bin/python3"));
  EXPECT_THAT(r.err, HasSubstr("python3-matplotlib python3-numpy"));
  EXPECT_FALSE(fs::exists(work / "run" / "report"));
}

}  // namespace
