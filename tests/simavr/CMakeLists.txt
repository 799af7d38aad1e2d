# Firmware-in-the-loop: the real firmware ELFs, cross-built here with avr-g++, run in simavr
# (tools/simavr_host's SimBoard) and driven over a pty with the protocol. Needs gcc-avr/avr-libc and
# libsimavr-dev/libelf-dev; skipped with a notice when either is missing.
find_program(STRIDE_AVR_GXX avr-g++)
if(NOT TARGET stride_simavr OR NOT STRIDE_AVR_GXX)
  message(STATUS "firmware-in-the-loop tests skipped (need avr-g++ and libsimavr-dev)")
  return()
endif()

# The shipped builds of both firmwares, with their default options (a nested CMake project each,
# as firmware/*/CMakeLists.txt documents); rebuilt whenever the main build runs (a no-op when
# nothing changed).
set(STRIDE_FW_CONTROL_HZ 1000 CACHE STRING "motor-controller servo rate of the FIL build")
set(STRIDE_FW_LINK_HZ 500 CACHE STRING "motor-controller telemetry/command rate of the FIL build")
set(_fw_elves)
foreach(fw motor_controller disturbance)
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/firmware/${fw}/CMakeLists.txt)
    continue()
  endif()
  set(_bin ${CMAKE_BINARY_DIR}/firmware/${fw})
  add_custom_target(stride_fw_${fw} ALL
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR}/firmware/${fw} -B ${_bin} -G Ninja
            -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/firmware/cmake/avr-toolchain.cmake
            -DCMAKE_BUILD_TYPE= -DSTRIDE_FW_CONTROL_HZ=${STRIDE_FW_CONTROL_HZ}
            -DSTRIDE_FW_LINK_HZ=${STRIDE_FW_LINK_HZ} > /dev/null
    COMMAND ${CMAKE_COMMAND} --build ${_bin}
    BYPRODUCTS ${_bin}/${fw}.elf
    COMMENT "firmware/${fw} (avr-g++)")
  list(APPEND _fw_elves stride_fw_${fw})
endforeach()

# Micro-benchmark ELF: the hot functions between markers (CycleBench test).
file(GLOB _bench_headers ${STRIDE_SRC}/control/servo/*.h ${STRIDE_SRC}/protocol/*.h
     ${CMAKE_SOURCE_DIR}/firmware/motor_controller/*.h)
set(_bench_elf ${CMAKE_CURRENT_BINARY_DIR}/cycle_bench.elf)
add_custom_command(OUTPUT ${_bench_elf}
  COMMAND ${STRIDE_AVR_GXX} -mmcu=atmega2560 -std=gnu++11 -O2 -DF_CPU=16000000UL
          -fno-exceptions -fno-rtti -Wall -Wextra -Wdouble-promotion -Werror -I${STRIDE_SRC}
          -I${CMAKE_SOURCE_DIR}/firmware/motor_controller
          ${CMAKE_CURRENT_SOURCE_DIR}/avr_bench/cycle_bench.cpp -o ${_bench_elf} -lm
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avr_bench/cycle_bench.cpp ${_bench_headers}
  COMMENT "cycle_bench.elf (avr-g++)")
add_custom_target(stride_cycle_bench_elf ALL DEPENDS ${_bench_elf})
list(APPEND _fw_elves stride_cycle_bench_elf)

# The motor controller's assembly UART ISRs alone (UartIsr test): ring full, overflow, wrap, TX.
set(_uart_isr_elf ${CMAKE_CURRENT_BINARY_DIR}/uart_isr_bench.elf)
add_custom_command(OUTPUT ${_uart_isr_elf}
  COMMAND ${STRIDE_AVR_GXX} -mmcu=atmega2560 -std=gnu++11 -O2 -DF_CPU=16000000UL
          -fno-exceptions -fno-rtti -Wall -Wextra -Werror -I${STRIDE_SRC}
          -I${CMAKE_SOURCE_DIR}/firmware/motor_controller
          ${CMAKE_CURRENT_SOURCE_DIR}/avr_bench/uart_isr_bench.cpp -o ${_uart_isr_elf}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avr_bench/uart_isr_bench.cpp
          ${CMAKE_SOURCE_DIR}/firmware/motor_controller/uart_isr.h
          ${CMAKE_SOURCE_DIR}/firmware/motor_controller/ring_buffer.h
  COMMENT "uart_isr_bench.elf (avr-g++)")
add_custom_target(stride_uart_isr_elf ALL DEPENDS ${_uart_isr_elf})
list(APPEND _fw_elves stride_uart_isr_elf)

# The servo exactness program: the integer servo's results computed on the AVR (ServoExactness).
set(_exact_elf ${CMAKE_CURRENT_BINARY_DIR}/servo_exactness.elf)
add_custom_command(OUTPUT ${_exact_elf}
  COMMAND ${STRIDE_AVR_GXX} -mmcu=atmega2560 -std=gnu++11 -O2 -DF_CPU=16000000UL
          -fno-exceptions -fno-rtti -Wall -Wextra -Wdouble-promotion -Werror -I${STRIDE_SRC}
          ${CMAKE_CURRENT_SOURCE_DIR}/avr_exactness/servo_exactness.cpp -o ${_exact_elf} -lm
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avr_exactness/servo_exactness.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/avr_exactness/exactness_cases.h ${_bench_headers}
  COMMENT "servo_exactness.elf (avr-g++)")
add_custom_target(stride_servo_exactness_elf ALL DEPENDS ${_exact_elf})
list(APPEND _fw_elves stride_servo_exactness_elf)

# Pin-change probe ELF: SimBoard's PCINT groups against the datasheet (PcintGroups test).
set(_pcint_elf ${CMAKE_CURRENT_BINARY_DIR}/pcint_probe.elf)
add_custom_command(OUTPUT ${_pcint_elf}
  COMMAND ${STRIDE_AVR_GXX} -mmcu=atmega2560 -std=gnu++11 -O2 -DF_CPU=16000000UL
          -fno-exceptions -fno-rtti -Wall -Wextra -Werror
          ${CMAKE_CURRENT_SOURCE_DIR}/avr_probe/pcint_probe.cpp -o ${_pcint_elf}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/avr_probe/pcint_probe.cpp
  COMMENT "pcint_probe.elf (avr-g++)")
add_custom_target(stride_pcint_probe_elf ALL DEPENDS ${_pcint_elf})
list(APPEND _fw_elves stride_pcint_probe_elf)

stride_add_test(firmware_sim_test
  SOURCES motor_controller_sim_test.cpp disturbance_sim_test.cpp simavr_host_cli_test.cpp
          cycle_bench_test.cpp servo_exactness_test.cpp pcint_test.cpp uart_isr_test.cpp
  LIBS stride_protocol stride_simavr)
target_compile_definitions(firmware_sim_test PRIVATE
  STRIDE_MC_ELF="${CMAKE_BINARY_DIR}/firmware/motor_controller/motor_controller.elf"
  STRIDE_DIST_ELF="${CMAKE_BINARY_DIR}/firmware/disturbance/disturbance.elf"
  STRIDE_FW_CONTROL_HZ=${STRIDE_FW_CONTROL_HZ} STRIDE_FW_LINK_HZ=${STRIDE_FW_LINK_HZ}
  STRIDE_SIMAVR_HOST="$<TARGET_FILE:stride_simavr_host>"
  STRIDE_CYCLE_BENCH_ELF="${_bench_elf}" STRIDE_EXACTNESS_ELF="${_exact_elf}"
  STRIDE_PCINT_PROBE_ELF="${_pcint_elf}" STRIDE_UART_ISR_ELF="${_uart_isr_elf}")
add_dependencies(firmware_sim_test ${_fw_elves} stride_simavr_host)
