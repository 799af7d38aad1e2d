# The walking controller's state each cycle (stride::ControllerState).
uint8 HOLD=0
uint8 TOUCHDOWN=1
uint8 WALKING=2
uint8 STOPPED=3
uint8 FALLEN=4
uint8 STANCE_RIGHT=0
uint8 STANCE_LEFT=1
std_msgs/Header header
uint8 walk_state
uint8 stance
int32 steps
float64 phase_time               # s since the current step began
float64 velocity_desired         # m/s
float64 velocity_command         # m/s, what the step planner uses
float64[5] output_desired        # com_x, com_z, swing_x, swing_z (m), pitch (rad)
float64[5] output_actual
float64 hlip_p                   # m, COM x relative to the stance foot
float64 hlip_v                   # m/s
float64 hlip_p_pred              # m, predicted pre-impact p
float64 hlip_v_pred              # m/s
float64 step_length              # m, commanded for the step in progress
float64 last_step_length         # m, realised at the last touchdown
float64 ik_error
int32 ik_iterations
bool ik_ok
float64[4] q_des                 # rad
float64[4] qd_des                # rad/s
float64[4] tau_ff                # N·m
uint32 fault_flags
