// The integer servo computes the same bits on the Mega as on the host (the simulation): the
// configuration-dependent constants are derived in float on both (avr-libc's soft float against
// the host's SSE), then everything is integer. The AVR program (avr_exactness/) runs in simavr.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "avr_exactness/exactness_cases.h"
#include "sim_board.hpp"

namespace {

namespace ex = stride::exactness;

// Data-space addresses of the general-purpose I/O registers (ATmega2560 datasheet, register
// summary: GPIOR0 0x1E, GPIOR1 0x2A, GPIOR2 0x2B in I/O space, + 0x20).
constexpr uint16_t kGpior0 = 0x3E, kGpior1 = 0x4A, kGpior2 = 0x4B;

TEST(ServoExactness, MegaAndHostComputeTheSameBits) {
  stride::simavr::SimBoardOptions o;
  o.elf_path = STRIDE_EXACTNESS_ELF;
  stride::simavr::SimBoard board(o);
  for (int i = 0; i < 2000 && board.data8(kGpior0) != 0x7F; ++i) ASSERT_TRUE(board.run_ms(1));
  ASSERT_EQ(board.data8(kGpior0), 0x7F) << "the AVR program did not finish";
  const uint16_t addr = static_cast<uint16_t>(board.data8(kGpior1) | (board.data8(kGpior2) << 8));

  std::vector<uint8_t> host(ex::kSetups * ex::kBytesPerSetup);
  ex::Writer w = {host.data(), 0};
  for (uint8_t i = 0; i < ex::kSetups; ++i) {
    ex::compute(i, w);
    ASSERT_EQ(w.n, (i + 1) * ex::kBytesPerSetup) << "kBytesPerSetup is out of date";
  }
  int differing = 0;
  for (size_t k = 0; k < host.size(); ++k) {
    const uint8_t avr = board.data8(static_cast<uint16_t>(addr + k));
    if (avr != host[k] && differing++ < 10) {
      ADD_FAILURE() << "setup " << k / ex::kBytesPerSetup << ", byte " << k % ex::kBytesPerSetup
                    << ": AVR " << int(avr) << ", host " << int(host[k]);
    }
  }
  EXPECT_EQ(differing, 0);
  // The setups are real: every one derives valid constants (a refused setup would compare
  // zeros).
  for (uint8_t i = 0; i < ex::kSetups; ++i) {
    const size_t base = i * ex::kBytesPerSetup;
    EXPECT_EQ(host[base], 1) << "limits of setup " << int(i);
    EXPECT_EQ(host[base + 23], 1) << "drive of setup " << int(i);
    EXPECT_EQ(host[base + 35], 1) << "velocity params of setup " << int(i);
  }
  std::printf("servo exactness: %zu result bytes from %d setups, identical on the Mega and host\n",
              host.size(), ex::kSetups);
}

}  // namespace
