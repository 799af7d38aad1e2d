#include "sim_board.hpp"

#include <fcntl.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>

extern "C" {
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_interrupts.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>
}

namespace stride::simavr {
namespace {

// Data-space addresses of the general-purpose I/O registers (same on the ATmega2560 and 328P).
constexpr uint16_t kGpior0 = 0x3E;
constexpr uint16_t kGpior1 = 0x4A;
// PINx / DDRx / PORTx data addresses (ATmega2560 and 328P share A..G's layout; H..L are in
// extended I/O on the 2560).
int port_base(char port) {
  switch (port) {
    case 'A':
      return 0x20;
    case 'B':
      return 0x23;
    case 'C':
      return 0x26;
    case 'D':
      return 0x29;
    case 'E':
      return 0x2C;
    case 'F':
      return 0x2F;
    case 'G':
      return 0x32;
    case 'H':
      return 0x100;
    case 'J':
      return 0x103;
    case 'K':
      return 0x106;
    case 'L':
      return 0x109;
    default:
      return -1;
  }
}

double wall_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void no_sleep(avr_t*, avr_cycle_count_t) {}

// ---- Pin-change interrupt groups simavr does not deliver --------------------------------------
//
// simavr 1.6's ATmega2560 core (cores/sim_mega2560.c) gives only port B a pin-change vector
// (PCINT0: PCICR.PCIE0, PCIFR.PCIF0, PCMSK0). Ports E, J and K are declared without one, so
// PCINT1 (PE0, PJ0..PJ6) and PCINT2 (PK0..PK7) are never raised: no vector 10 or 11 exists in the
// core's interrupt table, and PCIFR/PCICR have no register handlers at all (a firmware's
// write-one-to-clear `PCIFR = _BV(PCIF1)` just stores the 1, which reads as a raised flag). Its
// ioport model could not express PCINT1 anyway: it tests PCMSK bit n for pin n of the port,
// while PCINT1's mask bit 0 is PE0 and bits 1..7 are PJ0..PJ6.
//
// SimBoard adds the missing groups itself, table-driven: a vector registered with the core
// (avr_register_vector), a notify hook on each member pin's IRQ, and handlers on PCICR and PCIFR.
// Behaviour follows the ATmega640/1280/2560 datasheet (Atmel 2549, "External Interrupts":
// PCICR, PCIFR, PCMSK0..2): any logical change of a pin whose PCMSKn bit is set sets PCIFR.PCIFn
// (also while PCICR.PCIEn is clear, and also when the pin is an output); with PCIEn and SREG.I
// set the CPU takes the vector, which clears the flag; writing a 1 to PCIFn clears the
// flag and withdraws the request; setting PCIEn while PCIFn is set requests the interrupt. A
// group is added only when the core has no vector of that number, so a simavr that provides it
// keeps its own, and other ports and register bits (PCINT0, PCIF0) behave exactly as before.
constexpr uint16_t kPcicr = 0x68;  // data-space addresses (datasheet register summary)
constexpr uint16_t kPcifr = 0x3B;

struct PcintPinSpec {
  char port;
  uint8_t bit;
  uint8_t mask_bit;  // bit in PCMSKn
};

struct PcintGroupSpec {
  uint8_t vector;  // vector number as avr-libc and simavr count (reset = 0): PCINT1_vect = 10
  uint8_t index;   // n of PCIEn / PCIFn / PCMSKn
  uint16_t pcmsk;  // data address of PCMSKn
  std::array<PcintPinSpec, 8> pins;
};

// ATmega640/1280/2560 (100-pin): PCINT8 = PE0, PCINT15:9 = PJ6:0, PCINT23:16 = PK7:0.
constexpr std::array<PcintGroupSpec, 2> kMega2560Pcint = {{
    {10,
     1,
     0x6C,
     {{{'E', 0, 0},
       {'J', 0, 1},
       {'J', 1, 2},
       {'J', 2, 3},
       {'J', 3, 4},
       {'J', 4, 5},
       {'J', 5, 6},
       {'J', 6, 7}}}},
    {11,
     2,
     0x6D,
     {{{'K', 0, 0},
       {'K', 1, 1},
       {'K', 2, 2},
       {'K', 3, 3},
       {'K', 4, 4},
       {'K', 5, 5},
       {'K', 6, 6},
       {'K', 7, 7}}}},
}};

const PcintGroupSpec* pcint_table(const std::string& mmcu, size_t* n) {
  if (mmcu == "atmega2560" || mmcu == "atmega1280") {  // simavr 1.6: both lack them
    *n = kMega2560Pcint.size();
    return kMega2560Pcint.data();
  }
  *n = 0;
  return nullptr;
}

avr_regbit_t regbit(uint16_t reg, uint8_t bit) {
  avr_regbit_t r{};
  r.reg = reg;
  r.bit = bit;
  r.mask = 1;
  return r;
}

struct PcintGroup {
  avr_t* avr = nullptr;
  const PcintGroupSpec* spec = nullptr;
  avr_int_vector_t vector{};  // registered with the core: must not move
};

struct PcintPinHook {
  PcintGroup* group;
  uint8_t mask_bit;
  uint8_t level;  // last level raised on the pin's IRQ = its PINx bit
};

}  // namespace

struct Quadrature {
  SimBoard::Impl* board = nullptr;
  Pin a{}, b{};
  double counts_per_s = 0.0;
  int64_t count = 0;
  uint8_t phase = 0;  // index into the Gray sequence 00, 01, 11, 10
  bool scheduled = false;
  bool started = false;
};

struct SimBoard::Impl {
  SimBoardOptions opt;
  elf_firmware_t fw{};
  avr_t* avr = nullptr;
  int master = -1;
  int slave = -1;
  std::string pty;
  bool xon = true;
  std::deque<uint8_t> rx_pending;
  std::vector<uint8_t> tx_pending;
  std::vector<TimedByte> tx_log, rx_log;
  std::array<MarkerStats, 128> markers{};
  std::array<uint64_t, 128> marker_start{};
  std::vector<uint64_t> rx_isr;
  std::map<int, std::vector<PinEdge>> edges;
  std::array<Quadrature, 8> quad{};
  uint64_t byte_cycles = 160;
  uint64_t next_pump = 0;
  double wall_start = -1.0;
  bool profiling = false;
  std::vector<uint64_t> pc_cycles;  // per flash word
  uint64_t cycle_start = 0;
  std::vector<std::unique_ptr<PcintGroup>> pcint_groups;
  std::vector<std::unique_ptr<PcintPinHook>> pcint_hooks;

  static int pin_key(Pin p) { return (p.port << 8) | p.bit; }

  avr_irq_t* pin_irq(Pin p) {
    avr_irq_t* irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(p.port), p.bit);
    if (!irq)
      throw std::runtime_error(std::string("simavr: no port ") + p.port + " on " + opt.mmcu);
    return irq;
  }

  void pump() {
    uint8_t buf[256];
    for (;;) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) break;
      rx_pending.insert(rx_pending.end(), buf, buf + n);
    }
    if (!tx_pending.empty()) {
      const ssize_t n = ::write(master, tx_pending.data(), tx_pending.size());
      if (n > 0) {
        tx_pending.erase(tx_pending.begin(), tx_pending.begin() + n);
      } else if (n < 0 && errno == EAGAIN && tx_pending.size() > 4096) {
        tx_pending.clear();  // nobody reads the port: a real line drops the bytes too
      }
    }
  }

  void throttle() {
    if (!opt.realtime) return;
    if (wall_start < 0) {
      wall_start = wall_s();
      cycle_start = avr->cycle;
    }
    const double target =
        wall_start + static_cast<double>(avr->cycle - cycle_start) / opt.frequency_hz;
    const double ahead = target - wall_s();
    if (ahead > 0) {
      timespec ts{};
      ts.tv_sec = static_cast<time_t>(ahead);
      ts.tv_nsec = static_cast<long>((ahead - static_cast<double>(ts.tv_sec)) * 1e9);
      nanosleep(&ts, nullptr);
    }
  }

  // ---- simavr callbacks ----
  static void on_tx(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<Impl*>(param);
    const auto byte = static_cast<uint8_t>(value);
    if (self->opt.log_bytes) self->tx_log.push_back({self->avr->cycle, byte});
    self->tx_pending.push_back(byte);
  }
  static void on_xon(avr_irq_t*, uint32_t, void* param) { static_cast<Impl*>(param)->xon = true; }
  static void on_xoff(avr_irq_t*, uint32_t, void* param) { static_cast<Impl*>(param)->xon = false; }
  // One host byte per line byte time, like a UART transmitting back to back.
  static avr_cycle_count_t rx_timer(avr_t* avr, avr_cycle_count_t when, void* param) {
    auto* self = static_cast<Impl*>(param);
    if (!self->rx_pending.empty() && self->xon) {
      const uint8_t byte = self->rx_pending.front();
      self->rx_pending.pop_front();
      if (self->opt.log_bytes) self->rx_log.push_back({avr->cycle, byte});
      avr_raise_irq(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), byte);
    }
    return when + self->byte_cycles;
  }
  static void on_gpior0(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* self = static_cast<Impl*>(param);
    avr->data[addr] = v;
    const uint8_t id = v & 0x7F;
    if (v & 0x80) {
      MarkerStats& m = self->markers[id];
      const uint64_t d = avr->cycle - self->marker_start[id];
      ++m.count;
      m.sum_cycles += d;
      m.last_cycles = d;
      if (d < m.min_cycles) m.min_cycles = d;
      if (d > m.max_cycles) m.max_cycles = d;
    } else {
      self->marker_start[id] = avr->cycle;
    }
  }
  static void on_gpior1(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    avr->data[addr] = v;
    auto* self = static_cast<Impl*>(param);
    if (self->opt.log_bytes) self->rx_isr.push_back(avr->cycle);
  }
  struct PinWatch {
    Impl* self;
    int key;
  };
  std::vector<std::unique_ptr<PinWatch>> watches;
  static void on_pin(avr_irq_t*, uint32_t value, void* param) {
    auto* w = static_cast<PinWatch*>(param);
    auto& v = w->self->edges[w->key];
    const auto level = static_cast<uint8_t>(value ? 1 : 0);
    if (v.empty() || v.back().level != level) v.push_back({w->self->avr->cycle, level});
  }
  // ---- pin-change groups simavr lacks (see kMega2560Pcint) ----
  static void on_pcint_pin(avr_irq_t*, uint32_t value, void* param) {
    auto* h = static_cast<PcintPinHook*>(param);
    const auto level = static_cast<uint8_t>((value & 0xFFu) ? 1 : 0);
    if (level == h->level) return;
    h->level = level;
    avr_t* avr = h->group->avr;
    // Sets PCIFn always; requests the vector only while PCIEn is set (simavr checks `enable`).
    if (avr->data[h->group->spec->pcmsk] & (1u << h->mask_bit)) {
      avr_raise_interrupt(avr, &h->group->vector);
    }
  }
  static void on_pcicr(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* self = static_cast<Impl*>(param);
    avr->data[addr] = v;
    for (auto& g : self->pcint_groups) {
      const uint8_t bit = static_cast<uint8_t>(1u << g->spec->index);
      // A flag raised while the group was disabled is requested once it is enabled.
      if ((v & bit) && (avr->data[kPcifr] & bit) && !g->vector.pending) {
        avr_raise_interrupt(avr, &g->vector);
      }
    }
  }
  static void on_pcifr(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* self = static_cast<Impl*>(param);
    uint8_t ours = 0;
    for (auto& g : self->pcint_groups) ours |= static_cast<uint8_t>(1u << g->spec->index);
    // Bits of other groups keep simavr's plain store; ours are write-one-to-clear.
    avr->data[addr] = static_cast<uint8_t>((v & ~ours) | (avr->data[addr] & ours & ~v));
    for (auto& g : self->pcint_groups) {
      if (v & (1u << g->spec->index)) avr_clear_interrupt(avr, &g->vector);
    }
  }
  void install_missing_pcint_groups() {
    size_t n = 0;
    const PcintGroupSpec* table = pcint_table(opt.mmcu, &n);
    for (size_t i = 0; i < n; ++i) {
      const PcintGroupSpec& spec = table[i];
      if (avr_get_interrupt_irq(avr, spec.vector)) continue;  // the core has it
      auto g = std::make_unique<PcintGroup>();
      g->avr = avr;
      g->spec = &spec;
      g->vector.vector = spec.vector;
      g->vector.enable = regbit(kPcicr, spec.index);
      g->vector.raised = regbit(kPcifr, spec.index);
      avr_register_vector(avr, &g->vector);
      for (const PcintPinSpec& p : spec.pins) {
        auto h = std::make_unique<PcintPinHook>();
        h->group = g.get();
        h->mask_bit = p.mask_bit;
        avr_irq_t* irq = pin_irq({p.port, p.bit});
        h->level = static_cast<uint8_t>((irq->value & 0xFFu) ? 1 : 0);
        avr_irq_register_notify(irq, &Impl::on_pcint_pin, h.get());
        pcint_hooks.push_back(std::move(h));
      }
      pcint_groups.push_back(std::move(g));
    }
    if (!pcint_groups.empty()) {
      avr_register_io_write(avr, kPcicr, &Impl::on_pcicr, this);
      avr_register_io_write(avr, kPcifr, &Impl::on_pcifr, this);
    }
  }
  static avr_cycle_count_t quad_timer(avr_t* avr, avr_cycle_count_t when, void* param) {
    auto* q = static_cast<Quadrature*>(param);
    if (q->counts_per_s == 0.0) {
      q->scheduled = false;
      return 0;
    }
    const bool up = q->counts_per_s > 0;
    q->phase = static_cast<uint8_t>((q->phase + (up ? 1 : 3)) & 3u);
    q->count += up ? 1 : -1;
    static const uint8_t kGray[4] = {0b00, 0b01, 0b11, 0b10};
    const uint8_t s = kGray[q->phase];
    avr_raise_irq(q->board->pin_irq(q->a), (s >> 1) & 1u);
    avr_raise_irq(q->board->pin_irq(q->b), s & 1u);
    const double period = avr->frequency / std::fabs(q->counts_per_s);
    return when + static_cast<avr_cycle_count_t>(period < 1.0 ? 1.0 : period);
  }
};

SimBoard::SimBoard(const SimBoardOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = options;
  if (elf_read_firmware(options.elf_path.c_str(), &s.fw) != 0) {
    throw std::runtime_error("simavr: cannot read firmware ELF '" + options.elf_path + "'");
  }
  // Our ELFs carry no .mmcu section: name the part and clock here.
  std::snprintf(s.fw.mmcu, sizeof s.fw.mmcu, "%s", options.mmcu.c_str());
  s.fw.frequency = options.frequency_hz;
  s.avr = avr_make_mcu_by_name(s.fw.mmcu);
  if (!s.avr) throw std::runtime_error("simavr: unknown MCU '" + options.mmcu + "'");
  avr_init(s.avr);
  s.avr->log = 0;
  avr_load_firmware(s.avr, &s.fw);
  s.avr->frequency = options.frequency_hz;
  if (!options.realtime) s.avr->sleep = no_sleep;

  // UART0: no console echo; our bridge on its IRQs.
  uint32_t flags = 0;
  avr_ioctl(s.avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO);
  avr_ioctl(s.avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(s.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          &Impl::on_tx, &s);
  avr_irq_register_notify(avr_io_getirq(s.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                          &Impl::on_xon, &s);
  avr_irq_register_notify(avr_io_getirq(s.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                          &Impl::on_xoff, &s);
  s.byte_cycles = static_cast<uint64_t>(
      std::llround(10.0 * options.frequency_hz / static_cast<double>(options.uart_baud)));
  avr_cycle_timer_register(s.avr, s.byte_cycles, &Impl::rx_timer, &s);
  avr_register_io_write(s.avr, kGpior0, &Impl::on_gpior0, &s);
  avr_register_io_write(s.avr, kGpior1, &Impl::on_gpior1, &s);
  for (auto& q : s.quad) q.board = &s;
  s.install_missing_pcint_groups();

  s.master = posix_openpt(O_RDWR | O_NOCTTY);
  if (s.master < 0 || grantpt(s.master) != 0 || unlockpt(s.master) != 0) {
    throw std::runtime_error(std::string("simavr: cannot create a pty: ") + std::strerror(errno));
  }
  s.pty = ptsname(s.master);
  // Holding the slave open keeps its raw termios and lets hosts close and reopen the port
  // (the master would read EIO once the last slave fd closes).
  s.slave = ::open(s.pty.c_str(), O_RDWR | O_NOCTTY);
  if (s.slave < 0) throw std::runtime_error("simavr: cannot open " + s.pty);
  termios t{};
  tcgetattr(s.slave, &t);
  cfmakeraw(&t);
  tcsetattr(s.slave, TCSANOW, &t);
  fcntl(s.master, F_SETFL, fcntl(s.master, F_GETFL) | O_NONBLOCK);
  if (!options.uart_link.empty()) {
    ::unlink(options.uart_link.c_str());
    if (::symlink(s.pty.c_str(), options.uart_link.c_str()) != 0) {
      throw std::runtime_error("simavr: cannot create symlink '" + options.uart_link +
                               "': " + std::strerror(errno));
    }
  }
}

SimBoard::~SimBoard() {
  Impl& s = *impl_;
  if (!s.opt.uart_link.empty()) ::unlink(s.opt.uart_link.c_str());
  if (s.slave >= 0) ::close(s.slave);
  if (s.master >= 0) ::close(s.master);
  if (s.avr) {
    avr_terminate(s.avr);
    std::free(s.avr);
  }
}

const std::string& SimBoard::pty_path() const { return impl_->pty; }
uint64_t SimBoard::cycle() const { return impl_->avr->cycle; }
uint32_t SimBoard::frequency_hz() const { return impl_->opt.frequency_hz; }
double SimBoard::sim_time_s() const {
  return static_cast<double>(impl_->avr->cycle) / impl_->opt.frequency_hz;
}
uint64_t SimBoard::byte_cycles() const { return impl_->byte_cycles; }

bool SimBoard::run_cycles(uint64_t n) {
  Impl& s = *impl_;
  const uint64_t end = s.avr->cycle + n;
  // Poll the pty every 1/8 ms of simulated time: 12 bytes at 1 Mbaud, well inside its buffers.
  const uint64_t pump_every = s.opt.frequency_hz / 8000;
  while (s.avr->cycle < end) {
    if (s.profiling) {
      const uint32_t pc = s.avr->pc / 2;
      const uint64_t c0 = s.avr->cycle;
      const int state = avr_run(s.avr);
      if (pc < s.pc_cycles.size()) s.pc_cycles[pc] += s.avr->cycle - c0;
      if (state == cpu_Done || state == cpu_Crashed) return false;
      if (s.avr->cycle >= s.next_pump) {
        s.pump();
        s.throttle();
        s.next_pump = s.avr->cycle + pump_every;
      }
      continue;
    }
    const int state = avr_run(s.avr);
    if (state == cpu_Done || state == cpu_Crashed) return false;
    if (s.avr->cycle >= s.next_pump) {
      s.pump();
      s.throttle();
      s.next_pump = s.avr->cycle + pump_every;
    }
  }
  return true;
}

bool SimBoard::run_ms(double ms) {
  return run_cycles(static_cast<uint64_t>(ms * 1e-3 * impl_->opt.frequency_hz));
}

void SimBoard::set_quadrature(int channel, Pin a, Pin b, double counts_per_s) {
  Quadrature& q = impl_->quad.at(static_cast<size_t>(channel));
  q.a = a;
  q.b = b;
  q.counts_per_s = counts_per_s;
  if (counts_per_s != 0.0 && !q.scheduled) {
    if (!q.started) {
      // Start from both lines high, the level the firmware's pull-ups give undriven pins. simavr
      // filters a raise to the IRQ's current value (initially 0) even when the pull-up makes the
      // pin read 1, so a 0 -> 1 raise first makes every later level change reach the pin.
      avr_raise_irq(impl_->pin_irq(a), 1);
      avr_raise_irq(impl_->pin_irq(b), 1);
      q.phase = 2;  // AB = 11
      q.started = true;
    }
    q.scheduled = true;
    const double period = impl_->opt.frequency_hz / std::fabs(counts_per_s);
    avr_cycle_timer_register(impl_->avr, static_cast<avr_cycle_count_t>(period), &Impl::quad_timer,
                             &q);
  }
}

int64_t SimBoard::quadrature_count(int channel) const {
  return impl_->quad.at(static_cast<size_t>(channel)).count;
}

void SimBoard::set_pin_input(Pin pin, bool level) {
  avr_irq_t* irq = impl_->pin_irq(pin);
  // simavr drops a raise to the IRQ's current value even when a pull-up makes the pin read
  // otherwise: toggle through the other level so the pin really takes this one.
  avr_raise_irq(irq, level ? 0 : 1);
  avr_raise_irq(irq, level ? 1 : 0);
}

uint8_t SimBoard::port_reg(char port) const {
  const int b = port_base(port);
  return b < 0 ? 0 : impl_->avr->data[b + 2];
}
uint8_t SimBoard::ddr_reg(char port) const {
  const int b = port_base(port);
  return b < 0 ? 0 : impl_->avr->data[b + 1];
}
uint8_t SimBoard::data8(uint16_t addr) const { return impl_->avr->data[addr]; }
uint16_t SimBoard::data16(uint16_t addr) const {
  return static_cast<uint16_t>(impl_->avr->data[addr] | (impl_->avr->data[addr + 1] << 8));
}

void SimBoard::watch_pin(Pin pin) {
  Impl& s = *impl_;
  auto w = std::make_unique<Impl::PinWatch>(Impl::PinWatch{&s, Impl::pin_key(pin)});
  s.edges[w->key];
  avr_irq_register_notify(s.pin_irq(pin), &Impl::on_pin, w.get());
  s.watches.push_back(std::move(w));
}

const std::vector<PinEdge>& SimBoard::pin_edges(Pin pin) const {
  return impl_->edges[Impl::pin_key(pin)];
}
void SimBoard::clear_pin_edges() {
  for (auto& [k, v] : impl_->edges) v.clear();
}

const MarkerStats& SimBoard::marker(uint8_t id) const { return impl_->markers.at(id & 0x7F); }
void SimBoard::reset_markers() { impl_->markers.fill(MarkerStats{}); }
const std::vector<uint64_t>& SimBoard::rx_isr_cycles() const { return impl_->rx_isr; }

const std::vector<TimedByte>& SimBoard::tx_bytes() const { return impl_->tx_log; }
const std::vector<TimedByte>& SimBoard::rx_bytes() const { return impl_->rx_log; }
void SimBoard::clear_byte_logs() {
  impl_->tx_log.clear();
  impl_->rx_log.clear();
  impl_->rx_isr.clear();
}

void SimBoard::enable_profile(bool on) {
  impl_->profiling = on;
  impl_->pc_cycles.assign((impl_->avr->flashend + 1) / 2, 0);
}

std::vector<SimBoard::ProfileEntry> SimBoard::profile() const {
  std::vector<ProfileEntry> out;
  const std::string cmd = "avr-nm -S -C --defined-only '" + impl_->opt.elf_path + "' 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return out;
  char line[512];
  std::vector<bool> covered(impl_->pc_cycles.size(), false);
  uint64_t total = 0;
  for (uint64_t c : impl_->pc_cycles) total += c;
  while (std::fgets(line, sizeof line, f)) {
    unsigned long addr = 0, size = 0;
    char type = 0;
    int used = 0;
    if (std::sscanf(line, "%lx %lx %c %n", &addr, &size, &type, &used) < 3) continue;
    if (type != 'T' && type != 't' && type != 'W' && type != 'w') continue;
    if (addr >= 0x800000) continue;  // data space
    std::string name = line + used;
    while (!name.empty() && (name.back() == '\n' || name.back() == '\r')) name.pop_back();
    uint64_t sum = 0;
    for (unsigned long w = addr / 2; w < (addr + size) / 2 && w < covered.size(); ++w) {
      if (covered[w]) continue;
      covered[w] = true;
      sum += impl_->pc_cycles[w];
    }
    if (sum) out.push_back({name, sum});
  }
  pclose(f);
  uint64_t rest = total;
  for (const auto& e : out) rest -= e.cycles;
  if (rest) out.push_back({"(no symbol: vectors, libc glue)", rest});
  std::sort(out.begin(), out.end(),
            [](const ProfileEntry& a, const ProfileEntry& b) { return a.cycles > b.cycles; });
  return out;
}

size_t SimBoard::rx_pending() const { return impl_->rx_pending.size(); }

void SimBoard::inject_rx(const uint8_t* data, size_t n) {
  impl_->rx_pending.insert(impl_->rx_pending.end(), data, data + n);
}

}  // namespace stride::simavr
