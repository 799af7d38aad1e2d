# stride_msg: every message stride puts on the wire or in a log -- the topic table, ROS 2 type
# names, ros2msg schema text (generated from msg/ at configure time, re-run when a .msg changes),
# the CDR encoders/decoders of the core structs, and a schema-driven decoder of any message.
# Used by both src/log (MCAP) and src/bus (DDS).
include(${CMAKE_CURRENT_SOURCE_DIR}/msg_schemas.cmake)
set(STRIDE_MSG_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
stride_msg_schemas(${CMAKE_SOURCE_DIR}/msg ${STRIDE_MSG_GENERATED}/msg/msg_schemas.hpp
  stride_msgs/Observation stride_msgs/JointCommand sensor_msgs/JointState sensor_msgs/Imu
  stride_msgs/ContactState stride_msgs/WalkingState stride_msgs/SimTruth
  geometry_msgs/WrenchStamped std_msgs/Header)

add_library(stride_msg STATIC ros_messages.cpp msg_flatten.cpp)
target_link_libraries(stride_msg PUBLIC stride_core)
target_include_directories(stride_msg PRIVATE ${STRIDE_MSG_GENERATED})
