// Exact CPU cycles of the firmware's hot functions on the ATmega2560 (avr-g++ 5.4 -O2, avr-libc
// soft float), from the micro-benchmark ELF in simavr (tests/simavr/avr_bench). Printed for
// docs/firmware.md's budget; the checks pin what the optimisation relies on.
#include <gtest/gtest.h>

#include <cstdio>

#include "sim_board.hpp"

namespace {

TEST(CycleBench, HotFunctionsOnTheMega) {
  stride::simavr::SimBoardOptions o;
  o.elf_path = STRIDE_CYCLE_BENCH_ELF;
  stride::simavr::SimBoard board(o);
  for (int i = 0; i < 200 && board.marker(23).count == 0; ++i) ASSERT_TRUE(board.run_ms(1));
  const char* names[] = {nullptr,
                         "CRC-16, 51 bytes, table in flash",
                         "CRC-16, 51 bytes, shift/xor",
                         "servo_update(MotorDrive), active",
                         "servo_update(MotorParams, bus)",
                         "motor_drive",
                         "velocity estimator, W=10, steady",
                         "one float division",
                         "one float multiplication",
                         "int32 -> float",
                         "CRC-16, 51 bytes, _crc_xmodem_update",
                         "int32*int32 -> int64 >> 16",
                         "int32*int32 -> int32",
                         "int16*int16 -> int32",
                         "fixed_servo_update, active",
                         "fixed_velocity_update, W=10, steady",
                         "fixed_counts_to_angle_e4",
                         "decode one JointCommand (50 bytes)",
                         "controller_handle(JointCommand)",
                         "controller_cycle, 4 joints, active",
                         "controller_telemetry (fill)",
                         "encode_telemetry (53 bytes)",
                         "encode_telemetry_fast (firmware)",
                         "crc16_fast, 51 bytes (firmware)"};
  for (uint8_t id = 1; id <= 23; ++id) {
    const auto& m = board.marker(id);
    ASSERT_EQ(m.count, 1u) << names[id];
    std::printf("  %-36s %6llu cycles\n", names[id], static_cast<unsigned long long>(m.min_cycles));
  }
  // The firmware's own markers inside controller_cycle (their ids + 40 in this ELF), per joint.
  std::printf(
      "  inside controller_cycle: estimator %.0f, fixed_servo_update %.0f cycles per joint\n",
      board.marker(46).mean(), board.marker(47).mean());
  std::printf("  CRC per byte: table %.1f, shift/xor %.1f cycles\n",
              board.marker(1).min_cycles / 51.0, board.marker(2).min_cycles / 51.0);
  EXPECT_LT(board.marker(1).min_cycles * 3, board.marker(2).min_cycles * 2);  // table >= 1.5x
  EXPECT_LT(board.marker(3).min_cycles, board.marker(4).min_cycles);          // derived once pays
  // The firmware's CRC and telemetry encoder give the protocol's bytes, and are faster.
  EXPECT_EQ(board.marker(24).count, 1u) << "crc16_fast / encode_telemetry_fast differ";
  EXPECT_LT(board.marker(23).min_cycles, board.marker(1).min_cycles);
  EXPECT_LT(board.marker(22).min_cycles, board.marker(21).min_cycles);
}

}  // namespace
