// The motor controller's assembly UART ISRs (firmware/motor_controller/uart_isr.h) in simavr, on
// their own (tests/simavr/avr_bench/uart_isr_bench.cpp): the paths the firmware-in-the-loop tests
// do not reach. The RX ring fills to its 255 bytes in order and drops the rest with the overflow
// flag; after emptying, bytes wrap around the end of the storage; the TX ISR sends 1-byte and
// multi-byte frames whole and stops after each.
#include <gtest/gtest.h>

#include <vector>

#include "sim_board.hpp"

namespace {

std::vector<int> sent(const stride::simavr::SimBoard& b) {
  std::vector<int> v;
  for (const auto& t : b.tx_bytes()) v.push_back(t.value);
  return v;
}

TEST(UartIsr, RingFillsToCapacityDropsTheRestAndWraps) {
  stride::simavr::SimBoardOptions o;
  o.elf_path = STRIDE_UART_ISR_ELF;
  stride::simavr::SimBoard board(o);
  ASSERT_TRUE(board.run_ms(2));
  ASSERT_EQ(sent(board), std::vector<int>({0xA5}));
  std::vector<uint8_t> bytes(300);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i);
  board.inject_rx(bytes.data(), bytes.size());
  ASSERT_TRUE(board.run_ms(12));
  ASSERT_EQ(board.rx_pending(), 0u);
  // head 255, tail 0: full; overflow flagged; slots 0..254 hold bytes 0..254.
  ASSERT_EQ(sent(board), std::vector<int>({0xA5, 0x5A, 255, 0, 1, 1}));
  const uint8_t more[3] = {0x11, 0x22, 0x33};
  board.inject_rx(more, 3);
  ASSERT_TRUE(board.run_ms(2));
  EXPECT_EQ(sent(board),
            std::vector<int>({0xA5, 0x5A, 255, 0, 1, 1, 0x77, 2, 0x11, 0x22, 0x33, 0}));
}

}  // namespace
