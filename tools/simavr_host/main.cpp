// stride_simavr_host: runs a firmware ELF in simavr with UART0 on a pty (docs/firmware.md).
//
//   stride_simavr_host ELF [--mcu atmega2560] [--freq 16000000] [--link /tmp/stride-mc]
//                      [--baud 1000000] [--realtime] [--duration S]
//                      [--encoder J:COUNTS_PER_S]... [--motor J:COUNTS_PER_S_AT_FULL_DUTY]...
//
// Prints "pty <path>" and "ready" on stdout once the port exists, then runs until SIGTERM/SIGINT
// or --duration; on exit prints cycle, loop and UART statistics and the bridge outputs.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "sim_board.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

using stride::simavr::Pin;

// Motor-controller pins (firmware/motor_controller/main.cpp, docs/wiring.md).
const Pin kEncA[4] = {{'E', 4}, {'D', 3}, {'D', 1}, {'D', 0}};
const Pin kEncB[4] = {{'E', 5}, {'D', 2}, {'J', 1}, {'J', 0}};
const uint16_t kOcrAddr[4] = {0xAA, 0xAC, 0x88, 0x8A};  // OCR4B, OCR4C, OCR1A, OCR1B
const Pin kIna[4] = {{'A', 6}, {'C', 6}, {'C', 4}, {'C', 3}};
const Pin kInb[4] = {{'A', 7}, {'C', 7}, {'C', 5}, {'C', 2}};
// Marker ids written to GPIOR0 by the firmware (firmware/motor_controller/markers.h).
const char* const kMarkerNames[] = {nullptr,          "control cycle", "servo+estimator x4",
                                    "telemetry fill", "decode run",    "handle frame",
                                    "estimator",      "servo_update",  "telemetry encode",
                                    nullptr,          "dshot frame",   "propeller cycle"};

int usage(const char* msg) {
  std::fprintf(stderr,
               "stride_simavr_host: %s\n"
               "usage: stride_simavr_host ELF [--mcu atmega2560] [--freq 16000000] [--link PATH]\n"
               "       [--baud 1000000] [--realtime] [--duration S] [--encoder J:COUNTS_PER_S]...\n"
               "       [--motor J:COUNTS_PER_S_AT_FULL_DUTY]...\n",
               msg);
  return 2;
}

bool parse_pair(const char* s, int& j, double& v) {
  char* end = nullptr;
  const long jj = std::strtol(s, &end, 10);
  if (end == s || *end != ':' || jj < 0 || jj > 3) return false;
  const char* num = end + 1;
  v = std::strtod(num, &end);
  if (end == num || *end != '\0') return false;
  j = static_cast<int>(jj);
  return true;
}

/// Signed duty joint j's bridge applies now (pwm_duty.h: high time OCR + 1 of 800, INA/INB).
double bridge_duty(const stride::simavr::SimBoard& b, int j) {
  const bool ina = (b.port_reg(kIna[j].port) >> kIna[j].bit) & 1u;
  const bool inb = (b.port_reg(kInb[j].port) >> kInb[j].bit) & 1u;
  if (ina == inb) return 0.0;
  const double d = (b.data16(kOcrAddr[j]) + 1.0) / 800.0;
  return ina ? d : -d;
}

}  // namespace

int main(int argc, char** argv) {
  stride::simavr::SimBoardOptions opt;
  opt.log_bytes = false;
  double duration_s = 0.0;
  double encoder_rate[4] = {0, 0, 0, 0};
  double motor_gain[4] = {0, 0, 0, 0};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--realtime") {
      opt.realtime = true;
    } else if (a == "--mcu" && (v = value())) {
      opt.mmcu = v;
    } else if (a == "--freq" && (v = value())) {
      opt.frequency_hz = static_cast<uint32_t>(std::strtoul(v, nullptr, 10));
    } else if (a == "--baud" && (v = value())) {
      opt.uart_baud = static_cast<uint32_t>(std::strtoul(v, nullptr, 10));
    } else if (a == "--link" && (v = value())) {
      opt.uart_link = v;
    } else if (a == "--duration" && (v = value())) {
      duration_s = std::strtod(v, nullptr);
    } else if ((a == "--encoder" || a == "--motor") && (v = value())) {
      int j = 0;
      double r = 0;
      if (!parse_pair(v, j, r)) return usage(("bad " + a + " '" + v + "' (want J:RATE)").c_str());
      (a == "--encoder" ? encoder_rate : motor_gain)[j] = r;
    } else if (a[0] != '-' && opt.elf_path.empty()) {
      opt.elf_path = a;
    } else {
      return usage(("unknown or incomplete option '" + a + "'").c_str());
    }
  }
  if (opt.elf_path.empty()) return usage("no firmware ELF given");
  if (opt.frequency_hz == 0 || opt.uart_baud == 0) return usage("--freq and --baud must be > 0");

  try {
    stride::simavr::SimBoard board(opt);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::printf("pty %s\n", board.pty_path().c_str());
    if (!opt.uart_link.empty()) std::printf("link %s\n", opt.uart_link.c_str());
    std::printf("ready\n");
    std::fflush(stdout);
    const bool is_mc = opt.mmcu == "atmega2560";
    for (int j = 0; j < 4 && is_mc; ++j) {
      if (encoder_rate[j] != 0) board.set_quadrature(j, kEncA[j], kEncB[j], encoder_rate[j]);
    }
    const timespec t0 = [] {
      timespec t{};
      clock_gettime(CLOCK_MONOTONIC, &t);
      return t;
    }();
    bool ok = true;
    while (!g_stop && ok && (duration_s <= 0 || board.sim_time_s() < duration_s)) {
      ok = board.run_ms(1.0);
      for (int j = 0; j < 4 && is_mc; ++j) {
        if (motor_gain[j] != 0) {
          // A motor without load: speed proportional to the applied duty.
          board.set_quadrature(j, kEncA[j], kEncB[j], motor_gain[j] * bridge_duty(board, j));
        }
      }
    }
    timespec t1{};
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const double wall = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    std::printf("stopped: %s\n", ok ? (g_stop ? "signal" : "duration") : "AVR crashed or halted");
    std::printf("simulated %.3f s (%llu cycles) in %.3f s wall (%.2fx real time)\n",
                board.sim_time_s(), static_cast<unsigned long long>(board.cycle()), wall,
                wall > 0 ? board.sim_time_s() / wall : 0.0);
    const double us_per_cycle = 1e6 / opt.frequency_hz;
    for (uint8_t id = 1; id < sizeof kMarkerNames / sizeof kMarkerNames[0]; ++id) {
      const auto& m = board.marker(id);
      if (!m.count || !kMarkerNames[id]) continue;
      std::printf("marker %2u %-20s n=%llu cycles min %llu mean %.0f max %llu (max %.1f us)\n", id,
                  kMarkerNames[id], static_cast<unsigned long long>(m.count),
                  static_cast<unsigned long long>(m.min_cycles), m.mean(),
                  static_cast<unsigned long long>(m.max_cycles), m.max_cycles * us_per_cycle);
    }
    if (is_mc) {
      for (int j = 0; j < 4; ++j) {
        std::printf("joint %d: duty %+.4f  encoder edges driven %lld\n", j, bridge_duty(board, j),
                    static_cast<long long>(board.quadrature_count(j)));
      }
    }
    std::fflush(stdout);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stride_simavr_host: %s\n", e.what());
    return 2;
  }
}
