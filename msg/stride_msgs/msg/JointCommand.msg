# Per-joint set-point for the joint servos (stride::JointCommand):
# tau = kp (position - q) + kd (velocity - qd) + effort, in mode ACTIVE.
uint8 MODE_DISABLED=0
uint8 MODE_DAMPING=1
uint8 MODE_ACTIVE=2
std_msgs/Header header
uint8 mode
float64[4] position              # rad
float64[4] velocity              # rad/s
float64[4] kp                    # N·m/rad
float64[4] kd                    # N·m·s/rad
float64[4] effort                # N·m, feed-forward torque
