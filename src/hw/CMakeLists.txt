# stride_hw: the real robot's back-end (docs/hardware.md): serial link, protocol client, IMUs over
# i2c-dev, contact switches over libgpiod, the HardwareRobot and its real-time pacing.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiodcxx)
add_library(stride_hw STATIC serial_port.cpp serial_baud.cpp protocol_client.cpp i2c_bus.cpp
            icm20948.cpp gpio_input.cpp realtime.cpp hw_params.cpp
            hardware_robot.cpp propeller_client.cpp register_backend.cpp)
target_link_libraries(stride_hw PUBLIC stride_core stride_protocol stride_servo stride_model
                      stride_config stride_registry stride_sensing PRIVATE PkgConfig::GPIOD)
