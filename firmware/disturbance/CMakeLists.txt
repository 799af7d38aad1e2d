# STRIDE disturbance-rig firmware (Arduino Uno, ATmega328P): two DShot300 ESCs, wire protocol at
# 250 kbaud. A stand-alone AVR build:
#   cmake -S firmware/disturbance -B build/disturbance \
#         -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/avr-toolchain.cmake
#   cmake --build build/disturbance         # disturbance.elf / .hex, prints flash/RAM use
#   cmake --build build/disturbance --target flash [-DAVRDUDE_PORT=/dev/ttyACM0]
cmake_minimum_required(VERSION 3.20)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE ${CMAKE_CURRENT_LIST_DIR}/../cmake/avr-toolchain.cmake)
endif()
project(stride_disturbance CXX)

set(STRIDE_FW_MCU atmega328p CACHE STRING "AVR part")
set(STRIDE_FW_F_CPU 16000000UL CACHE STRING "CPU clock (Hz)")
set(AVRDUDE_PORT /dev/ttyACM0 CACHE STRING "serial port of the Uno's bootloader")
get_filename_component(STRIDE_SRC ${CMAKE_CURRENT_LIST_DIR}/../../src ABSOLUTE)

add_executable(disturbance main.cpp)
set_target_properties(disturbance PROPERTIES SUFFIX .elf)
# ring_buffer.h and markers.h are the motor controller's.
target_include_directories(disturbance PRIVATE ${CMAKE_CURRENT_LIST_DIR}
  ${CMAKE_CURRENT_LIST_DIR}/../motor_controller ${STRIDE_SRC})
target_compile_definitions(disturbance PRIVATE F_CPU=${STRIDE_FW_F_CPU})
target_compile_options(disturbance PRIVATE -mmcu=${STRIDE_FW_MCU} -std=gnu++11 -O2
  -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics
  -Wall -Wextra -Wdouble-promotion -Werror)
target_link_options(disturbance PRIVATE -mmcu=${STRIDE_FW_MCU} -Wl,--gc-sections)
target_link_libraries(disturbance PRIVATE m)

add_custom_command(TARGET disturbance POST_BUILD
  COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:disturbance>
          ${CMAKE_CURRENT_BINARY_DIR}/disturbance.hex
  COMMAND ${AVR_SIZE} -C --mcu=${STRIDE_FW_MCU} $<TARGET_FILE:disturbance>
  COMMENT "disturbance.hex; flash (Program) and RAM (Data) use:")

# The Uno's optiboot bootloader: 115200 baud, protocol arduino.
if(AVRDUDE)
  add_custom_target(flash
    COMMAND ${AVRDUDE} -p ${STRIDE_FW_MCU} -c arduino -P ${AVRDUDE_PORT} -b 115200 -D
            -U flash:w:${CMAKE_CURRENT_BINARY_DIR}/disturbance.hex:i
    DEPENDS disturbance
    COMMENT "avrdude -> ${AVRDUDE_PORT}")
endif()
