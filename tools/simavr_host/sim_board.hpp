// A simulated Arduino for firmware-in-the-loop tests: the real firmware ELF in simavr
// (cycle-accurate), its UART0 bridged to a pseudo-terminal, quadrature signals driven onto encoder
// pins, pin changes and cycle markers recorded.
//
// The pty bridge is our own, single-threaded, instead of simavrparts' uart_pty: uart_pty moves
// bytes in a second thread that cannot be stopped cleanly (uart_pty_stop() hangs in pthread_join
// once a signal handler is installed, and without one its pthread_kill(SIGINT) ends the whole
// process; toolchain-notes §4), which rules it out for a library that tests construct and destroy
// several times per process. Here the pty master is polled from the simulation loop itself, so
// the simulated AVR is only ever touched by one thread and every byte gets an exact cycle stamp.
//
// Cycle markers: the firmware writes a phase id to GPIOR0 (one `out` instruction, 1 cycle) at the
// start of a phase and id | 0x80 at its end; SimBoard accumulates the cycles in between per id.
// GPIOR1 marks UART RX ISR entries (any value), used to bound the receive latency.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace stride::simavr {

struct SimBoardOptions {
  std::string elf_path;
  std::string mmcu = "atmega2560";
  uint32_t frequency_hz = 16000000;
  /// Where to put a symlink to the pty's slave side ("" = none).
  std::string uart_link;
  /// Throttle the simulation to wall-clock time (the firmware's 1 ms tick = 1 ms on the host).
  bool realtime = false;
  /// UART line rate the bridge paces host → firmware bytes at (8N1: 10 bits per byte).
  uint32_t uart_baud = 1000000;
  /// Keep every UART byte, RX ISR entry and watched pin edge (tests); off for long CLI runs.
  bool log_bytes = true;
};

/// min / max / sum over the completed phases of one marker id (in CPU cycles).
struct MarkerStats {
  uint64_t count = 0;
  uint64_t min_cycles = UINT64_MAX;
  uint64_t max_cycles = 0;
  uint64_t sum_cycles = 0;
  uint64_t last_cycles = 0;
  double mean() const { return count ? static_cast<double>(sum_cycles) / count : 0.0; }
};

struct TimedByte {
  uint64_t cycle;
  uint8_t value;
};

struct PinEdge {
  uint64_t cycle;
  uint8_t level;
};

/// One simulated port pin, e.g. {'E', 4}.
struct Pin {
  char port;
  uint8_t bit;
};

class SimBoard {
 public:
  /// Loads the ELF and starts the pty. Throws std::runtime_error naming what failed.
  explicit SimBoard(const SimBoardOptions& options);
  ~SimBoard();
  SimBoard(const SimBoard&) = delete;
  SimBoard& operator=(const SimBoard&) = delete;

  /// Path of the pty slave the host side opens (e.g. /dev/pts/7).
  const std::string& pty_path() const;
  uint64_t cycle() const;
  uint32_t frequency_hz() const;
  double sim_time_s() const;

  /// Runs n CPU cycles (pumping the pty as it goes). False if the AVR crashed or stopped.
  bool run_cycles(uint64_t n);
  bool run_ms(double ms);

  /// Drives a quadrature signal on (a, b) at counts_per_s 4x counts per second (sign: direction;
  /// + is the order the firmware counts up: AB 00 -> 01 -> 11 -> 10). 0 stops it.
  void set_quadrature(int channel, Pin a, Pin b, double counts_per_s);
  /// Edges driven so far on that channel, signed (= the count a correct 4x decoder shows).
  int64_t quadrature_count(int channel) const;
  void set_pin_input(Pin pin, bool level);

  /// Output latch / direction / input of a port (PORTx, DDRx, PINx).
  uint8_t port_reg(char port) const;
  uint8_t ddr_reg(char port) const;
  /// Raw data-space byte / little-endian 16-bit word at a data address (e.g. OCR4B = 0xAA).
  uint8_t data8(uint16_t addr) const;
  uint16_t data16(uint16_t addr) const;

  /// Records every change of this pin's output level (e.g. DShot lines).
  void watch_pin(Pin pin);
  const std::vector<PinEdge>& pin_edges(Pin pin) const;
  void clear_pin_edges();

  const MarkerStats& marker(uint8_t id) const;
  void reset_markers();
  /// Cycle stamps of GPIOR1 writes (the firmware's RX ISR entries).
  const std::vector<uint64_t>& rx_isr_cycles() const;

  /// Every byte the firmware sent / that the bridge delivered to it, with its cycle.
  const std::vector<TimedByte>& tx_bytes() const;
  const std::vector<TimedByte>& rx_bytes() const;
  void clear_byte_logs();
  /// Cycles per byte on the line (10 bits at uart_baud).
  uint64_t byte_cycles() const;

  /// Host → firmware bytes injected without the pty (same pacing and logging).
  void inject_rx(const uint8_t* data, size_t n);
  /// Cycle profile: every instruction's cycles are added to its function (flat, self time; an
  /// interrupt's entry counts to the interrupted instruction). Functions from avr-nm's symbol
  /// table of the ELF; empty if avr-nm is not installed.
  void enable_profile(bool on);
  struct ProfileEntry {
    std::string function;
    uint64_t cycles;
  };
  /// Functions by descending cycles since enable_profile(true).
  std::vector<ProfileEntry> profile() const;
  /// Host → firmware bytes waiting in the bridge (read from the pty, not yet on the line).
  size_t rx_pending() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace stride::simavr
