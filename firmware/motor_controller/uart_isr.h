// The motor controller's two UART0 ISRs in AVR assembly, as a header: included by main.cpp and by
// tests/simavr/avr_bench/uart_isr_bench.cpp (which fills the ring until it overflows and sends
// frames through the TX ISR, so both paths of both ISRs run in simulation). The includer declares,
// before including it, in the same scope:
//   stride::firmware::ByteRing g_rx;          (256-aligned)  the RX ring (ring_buffer.h)
//   volatile uint8_t g_rx_overflow;           set on a hardware overrun or a full ring
//   uint8_t g_tx[kMaxFrameBytes];             (256-aligned)  the frame being sent
//   volatile uint8_t g_tx_len, g_tx_pos;      its length (0 = idle) and the next byte's index
// AVR only.
#pragma once

#include <avr/interrupt.h>
#include <avr/io.h>

// The two UART ISRs run once per byte in each direction (at a 1 kHz link ~100 times per
// millisecond), so they are written in assembly: avr-gcc's prologue for the C versions saves
// r0, r1, SREG, RAMPZ and five more registers (69 and 76 CPU cycles per byte, measured); these
// save SREG and three registers (48 and 44 cycles, tests/simavr). They use no C code, so r1 need
// not be zero, and ld/st on the ATmega2560's 8 KiB do not involve RAMPZ.

// RX: status before data (reading UDR0 clears the flags). A hardware overrun (DOR0) or a full ring
// drops the byte and sets g_rx_overflow, exactly as ring_push() failing did (ring_buffer.h: full
// when head + 1 == tail). The ring's data is 256-aligned, so Z = data + head is (hi8(data), head),
// and `st Z+` leaves head + 1 (mod 256) in ZL.
ISR(USART0_RX_vect, ISR_NAKED) {
  asm volatile(
      "push r24\n\t"
      "in r24, __SREG__\n\t"
      "push r24\n\t"
      "push r30\n\t"
      "push r31\n\t"
      "lds r24, %[ucsra]\n\t"
      "sbrc r24, %[dor]\n\t"
      "rjmp 2f\n\t"
      "lds r30, %[head]\n\t"
      "lds r24, %[tail]\n\t"
      "subi r24, 1\n\t"
      "cp r30, r24\n\t"
      "breq 2f\n\t"
      "lds r24, %[udr]\n\t"
      "ldi r31, hi8(%[data])\n\t"
      "st Z+, r24\n\t"
      "sts %[head], r30\n\t"
      "1:\n\t"
      "pop r31\n\t"
      "pop r30\n\t"
      "pop r24\n\t"
      "out __SREG__, r24\n\t"
      "pop r24\n\t"
      "reti\n\t"
      "2:\n\t"
      "lds r24, %[udr]\n\t"
      "ldi r24, 1\n\t"
      "sts %[ovf], r24\n\t"
      "rjmp 1b\n\t"
      :
      : [ucsra] "n"(_SFR_MEM_ADDR(UCSR0A)), [udr] "n"(_SFR_MEM_ADDR(UDR0)), [dor] "I"(DOR0),
        [head] "i"(&g_rx.head), [tail] "i"(&g_rx.tail), [data] "i"(g_rx.data),
        [ovf] "i"(&g_rx_overflow));
}

// UDRE: sends g_tx[g_tx_pos]; after the frame's last byte (pos + 1 >= len) it masks itself and
// marks the buffer free (g_tx_len = 0), as the C version did. g_tx is 256-aligned and a frame is
// at most kMaxFrameBytes, so `ld Z+` leaves pos + 1 in ZL without a carry into ZH that matters.
ISR(USART0_UDRE_vect, ISR_NAKED) {
  asm volatile(
      "push r24\n\t"
      "in r24, __SREG__\n\t"
      "push r24\n\t"
      "push r30\n\t"
      "push r31\n\t"
      "lds r30, %[pos]\n\t"
      "ldi r31, hi8(%[tx])\n\t"
      "ld r24, Z+\n\t"
      "sts %[udr], r24\n\t"
      "lds r24, %[len]\n\t"
      "cp r30, r24\n\t"
      "brsh 2f\n\t"
      "sts %[pos], r30\n\t"
      "1:\n\t"
      "pop r31\n\t"
      "pop r30\n\t"
      "pop r24\n\t"
      "out __SREG__, r24\n\t"
      "pop r24\n\t"
      "reti\n\t"
      "2:\n\t"
      "lds r24, %[ucsrb]\n\t"
      "andi r24, %[no_udrie]\n\t"
      "sts %[ucsrb], r24\n\t"
      "ldi r24, 0\n\t"
      "sts %[len], r24\n\t"
      "rjmp 1b\n\t"
      :
      : [ucsrb] "n"(_SFR_MEM_ADDR(UCSR0B)), [udr] "n"(_SFR_MEM_ADDR(UDR0)),
        [no_udrie] "n"(0xFF & ~_BV(UDRIE0)), [pos] "i"(&g_tx_pos), [len] "i"(&g_tx_len),
        [tx] "i"(g_tx));
}
