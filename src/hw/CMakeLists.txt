# stride_hw: the real robot's back-end (docs/hardware.md): serial link, protocol client, IMUs over
# i2c-dev, contact switches over libgpiod, the HardwareRobot and its real-time pacing.
add_library(stride_hw STATIC serial_port.cpp serial_baud.cpp protocol_client.cpp)
target_link_libraries(stride_hw PUBLIC stride_core stride_protocol)
