# STRIDE motor-controller firmware (Arduino Mega 2560), a stand-alone AVR build:
#   cmake -S firmware/motor_controller -B build/firmware \
#         -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/avr-toolchain.cmake
#   cmake --build build/firmware            # motor_controller.elf / .hex, prints flash/RAM use
#   cmake --build build/firmware --target flash [-DAVRDUDE_PORT=/dev/ttyACM0]
# tests/firmware runs exactly this from ctest (firmware_avr_build) when avr-g++ is installed.
cmake_minimum_required(VERSION 3.20)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE ${CMAKE_CURRENT_LIST_DIR}/../cmake/avr-toolchain.cmake)
endif()
project(stride_motor_controller CXX)

set(STRIDE_FW_MCU atmega2560 CACHE STRING "AVR part")
set(STRIDE_FW_F_CPU 16000000UL CACHE STRING "CPU clock (Hz)")
option(STRIDE_FW_BUS_SENSE "Measure the bus voltage on ADC0 (divider, docs/wiring.md)" OFF)
set(STRIDE_FW_BUS_DIVIDER 4.0f CACHE STRING "bus voltage / ADC0 pin voltage")
set(STRIDE_FW_CONTROL_HZ 1000 CACHE STRING "servo rate (Hz), a divisor of 1000")
set(STRIDE_FW_LINK_HZ 500 CACHE STRING "telemetry/command rate (Hz), a divisor of the servo rate")
set(AVRDUDE_PORT /dev/ttyACM0 CACHE STRING "serial port of the Mega's bootloader")

# The shared freestanding sources: src/protocol and src/control/servo, unchanged.
get_filename_component(STRIDE_SRC ${CMAKE_CURRENT_LIST_DIR}/../../src ABSOLUTE)

add_executable(motor_controller main.cpp)
set_target_properties(motor_controller PROPERTIES SUFFIX .elf)
target_include_directories(motor_controller PRIVATE ${CMAKE_CURRENT_LIST_DIR} ${STRIDE_SRC})
target_compile_definitions(motor_controller PRIVATE F_CPU=${STRIDE_FW_F_CPU}
  STRIDE_FW_CONTROL_HZ=${STRIDE_FW_CONTROL_HZ} STRIDE_FW_LINK_HZ=${STRIDE_FW_LINK_HZ}
  STRIDE_FW_BUS_SENSE=$<BOOL:${STRIDE_FW_BUS_SENSE}> STRIDE_FW_BUS_DIVIDER=${STRIDE_FW_BUS_DIVIDER})
# gnu++11: avr-g++ 5.4 with avr-libc (no libstdc++); no heap, exceptions or RTTI anywhere.
# -O2, not -Os: measured 35 % faster decode and telemetry (flash is not the constraint, CPU is).
target_compile_options(motor_controller PRIVATE -mmcu=${STRIDE_FW_MCU} -std=gnu++11 -O2
  -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics
  -Wall -Wextra -Wdouble-promotion -Werror)
target_link_options(motor_controller PRIVATE -mmcu=${STRIDE_FW_MCU} -Wl,--gc-sections)
# avr-libc's assembly float routines (libm) rather than libgcc's generic soft float.
target_link_libraries(motor_controller PRIVATE m)

add_custom_command(TARGET motor_controller POST_BUILD
  COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:motor_controller>
          ${CMAKE_CURRENT_BINARY_DIR}/motor_controller.hex
  COMMAND ${AVR_SIZE} -C --mcu=${STRIDE_FW_MCU} $<TARGET_FILE:motor_controller>
  COMMENT "motor_controller.hex; flash (Program) and RAM (Data) use:")

# Flash through the Mega's stk500v2 bootloader (the board resets into it when the port opens).
if(AVRDUDE)
  add_custom_target(flash
    COMMAND ${AVRDUDE} -p ${STRIDE_FW_MCU} -c wiring -P ${AVRDUDE_PORT} -b 115200 -D
            -U flash:w:${CMAKE_CURRENT_BINARY_DIR}/motor_controller.hex:i
    DEPENDS motor_controller
    COMMENT "avrdude -> ${AVRDUDE_PORT}")
endif()
