// STRIDE disturbance rig: Arduino Uno (ATmega328P, 16 MHz), avr-libc only. Two ESCs on DShot300,
// bit-banged (docs/firmware.md "Propeller firmware"), commands over the wire protocol on UART0 at
// 250 kbaud.
//
// Why 250 kbaud: a DShot frame to both ESCs holds interrupts off for ~53 us (16 bits of 53 cycles,
// cycle-counted). At 250 kbaud a byte takes 40 us, so at most two bytes complete inside that
// window and the USART's two-byte receive FIFO holds them: no overrun however the host streams
// (at 1 Mbaud five bytes would arrive and three would be lost). tests/simavr proves it.
//
// Pins: ESC 0 (horizontal propeller) signal on D8 = PB0, ESC 1 (vertical) on D9 = PB1.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>
#include <util/atomic.h>

#include "markers.h"
#include "propeller.h"
#include "ring_buffer.h"

namespace fw = stride::firmware;
namespace proto = stride::protocol;

namespace {

const uint8_t kEsc0 = _BV(PB0);
const uint8_t kEsc1 = _BV(PB1);
/// Telemetry every this many 1 ms ticks (18-byte payload: 27 bytes = 1.1 ms of the link).
const uint8_t kTelemetryEveryTicks = 10;

fw::ByteRing g_rx;
volatile uint8_t g_rx_overflow;
uint8_t g_tx[proto::kMaxFrameBytes];
volatile uint8_t g_tx_len;
volatile uint8_t g_tx_pos;
volatile uint32_t g_tick;

void uart_init() {
  UBRR0 = static_cast<uint16_t>(F_CPU / 8UL / 250000UL - 1UL);  // 7: exact at 16 MHz with U2X
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(RXCIE0) | _BV(RXEN0) | _BV(TXEN0);
}

// Timer1 CTC, prescaler 8 (0.5 us per count), 1 kHz tick.
void tick_init() {
  OCR1A = static_cast<uint16_t>(F_CPU / 8UL / 1000UL - 1UL);
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11);
  TIMSK1 = _BV(OCIE1A);
}

/// Sends one DShot300 frame on both ESC pins at once, interrupts off. Each bit is 53 cycles
/// (3.3125 us, 302 kbit/s, -0.6 %): all pins high at t = 0, '0' channels low at t = 20 (1.25 us),
/// all low at t = 40 (2.5 us). Cycle counts are in the comments; tests/simavr measures them.
void dshot_send(uint16_t frame0, uint16_t frame1) {
  uint8_t mid[16];
  uint8_t n = 16;
  uint8_t tmp;
  // Only the main loop writes PORTB, so its other bits cannot change before the frame ends.
  const uint8_t low = static_cast<uint8_t>(PORTB & ~(kEsc0 | kEsc1));
  const uint8_t high = static_cast<uint8_t>(low | kEsc0 | kEsc1);
  fw::dshot_mid_values(frame0, kEsc0, frame1, kEsc1, low, mid);
  STRIDE_FW_MARK_BEGIN(fw::kMarkDshot);
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    const uint8_t* p = mid;
    uint8_t m;
    asm volatile(
        "1: out %[port], %[high]   \n\t"  // t=0  (1)
        "   ld %[m], %a[p]+        \n\t"  // t=1  (2)
        "   ldi %[tmp], 5          \n\t"  // t=3  15 cycles: ldi + 5 x (dec, brne) - 1
        "2: dec %[tmp]             \n\t"
        "   brne 2b                \n\t"
        "   nop                    \n\t"  // t=18
        "   nop                    \n\t"  // t=19
        "   out %[port], %[m]      \n\t"  // t=20 (1): '0' channels fall
        "   ldi %[tmp], 6          \n\t"  // t=21 18 cycles
        "3: dec %[tmp]             \n\t"
        "   brne 3b                \n\t"
        "   nop                    \n\t"  // t=39
        "   out %[port], %[low]    \n\t"  // t=40 (1): '1' channels fall
        "   ldi %[tmp], 3          \n\t"  // t=41 9 cycles
        "4: dec %[tmp]             \n\t"
        "   brne 4b                \n\t"
        "   dec %[n]               \n\t"  // t=50 (1)
        "   brne 1b                \n\t"  // t=51 (2 taken) -> t=53
        : [p] "+e"(p), [n] "+r"(n), [tmp] "=&d"(tmp), [m] "=&r"(m)
        : [port] "I"(_SFR_IO_ADDR(PORTB)), [high] "r"(high), [low] "r"(low)
        : "memory");
  }
  STRIDE_FW_MARK_END(fw::kMarkDshot);
}

inline void uart_start_tx(uint8_t len) {
  g_tx_pos = 0;
  g_tx_len = len;
  UCSR0B |= _BV(UDRIE0);
}

proto::Decoder g_decoder;
fw::PropellerController g_ctl;

}  // namespace

ISR(TIMER1_COMPA_vect) { g_tick = g_tick + 1u; }

ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const uint8_t byte = UDR0;
  GPIOR1 = byte;  // marks the read for simavr (RX latency bound)
  if ((status & _BV(DOR0)) || !fw::ring_push(g_rx, byte)) g_rx_overflow = 1;
}

ISR(USART_UDRE_vect) {
  const uint8_t pos = g_tx_pos;
  UDR0 = g_tx[pos];
  if (pos + 1u >= g_tx_len) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    g_tx_len = 0;
  } else {
    g_tx_pos = static_cast<uint8_t>(pos + 1u);
  }
}

uint8_t g_reset_cause __attribute__((section(".noinit")));
extern "C" void early_wdt_off() __attribute__((naked, used, section(".init3")));
extern "C" void early_wdt_off() {
  g_reset_cause = MCUSR;
  MCUSR = 0;
  wdt_disable();
}

int main() {
  // ESC lines low (idle) from the start; ESCs see no pulses until the first (zero) frame.
  PORTB &= static_cast<uint8_t>(~(kEsc0 | kEsc1));
  DDRB |= kEsc0 | kEsc1;
  uart_init();
  tick_init();
  fw::propeller_init(g_ctl);
  proto::decoder_reset(g_decoder);
  wdt_enable(WDTO_15MS);
  sei();

  uint32_t last_tick = 0;
  uint16_t seq = 0;
  uint16_t dshot_frames = 0;
  uint16_t loop_time_us = 0;
  uint8_t telemetry_in = kTelemetryEveryTicks;
  for (;;) {
    uint32_t tick;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { tick = g_tick; }
    if (tick == last_tick) {
      uint8_t byte;
      if (fw::ring_pop(g_rx, byte) &&
          proto::decoder_push(g_decoder, byte) == proto::kDecodeAccepted) {
        fw::propeller_handle(g_ctl, g_decoder.msg, tick);
      }
      continue;
    }
    STRIDE_FW_MARK_BEGIN(fw::kMarkPropCycle);
    const float dt_s = static_cast<float>(tick - last_tick) * 1e-3f;
    last_tick = tick;
    fw::propeller_tick(g_ctl, tick, dt_s);
    // Disarmed or failsafe: throttle 0 (motor stop) keeps the ESCs armed-but-still, as they need.
    const uint16_t f0 = fw::dshot_frame(g_ctl.throttle[0], false);
    const uint16_t f1 = fw::dshot_frame(g_ctl.throttle[1], false);
    dshot_send(f0, f1);
    ++dshot_frames;

    if (--telemetry_in == 0 && g_tx_len == 0) {
      telemetry_in = kTelemetryEveryTicks;
      uint16_t extra = 0;
      if (g_rx_overflow) extra |= proto::kPropRxOverflow;
      g_rx_overflow = 0;
      proto::PropellerTelemetryMsg t;
      fw::propeller_telemetry(g_ctl, static_cast<uint16_t>(proto::rejected_total(g_decoder.stats)),
                              dshot_frames, loop_time_us, extra, t);
      const uint16_t n = proto::encode_propeller_telemetry(t, seq++, g_tx, sizeof g_tx);
      uart_start_tx(static_cast<uint8_t>(n));
    } else if (telemetry_in == 0) {
      telemetry_in = 1;  // previous frame still going out: next tick
    }
    uint16_t tcnt;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { tcnt = TCNT1; }
    loop_time_us = static_cast<uint16_t>(tcnt / 2u);
    STRIDE_FW_MARK_END(fw::kMarkPropCycle);
    wdt_reset();
  }
}
