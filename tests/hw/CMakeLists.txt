# Host-side hardware tests, no devices needed: ptys with a fake Arduino (the firmware's own logic
# on a host thread), a register-level fake ICM-20948, a fake GPIO line source.
add_library(stride_hw_fakes STATIC fake_arduino.cpp)
target_link_libraries(stride_hw_fakes PUBLIC stride_protocol stride_servo util)
target_include_directories(stride_hw_fakes PUBLIC ${CMAKE_SOURCE_DIR}/firmware
                           ${CMAKE_CURRENT_SOURCE_DIR})

stride_add_test(hw_serial_test SOURCES serial_link_test.cpp LIBS stride_hw stride_hw_fakes util)
stride_add_test(hw_sensors_test SOURCES sensors_test.cpp LIBS stride_hw stride_hw_fakes)
stride_add_test(hw_robot_test SOURCES hardware_robot_test.cpp LIBS stride_hw stride_hw_fakes)
# The CLI end to end: the fake Arduino in the test process, `stride` as a child process.
stride_add_test(hw_cli_test SOURCES hw_cli_test.cpp LIBS stride_hw_fakes nlohmann_json::nlohmann_json)
target_compile_definitions(hw_cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(hw_cli_test stride)
