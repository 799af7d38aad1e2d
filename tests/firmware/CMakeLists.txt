# Host unit tests of the motor-controller firmware's freestanding logic (quadrature table, PWM
# scaling, UART ring, arming/watchdog state machine, the control cycle).
stride_add_test(firmware_logic_test
  SOURCES firmware_logic_test.cpp
  LIBS stride_protocol stride_servo)
target_include_directories(firmware_logic_test PRIVATE ${CMAKE_SOURCE_DIR}/firmware)

# The firmware itself, cross-built as a separate CMake project with the AVR toolchain file, only
# where avr-g++ is installed (Debian: gcc-avr avr-libc); prints flash/RAM use (avr-size -C).
find_program(STRIDE_AVR_GXX avr-g++)
find_program(STRIDE_AVR_SIZE avr-size)
if(STRIDE_AVR_GXX AND STRIDE_AVR_SIZE)
  set(_fw_src ${CMAKE_SOURCE_DIR}/firmware/motor_controller)
  set(_fw_bin ${CMAKE_CURRENT_BINARY_DIR}/motor_controller)
  add_test(NAME firmware_avr_build
    COMMAND sh -c "\"$0\" -S \"$1\" -B \"$2\" -DCMAKE_TOOLCHAIN_FILE=\"$3\" -DCMAKE_BUILD_TYPE= \
>/dev/null && \"$0\" --build \"$2\" && \"$4\" -C --mcu=atmega2560 \"$2/motor_controller.elf\""
            ${CMAKE_COMMAND} ${_fw_src} ${_fw_bin}
            ${CMAKE_SOURCE_DIR}/firmware/cmake/avr-toolchain.cmake ${STRIDE_AVR_SIZE})
  set_tests_properties(firmware_avr_build PROPERTIES TIMEOUT 60)
  # The propeller firmware (Arduino Uno, ATmega328P), the same way.
  set(_dist_bin ${CMAKE_CURRENT_BINARY_DIR}/disturbance)
  add_test(NAME firmware_avr_build_disturbance
    COMMAND sh -c "\"$0\" -S \"$1\" -B \"$2\" -DCMAKE_TOOLCHAIN_FILE=\"$3\" -DCMAKE_BUILD_TYPE= \
>/dev/null && \"$0\" --build \"$2\" && \"$4\" -C --mcu=atmega328p \"$2/disturbance.elf\""
            ${CMAKE_COMMAND} ${CMAKE_SOURCE_DIR}/firmware/disturbance ${_dist_bin}
            ${CMAKE_SOURCE_DIR}/firmware/cmake/avr-toolchain.cmake ${STRIDE_AVR_SIZE})
  set_tests_properties(firmware_avr_build_disturbance PROPERTIES TIMEOUT 60)
endif()
