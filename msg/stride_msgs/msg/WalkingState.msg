# What every walking controller reports each cycle (stride::ControllerState). What a particular
# controller knows beyond this is on /stride/controller_telemetry (stride_msgs/ControllerTelemetry).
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
float64 last_step_length         # m, at the last touchdown
uint32 fault_flags
