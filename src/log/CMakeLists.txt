# stride_log: CDR encoders for stride's ROS 2 messages, the MCAP writer/reader and McapLog.
# The ros2msg schema text is generated from msg/ at configure time (re-run when a .msg changes).
include(${CMAKE_CURRENT_SOURCE_DIR}/msg_schemas.cmake)
set(STRIDE_LOG_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
stride_msg_schemas(${CMAKE_SOURCE_DIR}/msg ${STRIDE_LOG_GENERATED}/log/msg_schemas.hpp
  stride_msgs/Observation stride_msgs/JointCommand sensor_msgs/JointState sensor_msgs/Imu
  stride_msgs/ContactState stride_msgs/WalkingState stride_msgs/SimTruth
  geometry_msgs/WrenchStamped)

add_library(stride_log STATIC ros_messages.cpp crc32.cpp mcap_writer.cpp mcap_reader.cpp
            mcap_log.cpp msg_flatten.cpp)
find_package(ZLIB REQUIRED)
# Chunk compression (log.mcap.compression: zstd); Debian's libzstd-dev ships a CMake config.
find_package(zstd CONFIG REQUIRED)
target_link_libraries(stride_log PUBLIC stride_core PRIVATE ZLIB::ZLIB zstd::libzstd_shared)
target_include_directories(stride_log PRIVATE ${STRIDE_LOG_GENERATED})
