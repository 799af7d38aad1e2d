// Pin-change interrupt probe for SimBoard (tests/simavr PcintGroups): counts each vector's
// entries on an output port the test reads (PCINT0 -> PORTL, PCINT1 -> PORTA, PCINT2 -> PORTC)
// and performs the next register write of a fixed script each time the test toggles PF0.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

ISR(PCINT0_vect) { PORTL = static_cast<uint8_t>(PORTL + 1u); }
ISR(PCINT1_vect) { PORTA = static_cast<uint8_t>(PORTA + 1u); }
ISR(PCINT2_vect) { PORTC = static_cast<uint8_t>(PORTC + 1u); }

int main() {
  DDRA = 0xFF;
  DDRC = 0xFF;
  DDRL = 0xFF;
  // One enabled pin per group, next to pins that are not: PB0, PJ0 (PCINT9), PK3 (PCINT19).
  PCMSK0 = _BV(PCINT0);
  PCMSK1 = _BV(PCINT9);
  PCMSK2 = _BV(PCINT19);
  PCIFR = _BV(PCIF0) | _BV(PCIF1) | _BV(PCIF2);
  PCICR = _BV(PCIE0) | _BV(PCIE1) | _BV(PCIE2);
  sei();
  uint8_t step_level = PINF & _BV(PF0);
  uint8_t step = 0;
  for (;;) {
    const uint8_t level = PINF & _BV(PF0);
    if (level == step_level) continue;
    step_level = level;
    switch (++step) {
      case 1:  // disable group 1: its flag is still raised by pin changes
        PCICR = _BV(PCIE0) | _BV(PCIE2);
        break;
      case 2:  // clear the flag by writing a one
        PCIFR = _BV(PCIF1);
        break;
      case 3:  // enable group 1 with its flag raised: the vector is taken at once
        PCICR = _BV(PCIE0) | _BV(PCIE1) | _BV(PCIE2);
        break;
      case 4:  // PJ0 becomes an output driving 0 (the level it already has)
        DDRJ = _BV(PJ0);
        break;
      case 5:  // an output pin's change interrupts too
        PORTJ = _BV(PJ0);
        break;
      default:
        break;
    }
  }
}
