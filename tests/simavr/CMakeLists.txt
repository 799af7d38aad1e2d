# Firmware-in-the-loop: the real firmware ELFs, cross-built here with avr-g++, run in simavr
# (tools/simavr_host's SimBoard) and driven over a pty with the protocol. Needs gcc-avr/avr-libc and
# libsimavr-dev/libelf-dev; skipped with a notice when either is missing.
find_program(STRIDE_AVR_GXX avr-g++)
if(NOT STRIDE_HAVE_SIMAVR OR NOT STRIDE_AVR_GXX)
  message(STATUS "firmware-in-the-loop tests skipped (need avr-g++ and libsimavr-dev)")
  return()
endif()

# The shipped builds of both firmwares, with their default options (a nested CMake project each,
# as firmware/*/CMakeLists.txt documents); rebuilt whenever the main build runs (a no-op when
# nothing changed).
set(STRIDE_FW_CONTROL_HZ 250 CACHE STRING "motor-controller control rate of the FIL build")
set(_fw_elves)
foreach(fw motor_controller disturbance)
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/firmware/${fw}/CMakeLists.txt)
    continue()
  endif()
  set(_bin ${CMAKE_BINARY_DIR}/firmware/${fw})
  add_custom_target(stride_fw_${fw} ALL
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR}/firmware/${fw} -B ${_bin} -G Ninja
            -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/firmware/cmake/avr-toolchain.cmake
            -DCMAKE_BUILD_TYPE= -DSTRIDE_FW_CONTROL_HZ=${STRIDE_FW_CONTROL_HZ} > /dev/null
    COMMAND ${CMAKE_COMMAND} --build ${_bin}
    BYPRODUCTS ${_bin}/${fw}.elf
    COMMENT "firmware/${fw} (avr-g++)")
  list(APPEND _fw_elves stride_fw_${fw})
endforeach()

stride_add_test(firmware_sim_test
  SOURCES motor_controller_sim_test.cpp disturbance_sim_test.cpp simavr_host_cli_test.cpp
  LIBS stride_protocol stride_simavr)
target_compile_definitions(firmware_sim_test PRIVATE
  STRIDE_MC_ELF="${CMAKE_BINARY_DIR}/firmware/motor_controller/motor_controller.elf"
  STRIDE_DIST_ELF="${CMAKE_BINARY_DIR}/firmware/disturbance/disturbance.elf"
  STRIDE_FW_CONTROL_HZ=${STRIDE_FW_CONTROL_HZ}
  STRIDE_SIMAVR_HOST="$<TARGET_FILE:stride_simavr_host>")
add_dependencies(firmware_sim_test ${_fw_elves} stride_simavr_host)
