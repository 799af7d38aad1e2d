# The real robot (stride hw): devices, drivers and real-time options (docs/hardware.md).
# Robot geometry (boom radius, encoder counts/rev, joint limits, motor constants) and what the
# host makes of its sensors (pitch filter, boom-speed low-pass, contact-switch debounce: the
# simulation runs the same) come from the robot description, not from here; the control rate
# from the controller.
serial:
  device: /dev/ttyACM0       # the Mega's USB serial (16U2 bridge)
  baud: 1000000              # exact at 16 MHz with U2X (docs/protocol.md)
  exclusive: true            # flock + TIOCEXCL: no second program on the port
  first_telemetry_timeout_s: 3.0   # a first open after plug-in resets the Mega: bootloader ~2 s
  ack_timeout_s: 0.2         # Config / Arm / SetZero must be acknowledged within this
  telemetry_timeout_s: 0.02  # no telemetry for this long -> link_ok false (fault)
  reconnect_interval_s: 0.2  # while the port is gone, try to re-open it this often
  link_rate_hz: 500          # the firmware's link (STRIDE_FW_LINK_HZ): one JointCommand sent and
                             # one telemetry frame per 1/500 s; its servo runs at 1 kHz and
                             # extrapolates q_des between commands. It must divide the control
                             # rate; sending faster than the firmware consumes overflows its RX
                             # buffer (docs/firmware.md, CPU budget). Same as sim.motors.link_rate_hz.
# Sent to the firmware once per connection as its Config message.
firmware:
  watchdog_timeout_ms: 50          # no valid JointCommand this long -> motors off, fault latched
  velocity_window_samples: 10      # firmware velocity estimator: difference over N cycles
  velocity_cutoff_hz: 100.0        # then a first-order low-pass
  encoder_invert: [0, 0, 0, 0]     # 1: joint counts backwards (joint order rh, rk, lh, lk)
  motor_invert: [0, 0, 0, 0]       # 1: motor turns the wrong way
  limit_margin_rad: 0.2            # servo falls back to damping this far past a joint limit
i2c:
  bus: /dev/i2c-1
  pelvis_imu:                      # SparkFun ICM-20948 on the pelvis (upstream: 0x69)
    address: 0x69
    axes: [x, y, z]                # robot x, y, z = these chip axes ('-x' flips one)
    gyro_range_dps: 500            # 250 | 500 | 1000 | 2000
    accel_range_g: 4               # 2 | 4 | 8 | 16
    # GYRO_DLPFCFG 7: 361.4 Hz bandwidth (datasheet table 16); the pitch filter integrates it, and
    # a narrower one delays the pitch (robot.sensors.pelvis_imu.gyro_lowpass_hz says the same).
    gyro_dlpf: 7
    accel_dlpf: 3                  # ACCEL_DLPFCFG 3: 50.4 Hz bandwidth (datasheet table 18)
    sample_rate_divider: 0         # ODR = 1125 Hz / (1 + divider)
  boom_imu:                        # ICM-20948 on the boom (upstream: 0x68); its z is the yaw
    address: 0x68
    axes: [x, y, z]
    gyro_range_dps: 250
    accel_range_g: 2
    gyro_dlpf: 3
    accel_dlpf: 3
    sample_rate_divider: 0
  boom_speed_sign: 1               # -1 if walking forward reads a negative yaw rate
  imu_max_failed_reads: 3          # consecutive failed reads before the IMU counts as lost
gyro_calibration:                  # at the start of every run, robot held still
  duration_s: 1.0
  max_std_radps: 0.02              # more motion than this: not still, keep the saved bias
gpio:
  chip: gpiochip0
  right_foot_line: 16              # BCM 16 (upstream wiringPi 27), HIGH = pressed
  left_foot_line: 26               # BCM 26 (upstream wiringPi 25)
  active_low: false
  bias: pull_down                  # pull_down | pull_up | disable | as_is
realtime:
  sched_fifo: false                # true: SCHED_FIFO (needs root or CAP_SYS_NICE)
  priority: 80
  lock_memory: false               # true: mlockall
  cpu: -1                          # pin the loop to this CPU (-1: no pinning)
safety:
  stop_cycles: 10                  # stop commands sent at the end, after Ctrl-C or a fault (>= 5)
  stop_damping_kd_Nms_per_rad: 1.0 # the stop command: damping mode with this kd
  max_joint_speed_radps: 30.0      # faster = implausible sensor -> fault
  joint_range_margin_rad: 0.5      # beyond the robot's joint range + this = implausible
calibration:
  file: hw_calibration.yaml        # written by stride hw calibrate, read by stride hw
  pose_rad: [0.0, 0.0, 0.0, 0.0]   # the known pose of stride hw calibrate: legs straight, hanging
# The link to the disturbance rig's Arduino Uno (firmware/disturbance, `stride node propellers`).
# The rig itself (thrust curve, directions) is config/rig/default.yaml: one rig for sim and hw.
propellers:
  device: /dev/ttyUSB0       # the Uno's USB serial
  baud: 250000               # the firmware's rate (firmware/disturbance/main.cpp: why 250 kbaud)
  exclusive: true
  first_telemetry_timeout_s: 3.0   # opening the port resets the Uno: bootloader ~1 s
  ack_timeout_s: 0.2         # PropellerConfig / Arm must be acknowledged within this
  telemetry_timeout_s: 0.1   # no telemetry this long -> link lost, the node stops
  failsafe_ms: 50            # firmware: no PropellerCommand this long -> thrust 0, disarmed (<= 100)
  command_period_s: 0.01     # PropellerCommand this often (at most half of failsafe_ms)
  request_timeout_s: 0.5     # no force request on the bus this long -> zero thrust
  ramp_N_per_s: 50.0         # firmware thrust slew limit
