// STRIDE motor controller: Arduino Mega 2560 (ATmega2560, 16 MHz), avr-libc only.
//
// Why no Arduino core: the firmware needs exact control of three timers (20 kHz mode-14 PWM on
// Timer1/Timer4, the 1 ms tick on Timer5) and its own encoder, UART and watchdog ISRs;
// the core would own Timer0, the UART ISRs (64-byte buffers, no overflow reporting) and
// attachInterrupt()'s indirect calls, and Debian's arduino-core-avr 1.8.7 does not even compile
// with avr-gcc 5.4 without -DDECIMAL_DIG=__DECIMAL_DIG__. Registers are used directly instead.
//
// Data flow (docs/firmware.md): UART0 RX ISR -> ring buffer -> protocol Decoder (main loop) ->
// Controller; Timer5 tick ISR (1 ms) samples the encoder counts -> every kTicksPerCycle
// ticks (1 kHz by default, controller.h) the main loop runs one control cycle (estimator -> servo
// -> bridge commands) -> PWM registers and INA/INB -> one Telemetry frame, sent by the UDRE ISR.
// Pins: docs/wiring.md (the upstream robot's wiring).
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>
#include <util/atomic.h>

// clang-format off
// First: it supplies the decoder's CRC (STRIDE_PROTOCOL_CRC16_BLOCK) before protocol/decoder.h.
#include "crc16_avr.h"
#include "controller.h"
// clang-format on
#include "quadrature.h"
#include "ring_buffer.h"

#ifndef F_CPU
#error "F_CPU must be defined (16000000UL)"
#endif
#ifndef STRIDE_FW_BUS_SENSE
#define STRIDE_FW_BUS_SENSE 0  // 1: bus voltage from ADC0 through a divider (docs/wiring.md)
#endif
#ifndef STRIDE_FW_BUS_DIVIDER
#define STRIDE_FW_BUS_DIVIDER 4.0f  // bus / ADC0 pin voltage, e.g. 30 k over 10 k
#endif

namespace fw = stride::firmware;
namespace proto = stride::protocol;

namespace {

// ---- Pins (docs/wiring.md). Joint order: right hip, right knee, left hip, left knee. ------------
// PWM: j0 pin 7 = PH4 OC4B, j1 pin 8 = PH5 OC4C, j2 pin 11 = PB5 OC1A, j3 pin 12 = PB6 OC1B.
// INA: j0 28 = PA6, j1 31 = PC6, j2 33 = PC4, j3 34 = PC3.
// INB: j0 29 = PA7, j1 30 = PC7, j2 32 = PC5, j3 35 = PC2.
// Encoder A / B: j0 2 = PE4 INT4 / 3 = PE5 INT5; j1 18 = PD3 INT3 / 19 = PD2 INT2;
//                j2 20 = PD1 INT1 / 14 = PJ1 PCINT10; j3 21 = PD0 INT0 / 15 = PJ0 PCINT9.

volatile uint16_t* const kOcr[fw::kJoints] = {&OCR4B, &OCR4C, &OCR1A, &OCR1B};

/// Drives INA/INB of joint j: dir +1 -> INA = 1, INB = 0; -1 -> 0, 1; 0 -> both 0 (brake).
inline void set_direction(uint8_t j, int8_t dir) {
  const bool ina = dir > 0;
  const bool inb = dir < 0;
  switch (j) {
    case 0:
      PORTA = static_cast<uint8_t>((PORTA & ~(_BV(PA6) | _BV(PA7))) | (ina ? _BV(PA6) : 0) |
                                   (inb ? _BV(PA7) : 0));
      break;
    case 1:
      PORTC = static_cast<uint8_t>((PORTC & ~(_BV(PC6) | _BV(PC7))) | (ina ? _BV(PC6) : 0) |
                                   (inb ? _BV(PC7) : 0));
      break;
    case 2:
      PORTC = static_cast<uint8_t>((PORTC & ~(_BV(PC4) | _BV(PC5))) | (ina ? _BV(PC4) : 0) |
                                   (inb ? _BV(PC5) : 0));
      break;
    default:
      PORTC = static_cast<uint8_t>((PORTC & ~(_BV(PC3) | _BV(PC2))) | (ina ? _BV(PC3) : 0) |
                                   (inb ? _BV(PC2) : 0));
      break;
  }
}

inline void apply_bridge(uint8_t j, const fw::BridgeCommand& c) {
  // Direction first when braking, PWM first when driving: either way the bridge passes through
  // a brake state, never through full drive in the wrong direction. OCR writes are
  // double-buffered by the timer (take effect at BOTTOM), so no glitch pulse.
  if (c.direction == 0) set_direction(j, 0);
  *kOcr[j] = fw::pwm_compare_value(c.high_clocks);
  if (c.direction != 0) set_direction(j, c.direction);
}

/// The very first thing after reset: INA = INB = 0 and PWM high = brake (pwm_duty.h), so the
/// bridges leave their reset state (inputs floating) within microseconds.
void outputs_init() {
  DDRA |= _BV(PA6) | _BV(PA7);
  DDRC |= _BV(PC2) | _BV(PC3) | _BV(PC4) | _BV(PC5) | _BV(PC6) | _BV(PC7);
  for (uint8_t j = 0; j < fw::kJoints; ++j) set_direction(j, 0);
  // Timer1 and Timer4: fast PWM mode 14 (WGM 1110, TOP = ICR), non-inverting OCnB/OCnC resp.
  // OCnA/OCnB, prescaler 1: 16 MHz / (ICR + 1) = 20 kHz. Brake duty (OCR = TOP) before connecting.
  ICR1 = fw::kPwmTop;
  ICR4 = fw::kPwmTop;
  for (uint8_t j = 0; j < fw::kJoints; ++j) *kOcr[j] = fw::kPwmTop;
  TCCR1A = _BV(COM1A1) | _BV(COM1B1) | _BV(WGM11);
  TCCR1B = _BV(WGM13) | _BV(WGM12) | _BV(CS10);
  TCCR4A = _BV(COM4B1) | _BV(COM4C1) | _BV(WGM41);
  TCCR4B = _BV(WGM43) | _BV(WGM42) | _BV(CS40);
  DDRB |= _BV(PB5) | _BV(PB6);
  DDRH |= _BV(PH4) | _BV(PH5);
}

// ---- Encoders ----------------------------------------------------------------------------------

fw::QuadratureDecoder g_enc[fw::kJoints];  // written by the encoder ISRs only
int32_t g_sample[fw::kJoints];             // counts at the last tick (tick ISR writes)
volatile uint32_t g_tick;                  // control ticks (ms) since reset

inline uint8_t enc0_state() {
  const uint8_t e = PINE;
  return fw::quadrature_state(e & _BV(PE4), e & _BV(PE5));
}
inline uint8_t enc1_state() {
  const uint8_t d = PIND;
  return fw::quadrature_state(d & _BV(PD3), d & _BV(PD2));
}
inline uint8_t enc2_state() { return fw::quadrature_state(PIND & _BV(PD1), PINJ & _BV(PJ1)); }
inline uint8_t enc3_state() { return fw::quadrature_state(PIND & _BV(PD0), PINJ & _BV(PJ0)); }

void encoders_init() {
  // Inputs with pull-ups (harmless with push-pull encoder outputs, needed with open collector).
  DDRE &= static_cast<uint8_t>(~(_BV(PE4) | _BV(PE5)));
  PORTE |= _BV(PE4) | _BV(PE5);
  DDRD &= static_cast<uint8_t>(~(_BV(PD0) | _BV(PD1) | _BV(PD2) | _BV(PD3)));
  PORTD |= _BV(PD0) | _BV(PD1) | _BV(PD2) | _BV(PD3);
  DDRJ &= static_cast<uint8_t>(~(_BV(PJ0) | _BV(PJ1)));
  PORTJ |= _BV(PJ0) | _BV(PJ1);
  fw::quadrature_reset(g_enc[0], enc0_state());
  fw::quadrature_reset(g_enc[1], enc1_state());
  fw::quadrature_reset(g_enc[2], enc2_state());
  fw::quadrature_reset(g_enc[3], enc3_state());
  // INT0..INT5 on any logical change (ISCn = 01), PCINT9/10 (PJ0/PJ1) on pin change: every edge
  // of every channel interrupts, which 4x decoding needs.
  EICRA = _BV(ISC00) | _BV(ISC10) | _BV(ISC20) | _BV(ISC30);
  EICRB = _BV(ISC40) | _BV(ISC50);
  EIFR = 0x3F;
  EIMSK = _BV(INT0) | _BV(INT1) | _BV(INT2) | _BV(INT3) | _BV(INT4) | _BV(INT5);
  PCMSK1 = _BV(PCINT9) | _BV(PCINT10);
  PCIFR = _BV(PCIF1);
  PCICR = _BV(PCIE1);
}

// ---- 1 ms tick: Timer5 CTC, prescaler 8 (0.5 us per count), OCR5A = 1999 -> 1 kHz --------------

const uint16_t kTickCounts = static_cast<uint16_t>(F_CPU / 8UL / 1000UL);

void tick_init() {
  OCR5A = kTickCounts - 1u;
  TCCR5A = 0;
  TCCR5B = _BV(WGM52) | _BV(CS51);
  TIMSK5 = _BV(OCIE5A);
}

// ---- UART0: 1 Mbaud 8N1, U2X, UBRR = F_CPU / (8 * 1e6) - 1 = 1 (exact at 16 MHz)
// ------------------

// Both UART buffers start on a 256-byte boundary: the hand-written ISRs below then address a slot
// by loading the index into ZL and the buffer's high byte into ZH, with no 16-bit add.
fw::ByteRing g_rx __attribute__((aligned(256)));
volatile uint8_t g_rx_overflow;  // ring full or hardware overrun since last telemetry
uint8_t g_tx[proto::kMaxFrameBytes] __attribute__((aligned(256)));
volatile uint8_t g_tx_len;  // bytes of the frame in g_tx; 0 = idle
volatile uint8_t g_tx_pos;

void uart_init() {
  // U2X before UBRR: the order does not matter to the hardware, but simavr derives its byte time
  // when UBRR is written and ignores a later U2X (it then paced the line at 22 us per byte, half
  // the real rate).
  UCSR0A = _BV(U2X0);
  UBRR0 = static_cast<uint16_t>(F_CPU / 8UL / 1000000UL - 1UL);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(RXCIE0) | _BV(RXEN0) | _BV(TXEN0);
}

/// Hands a frame in g_tx to the UDRE ISR.
inline void uart_start_tx(uint8_t len) {
  g_tx_pos = 0;
  g_tx_len = len;
  UCSR0B |= _BV(UDRIE0);
}

#if STRIDE_FW_BUS_SENSE
void adc_init() {
  // ADC0, AVcc reference, free running, /128 (125 kHz ADC clock, ~9.6 k samples/s).
  ADMUX = _BV(REFS0);
  ADCSRB = 0;
  ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADATE) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
}
inline float bus_voltage() {
  return static_cast<float>(ADC) * (5.0f / 1024.0f * STRIDE_FW_BUS_DIVIDER);
}
#else
inline float bus_voltage() { return proto::nan_f(); }  // not measured: servo assumes 12 V
#endif

proto::Decoder g_decoder;
fw::Controller g_ctl;

}  // namespace

uint8_t stride::firmware::g_crc16_split[512] __attribute__((aligned(256)));

// ---- ISRs (kept short: at 1 Mbaud a byte arrives every 10 us, 160 CPU cycles) -------------------

ISR(INT4_vect) { fw::quadrature_update(g_enc[0], enc0_state()); }
ISR(INT5_vect, ISR_ALIASOF(INT4_vect));
ISR(INT3_vect) { fw::quadrature_update(g_enc[1], enc1_state()); }
ISR(INT2_vect, ISR_ALIASOF(INT3_vect));
ISR(INT1_vect) { fw::quadrature_update(g_enc[2], enc2_state()); }
ISR(INT0_vect) { fw::quadrature_update(g_enc[3], enc3_state()); }
// PJ0 and PJ1 share PCINT1: update both; the one whose pins did not change counts 0.
ISR(PCINT1_vect) {
  fw::quadrature_update(g_enc[2], enc2_state());
  fw::quadrature_update(g_enc[3], enc3_state());
}

// Samples all four counts at the tick itself: the estimator's dt is then exactly 1 ms, free of
// main-loop latency. ISRs do not nest, so the copy is consistent.
ISR(TIMER5_COMPA_vect) {
  for (uint8_t j = 0; j < fw::kJoints; ++j) g_sample[j] = g_enc[j].count;
  g_tick = g_tick + 1u;
}

// The UART ISRs, in assembly (uart_isr.h; tests/simavr UartIsr runs the same header alone).
#include "uart_isr.h"

// ---- Main-loop helpers --------------------------------------------------------------------------

/// Low byte of the tick count: one load, so atomic without disabling interrupts. A control cycle
/// is due once it moves kTicksPerCycle past the last cycle's.
inline uint8_t tick_lo() { return *reinterpret_cast<volatile uint8_t*>(&g_tick); }

const uint8_t kDecodeRun = 16;

/// True once the RX ring holds a run worth decoding: kDecodeRun bytes, or a frame's end (its last
/// byte a 0x00). Decoding byte by byte as they trickle in costs several times more per byte. A
/// frame whose delimiter is already followed by the next frame's first bytes waits for at most
/// kDecodeRun byte times (~180 us) more; a command decoded later only brings the watchdog closer.
inline bool rx_ready() {
  const uint8_t head = g_rx.head;
  const uint8_t n = static_cast<uint8_t>(head - g_rx.tail);
  return n >= kDecodeRun || (n != 0 && g_rx.data[static_cast<uint8_t>(head - 1u)] == 0x00);
}

/// Spins until a tick or a run of received bytes arrives. Its own function (never inlined) so
/// that the simavr profile counts the idle time, and with it the CPU load (tests/simavr).
__attribute__((noinline)) void idle_wait(uint8_t last_tick_lo) {
  while (tick_lo() == last_tick_lo && !rx_ready()) {
  }
}

/// Decodes the bytes in the RX ring in runs of up to kDecodeRun contiguous bytes
/// (decoder_push_bytes), until the ring is empty, a frame was accepted (returns 1: g_decoder.msg
/// holds it) or a tick came (checked between runs with one load, so a due cycle waits for at most
/// one run, or one frame's CRC and parse at its delimiter).
__attribute__((noinline)) uint8_t decode_rx(uint8_t last_tick_lo) {
  for (;;) {
    const uint8_t tail = g_rx.tail;
    const uint8_t head = g_rx.head;
    if (tail == head) return 0;
    // Contiguous up to the head, or to the end of the storage (the ring wraps there).
    uint8_t n = head > tail ? static_cast<uint8_t>(head - tail) : static_cast<uint8_t>(0u - tail);
    if (n > kDecodeRun) n = kDecodeRun;
    uint8_t used = 0;
    const uint8_t r = proto::decoder_push_bytes(g_decoder, &g_rx.data[tail], n, used);
    g_rx.tail = static_cast<uint8_t>(tail + used);  // frees the slots for the ISR
    if (r == proto::kDecodeAccepted) return 1;
    if (tick_lo() != last_tick_lo) return 0;
  }
}

// Reset cause, saved before the bootloader's/our watchdog state is cleared (avr-libc idiom: with
// the watchdog still running after a wdt reset, the firmware would reset again during init).
uint8_t g_reset_cause __attribute__((section(".noinit")));
extern "C" void early_wdt_off() __attribute__((naked, used, section(".init3")));
extern "C" void early_wdt_off() {
  g_reset_cause = MCUSR;
  MCUSR = 0;
  wdt_disable();
}

int main() {
  outputs_init();
  encoders_init();
  uart_init();
  tick_init();
#if STRIDE_FW_BUS_SENSE
  adc_init();
#endif
  // The UART ISRs and crc16_fast rely on the 256-byte alignment of their buffers (a linker that
  // ignored it would corrupt every frame): never start the link then; the watchdog keeps resetting,
  // braked.
  if ((reinterpret_cast<uintptr_t>(g_rx.data) | reinterpret_cast<uintptr_t>(g_tx) |
       reinterpret_cast<uintptr_t>(fw::g_crc16_split)) &
      0xFFu) {
    wdt_enable(WDTO_15MS);
    for (;;) {
    }
  }
  fw::crc16_fast_init();
  fw::controller_init(g_ctl);
  proto::decoder_reset(g_decoder);
  // Last resort against a hung loop or ISR storm: reset after ~15 ms without a completed cycle.
  // The reset leaves the bridge inputs floating for microseconds until outputs_init() brakes.
  wdt_enable(WDTO_15MS);
  sei();

  uint32_t last_tick = 0;
  uint16_t seq = 0;
  uint16_t loop_time_us = 0;
  uint8_t overrun = 0;
  uint8_t telemetry_phase = 0;
  uint8_t telemetry_pending = 0;  // filled by a cycle, not yet encoded
  proto::TelemetryMsg telemetry;
  int32_t counts[fw::kJoints] = {0, 0, 0, 0};
  for (;;) {
    // Between ticks. Due work first: the control cycle (a tick came), the telemetry encode, the
    // received bytes; otherwise wait (idle_wait() is a function of its own so that the profile
    // shows the idle time: every other cycle is work, ISRs included).
    if (static_cast<uint8_t>(tick_lo() - static_cast<uint8_t>(last_tick)) < fw::kTicksPerCycle) {
      if (telemetry_pending) {
        STRIDE_FW_MARK_BEGIN(fw::kMarkEncode);
        const uint16_t n = fw::encode_telemetry_fast(telemetry, seq, g_tx);
        ++seq;
        uart_start_tx(static_cast<uint8_t>(n));
        telemetry_pending = 0;
        STRIDE_FW_MARK_END(fw::kMarkEncode);
        continue;
      }
      if (!rx_ready()) {
        idle_wait(static_cast<uint8_t>(last_tick));
        continue;
      }
      STRIDE_FW_MARK_BEGIN(fw::kMarkDecodeByte);
      const uint8_t accepted = decode_rx(static_cast<uint8_t>(last_tick));
      STRIDE_FW_MARK_END(fw::kMarkDecodeByte);
      if (accepted) {
        STRIDE_FW_MARK_BEGIN(fw::kMarkHandle);
        uint32_t tick;
        // Fresh counts (at most 1 ms old) for SetZero, rather than the last cycle's.
        ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
          tick = g_tick;
          for (uint8_t j = 0; j < fw::kJoints; ++j) counts[j] = g_sample[j];
        }
        fw::controller_handle(g_ctl, g_decoder.msg, tick, counts);
        STRIDE_FW_MARK_END(fw::kMarkHandle);
      }
      continue;
    }

    // ---- One control cycle ----
    STRIDE_FW_MARK_BEGIN(fw::kMarkCycle);
    uint32_t tick;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
      tick = g_tick;
      for (uint8_t j = 0; j < fw::kJoints; ++j) counts[j] = g_sample[j];
    }
    const uint32_t elapsed = tick - last_tick;  // > kTicksPerCycle: the previous cycle overran
    if (elapsed > fw::kTicksPerCycle) overrun = 1;
    last_tick = tick;
    STRIDE_FW_MARK_BEGIN(fw::kMarkServoAll);
    const uint32_t periods = elapsed / fw::kTicksPerCycle;
    fw::controller_cycle(g_ctl, counts, tick, static_cast<uint8_t>(periods > 255u ? 255u : periods),
                         bus_voltage());
    STRIDE_FW_MARK_END(fw::kMarkServoAll);
    for (uint8_t j = 0; j < fw::kJoints; ++j) apply_bridge(j, g_ctl.bridge[j]);

    // Telemetry every kCyclesPerTelemetry cycles, once the previous frame is out (0.53 ms). The
    // message is filled here (this cycle's values); COBS + CRC run between cycles, like
    // decoding, so they never lengthen a control cycle.
    if (telemetry_phase < fw::kCyclesPerTelemetry) ++telemetry_phase;
    if (telemetry_phase == fw::kCyclesPerTelemetry && g_tx_len == 0 && !telemetry_pending) {
      telemetry_phase = 0;
      STRIDE_FW_MARK_BEGIN(fw::kMarkTelemetry);
      uint16_t extra = 0;
      if (overrun) extra |= proto::kStatusLoopOverrun;
      if (g_rx_overflow) extra |= proto::kStatusRxOverflow;
      g_rx_overflow = 0;
      overrun = 0;
      fw::controller_telemetry(g_ctl, loop_time_us,
                               static_cast<uint16_t>(proto::rejected_total(g_decoder.stats)), extra,
                               telemetry);
      telemetry_pending = 1;
      STRIDE_FW_MARK_END(fw::kMarkTelemetry);
    }

    // Cycle time: ticks since this cycle's tick plus the tick timer's count (0.5 us units). Only
    // the tick's low byte is needed (a cycle never lasts 255 ms: the watchdog resets first).
    uint8_t now_lo;
    uint16_t tcnt;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
      tcnt = TCNT5;
      now_lo = static_cast<uint8_t>(g_tick);
      if (TIFR5 & _BV(OCF5A)) {  // the tick ISR is pending: TCNT5 already wrapped
        ++now_lo;
        tcnt = TCNT5;
      }
    }
    const uint8_t ticks = static_cast<uint8_t>(now_lo - static_cast<uint8_t>(tick));
    // 16-bit arithmetic (an 8 x 16 multiply) up to 64 ticks; beyond, the field saturates.
    loop_time_us = ticks > 64u ? 0xFFFFu : static_cast<uint16_t>(ticks * 1000u + tcnt / 2u);
    if (loop_time_us >= 1000u * fw::kTicksPerCycle) overrun = 1;
    STRIDE_FW_MARK_END(fw::kMarkCycle);
    wdt_reset();  // only a completed cycle feeds the hardware watchdog
  }
}
