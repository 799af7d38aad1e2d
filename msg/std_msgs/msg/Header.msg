# ROS 2 std_msgs/msg/Header (no seq field, unlike ROS 1).
builtin_interfaces/Time stamp
string frame_id
