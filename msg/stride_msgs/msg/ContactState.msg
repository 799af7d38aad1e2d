# Foot contact switches, debounced.
std_msgs/Header header
bool right
bool left
