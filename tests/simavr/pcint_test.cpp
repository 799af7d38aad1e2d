// SimBoard's pin-change groups (sim_board.cpp, kMega2560Pcint) against the ATmega2560
// datasheet's rules, with a probe ELF (tests/simavr/avr_probe/pcint_probe.cpp) that counts each
// vector's entries on an output port: PCMSK1 bit n+1 is PJn and bit 0 is PE0, only masked pins
// interrupt, PCIFR.PCIFn is raised while PCIEn is clear and cleared by writing a one or by
// taking the vector, enabling a group with its flag raised takes the vector, an output pin's
// change interrupts too. simavr's own PCINT0 (port B) keeps working next to them.
#include <gtest/gtest.h>

#include <map>

#include "sim_board.hpp"

namespace {

using stride::simavr::Pin;
using stride::simavr::SimBoard;

constexpr uint16_t kPcifr = 0x3B;  // data space (datasheet register summary)
constexpr uint8_t kPcif1 = 0x02, kPcif2 = 0x04;

class Probe {
 public:
  Probe() : board_(options()) { run(); }
  static stride::simavr::SimBoardOptions options() {
    stride::simavr::SimBoardOptions o;
    o.elf_path = STRIDE_PCINT_PROBE_ELF;
    return o;
  }
  /// One logical change of an input pin (the test keeps each pin's level; all start at 0).
  void toggle(Pin p) {
    uint8_t& level = levels_[(p.port << 8) | p.bit];
    level ^= 1u;
    board_.set_pin_input(p, level != 0);
    run();
  }
  /// Makes the probe perform the next register write of its script.
  void step() { toggle({'F', 0}); }
  int pcint0() const { return board_.port_reg('L'); }
  int pcint1() const { return board_.port_reg('A'); }
  int pcint2() const { return board_.port_reg('C'); }
  uint8_t pcifr() const { return board_.data8(kPcifr); }

 private:
  void run() { ASSERT_TRUE(board_.run_cycles(2000)); }
  SimBoard board_;
  std::map<int, uint8_t> levels_;
};

TEST(PcintGroups, FollowTheDatasheetOnPortsJAndK) {
  Probe p;
  // Start-up wrote PCIFR = 0x07 to clear the flags: ours are write-one-to-clear.
  EXPECT_EQ(p.pcifr() & (kPcif1 | kPcif2), 0);
  EXPECT_EQ(p.pcint1(), 0);

  p.toggle({'J', 0});  // PCINT9, enabled
  EXPECT_EQ(p.pcint1(), 1);
  EXPECT_EQ(p.pcifr() & kPcif1, 0) << "taking the vector clears the flag";
  p.toggle({'J', 1});  // PCINT10: PCMSK1 bit 2, not set (simavr's pin-n-is-bit-n would fire)
  p.toggle({'E', 0});  // PCINT8: PCMSK1 bit 0, not set
  EXPECT_EQ(p.pcint1(), 1);
  EXPECT_EQ(p.pcifr() & kPcif1, 0);

  p.toggle({'K', 3});  // PCINT19, enabled
  p.toggle({'K', 2});  // PCINT18, not
  EXPECT_EQ(p.pcint2(), 1);
  EXPECT_EQ(p.pcint1(), 1);

  p.toggle({'B', 0});  // simavr's own PCINT0 group is untouched
  p.toggle({'B', 1});
  EXPECT_EQ(p.pcint0(), 1);
  EXPECT_EQ(p.pcint2(), 1);

  p.step();  // PCIE1 cleared
  p.toggle({'J', 0});
  EXPECT_EQ(p.pcint1(), 1) << "no vector while PCIE1 is clear";
  EXPECT_EQ(p.pcifr() & kPcif1, kPcif1) << "but the flag is raised";

  p.step();  // PCIFR = PCIF1
  EXPECT_EQ(p.pcifr() & kPcif1, 0) << "writing a one clears the flag";
  EXPECT_EQ(p.pcint1(), 1);
  p.toggle({'J', 0});
  EXPECT_EQ(p.pcifr() & kPcif1, kPcif1);

  p.step();  // PCIE1 set with PCIF1 raised
  EXPECT_EQ(p.pcint1(), 2) << "enabling a raised group takes its vector";
  EXPECT_EQ(p.pcifr() & kPcif1, 0);

  p.toggle({'J', 0});  // back to 0
  EXPECT_EQ(p.pcint1(), 3);
  p.step();  // PJ0 an output driving 0: no change
  EXPECT_EQ(p.pcint1(), 3);
  p.step();  // the output goes to 1
  EXPECT_EQ(p.pcint1(), 4) << "an output pin's change interrupts too";
  EXPECT_EQ(p.pcint0(), 1);
  EXPECT_EQ(p.pcint2(), 1);
}

}  // namespace
