# Host-side hardware tests, no devices needed: ptys with a fake Arduino (the firmware's own logic
# on a host thread), a register-level fake ICM-20948, a fake GPIO line source.
add_library(stride_hw_fakes STATIC fake_arduino.cpp)
target_link_libraries(stride_hw_fakes PUBLIC stride_protocol stride_servo util)
target_include_directories(stride_hw_fakes PUBLIC ${CMAKE_SOURCE_DIR}/firmware
                           ${CMAKE_CURRENT_SOURCE_DIR})

stride_add_test(hw_serial_test SOURCES serial_link_test.cpp propeller_config_test.cpp
  LIBS stride_hw stride_hw_fakes util)
stride_add_test(hw_sensors_test SOURCES sensors_test.cpp realtime_test.cpp
  LIBS stride_hw stride_hw_fakes)
stride_add_test(hw_robot_test SOURCES hardware_robot_test.cpp LIBS stride_hw stride_hw_fakes stride_runtime)
# The CLI end to end: the fake Arduino in the test process, `stride` as a child process.
stride_add_test(hw_cli_test SOURCES hw_cli_test.cpp LIBS stride_hw_fakes nlohmann_json::nlohmann_json)
target_compile_definitions(hw_cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(hw_cli_test stride)
# The done-criterion against the real firmware in simavr (tools/simavr_host, tests/simavr build the
# ELF): ~12 s of real time, labelled long.
find_program(STRIDE_AVR_GXX avr-g++)
if(STRIDE_HAVE_SIMAVR AND STRIDE_AVR_GXX)
  # The same cache entry as tests/simavr's (whichever is configured first defines it).
  set(STRIDE_FW_CONTROL_HZ 1000 CACHE STRING "motor-controller servo rate of the FIL build")
  set(STRIDE_FW_LINK_HZ 500 CACHE STRING "motor-controller telemetry/command rate of the FIL build")
  # One ctest entry (not gtest-discovered) so that it can carry its label and timeout.
  add_executable(hw_simavr_test hw_simavr_test.cpp)
  target_link_libraries(hw_simavr_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  add_test(NAME hw_simavr_test COMMAND hw_simavr_test)
  target_compile_definitions(hw_simavr_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>"
    STRIDE_SIMAVR_HOST="$<TARGET_FILE:stride_simavr_host>"
    STRIDE_MC_ELF="${CMAKE_BINARY_DIR}/firmware/motor_controller/motor_controller.elf"
    STRIDE_FW_LINK_HZ=${STRIDE_FW_LINK_HZ})
  add_dependencies(hw_simavr_test stride stride_simavr_host stride_fw_motor_controller)
  # `stride node propellers` against the propeller firmware ELF in simavr, over DDS (isolated).
  add_executable(hw_propeller_node_test hw_propeller_node_test.cpp)
  # Also the dry-run launch file (config/launch/hardware_dry_run.yaml) with the fake Arduino.
  target_link_libraries(hw_propeller_node_test PRIVATE stride_hw stride_hw_fakes stride_bus
                        stride_log GTest::gtest_main)
  target_compile_definitions(hw_propeller_node_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>"
    STRIDE_CONFIG_DIR="${STRIDE_CONFIG_DIR}"
    STRIDE_SIMAVR_HOST="$<TARGET_FILE:stride_simavr_host>"
    STRIDE_DIST_ELF="${CMAKE_BINARY_DIR}/firmware/disturbance/disturbance.elf")
  add_test(NAME hw_propeller_node_test COMMAND sh ${CMAKE_SOURCE_DIR}/tests/bus/isolated.sh
                                               $<TARGET_FILE:hw_propeller_node_test>)
  add_dependencies(hw_propeller_node_test stride stride_simavr_host stride_fw_disturbance)
  set_tests_properties(hw_propeller_node_test PROPERTIES LABELS "simavr" TIMEOUT 60
                       RUN_SERIAL TRUE)
  # Alone: simavr must keep real time, which a parallel test on 2 cores can prevent.
  set_tests_properties(hw_simavr_test PROPERTIES LABELS "long;simavr" TIMEOUT 60 RUN_SERIAL TRUE)
endif()
# `stride node hardware` + `stride node controller` over DDS against the fake Arduino; inside
# tests/bus/isolated.sh like every DDS test (own network namespace, private /dev/shm).
add_executable(hw_node_test hw_node_test.cpp)
target_link_libraries(hw_node_test PRIVATE stride_hw_fakes stride_bus nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(hw_node_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_test(NAME hw_node_test COMMAND sh ${CMAKE_SOURCE_DIR}/tests/bus/isolated.sh
                                   $<TARGET_FILE:hw_node_test>)
set_tests_properties(hw_node_test PROPERTIES TIMEOUT 60)
add_dependencies(hw_node_test stride)
