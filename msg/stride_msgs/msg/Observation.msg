# Everything the robot measures in one control cycle (stride::Observation), SI units.
std_msgs/Header header
float64 time                     # s, the back-end's clock (exact; header.stamp is the same time)
float64[4] joint_position        # rad, from encoder counts
float64[4] joint_velocity        # rad/s, as the motor controller estimates it
float64 pelvis_pitch             # rad, pelvis IMU orientation filter, +y rotation
float64 pelvis_pitch_rate        # rad/s, pelvis IMU gyro y
float64[3] pelvis_accel          # m/s^2, pelvis frame
float64 boom_forward_speed       # m/s, boom IMU yaw rate x boom radius
bool contact_right
bool contact_left
float64 bus_voltage              # V
bool link_ok
