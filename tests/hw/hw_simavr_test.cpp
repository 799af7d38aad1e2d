// The done-criterion: `stride hw --dry-run` against the real motor-controller firmware
// (the ELF in simavr, UART0 bridged to a pty by stride_simavr_host, in real time) for 10 s, with
// zero lost and zero corrupt frames in both directions, printing the round-trip distribution.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "../app/cli_support.hpp"

namespace stride::hw {
namespace {

namespace fs = std::filesystem;
using stride::testing_support::FreshTestDir;
using stride::testing_support::ReadFile;
using stride::testing_support::RunStride;

/// The firmware under test: the suite's FIL build, or (for a manual run against another build)
/// STRIDE_HW_SIM_ELF with its link (telemetry/command) rate in STRIDE_HW_SIM_HZ.
std::string FirmwareElf() {
  const char* e = std::getenv("STRIDE_HW_SIM_ELF");
  return e != nullptr ? e : STRIDE_MC_ELF;
}
int FirmwareHz() {
  const char* e = std::getenv("STRIDE_HW_SIM_HZ");
  return e != nullptr ? std::atoi(e) : STRIDE_FW_LINK_HZ;
}

/// stride_simavr_host as a child process, stopped (SIGTERM, by pid) at the end.
class SimavrFirmware {
 public:
  SimavrFirmware(const fs::path& link, double duration_s) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      const std::string d = std::to_string(duration_s);
      const std::string elf = FirmwareElf();
      execl(STRIDE_SIMAVR_HOST, STRIDE_SIMAVR_HOST, elf.c_str(), "--realtime", "--link",
            link.c_str(), "--duration", d.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    out_ = fdopen(out[0], "r");
    char line[512];
    while (std::fgets(line, sizeof line, out_) != nullptr) {
      if (std::string(line).starts_with("ready")) {
        ready_ = true;
        break;
      }
    }
  }
  ~SimavrFirmware() { stop(); }
  /// Stops it and returns what it printed at exit (its statistics).
  std::string stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int st = 0;
      waitpid(pid_, &st, 0);
      pid_ = -1;
    }
    std::string text;
    if (out_ != nullptr) {
      char line[512];
      while (std::fgets(line, sizeof line, out_) != nullptr) text += line;
      std::fclose(out_);
      out_ = nullptr;
    }
    return text;
  }
  bool ready() const { return ready_; }

 private:
  pid_t pid_ = -1;
  std::FILE* out_ = nullptr;
  bool ready_ = false;
};

TEST(HwSimavr, DryRunAgainstTheFirmwareInSimavrLosesNoFrames) {
  const fs::path dir = FreshTestDir("hw_simavr");
  SimavrFirmware fw(dir / "ttySIM", 40.0);
  ASSERT_TRUE(fw.ready());
  // The firmware's link rate (a build option) decides how often it takes a command.
  const int hz = FirmwareHz();
  ASSERT_TRUE(hz > 0 && 1000 % hz == 0) << hz;
  const auto r = RunStride(
      dir, "hw rigid_walk --dry-run --duration 10 --out run --set hw.serial.device=" +
               (dir / "ttySIM").string() + " --set hw.serial.link_rate_hz=" + std::to_string(hz) +
               " --set hw.gyro_calibration.duration_s=0 --set hw.calibration.file=cal.yaml"
               // simavr in real time shares the CI machine: a stall is no fault here
               " --set hw.serial.telemetry_timeout_s=2 --set hw.serial.ack_timeout_s=1");
  std::printf("%s", r.out.c_str());
  const std::string sim = fw.stop();
  std::printf("%s", sim.c_str());
  // "simulated 10.140 s (...) in 10.143 s wall (1.00x real time)"
  const auto x = sim.find("x real time");
  ASSERT_NE(x, std::string::npos) << sim;
  const double speed = std::stod(sim.substr(sim.rfind('(', x) + 1));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto hwj = nlohmann::json::parse(ReadFile(dir / "run" / "hw.json"));
  const auto summary = nlohmann::json::parse(ReadFile(dir / "run" / "summary.json"));
  EXPECT_EQ(summary["log_records_dropped"].get<long>(), 0) << "the log writer kept up";
  const auto& link = hwj["link"];
  EXPECT_EQ(link["lost"].get<long>(), 0) << link.dump();
  EXPECT_EQ(link["corrupt"].get<long>(), 0) << link.dump();
  EXPECT_EQ(link["seq_jumps"].get<long>(), 0) << link.dump();
  // The firmware takes commands at its control rate in *simulated* time; when an overloaded
  // machine slows simavr below real time, the host's commands (paced in wall time) pile up in
  // its 255-byte RX ring and overflow it. That says nothing about the link, so it is only
  // checked when simavr kept up.
  if (speed >= 0.98) {
    EXPECT_EQ(link["firmware_rx_rejected"].get<long>(), 0) << "host -> firmware: " << link.dump();
  } else {
    std::printf(
        "NOTE: simavr ran at %.2fx real time (machine overloaded): firmware-side "
        "rejections (%ld) not checked\n",
        speed, link["firmware_rx_rejected"].get<long>());
  }
  EXPECT_GT(link["telemetry_ok"].get<long>(), 10 * hz * speed * 0.9) << link.dump();
  EXPECT_GT(hwj["rtt"]["count"].get<long>(), 100);
  EXPECT_NE(r.out.find("round trip: n "), std::string::npos);
}

}  // namespace
}  // namespace stride::hw
