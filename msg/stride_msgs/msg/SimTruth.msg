# Ground truth and motor electrical state from the simulation (stride::Diagnostics).
# Never seen by a controller; for logs and metrics.
std_msgs/Header header
float64 base_x                   # m, boom pitch-axis position along the track
float64 base_z                   # m
float64 base_xd                  # m/s
float64 pitch                    # rad
float64 com_x                    # m
float64 com_z                    # m
float64 com_xd                   # m/s
float64[4] q                     # rad, true joint angles
float64[4] qd                    # rad/s
float64[4] torque                # N·m at the joint
float64[4] voltage               # V, applied terminal voltage
float64[4] current               # A
float64[2] foot_force            # N, normal force (right, left)
float64[2] foot_x                # m, contact point x
float64[2] foot_xd               # m/s, contact material-point velocity (slip)
float64[2] push_request          # N (x, z), scheduled
float64[2] push_force            # N (x, z), applied by the propellers
uint32 servo_flags
bool collapsed
