// The motor controller's assembly UART ISRs (firmware/motor_controller/uart_isr.h) alone, for
// tests/simavr UartIsr: the main program never drains the RX ring, so the host's bytes fill it to
// capacity and the rest take the ISR's overflow path; reports go out through the TX ISR, as
// 1-byte (the last-byte path at once) and multi-byte frames. Then the ring is emptied at an index
// where the next bytes wrap around the end of its storage.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

#include "protocol/messages.h"
#include "ring_buffer.h"

namespace fw = stride::firmware;

namespace {
fw::ByteRing g_rx __attribute__((aligned(256)));
volatile uint8_t g_rx_overflow;
uint8_t g_tx[stride::protocol::kMaxFrameBytes] __attribute__((aligned(256)));
volatile uint8_t g_tx_len;
volatile uint8_t g_tx_pos;
}  // namespace

#include "uart_isr.h"

namespace {
void send(uint8_t n) {
  g_tx_pos = 0;
  g_tx_len = n;
  UCSR0B |= _BV(UDRIE0);
  while (g_tx_len != 0) {
  }
}
}  // namespace

int main() {
  UCSR0A = _BV(U2X0);  // as the firmware's uart_init()
  UBRR0 = 1;
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(RXCIE0) | _BV(RXEN0) | _BV(TXEN0);
  sei();
  g_tx[0] = 0xA5;  // ready
  send(1);
  // The host sends 300 bytes 0, 1, ... (mod 256): 255 fit (one slot stays free), the rest are
  // dropped and flagged. Wait for the flag, then for the stream to end (~45 byte times).
  while (!g_rx_overflow) {
  }
  __builtin_avr_delay_cycles(60000);
  uint8_t in_order = 1;
  for (uint16_t i = 0; i < 255; ++i) in_order &= g_rx.data[i] == static_cast<uint8_t>(i);
  g_tx[0] = 0x5A;
  g_tx[1] = g_rx.head;
  g_tx[2] = g_rx.tail;
  g_tx[3] = g_rx_overflow;
  g_tx[4] = in_order;
  send(5);
  // Empty the ring (consumer side) and clear the flag: the next three bytes land in slots 255, 0
  // and 1, across the end of the storage.
  g_rx.tail = g_rx.head;
  g_rx_overflow = 0;
  while (fw::ring_size(g_rx) < 3) {
  }
  g_tx[0] = 0x77;
  g_tx[1] = g_rx.head;
  g_tx[2] = g_rx.data[255];
  g_tx[3] = g_rx.data[0];
  g_tx[4] = g_rx.data[1];
  g_tx[5] = g_rx_overflow;
  send(6);
  for (;;) {
  }
}
