# ROS 2 sensor_msgs/msg/JointState: position rad, velocity rad/s, effort N·m.
std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
