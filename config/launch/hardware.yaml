# stride launch config/launch/hardware.yaml
# The real robot: the hardware node (the Mega over USB serial, the IMUs, the foot switches), the
# disturbance rig's propeller node (the Uno) and the walking controller, as three processes on
# DDS (docs/hardware.md, "On the bus"). The hardware node writes runs/rigid_walk_hw/ and arms the
# motor firmware at the controller's first command; when its run ends (duration, fall, fault,
# lost controller) the launch stops the others. Ctrl-C stops all: damping + Disarm on the robot,
# zero thrust + Disarm on the rig. Dry run first: config/launch/hardware_dry_run.yaml.
#
# Devices and settings come from config/hw/default.yaml; change them there, or for one run add
# arguments without editing this file, e.g.
#   stride launch config/launch/hardware.yaml \
#     --set 'launch.nodes.0.extra_args=[--set, hw.serial.device=/dev/ttyACM1]'
# (nodes.0 hardware, nodes.1 propellers, nodes.2 controller; a --duration must go to both the
# hardware node and the controller, which evaluate the same end-of-run rule).
launch:
  name: hardware
  # After Ctrl-C (or when a node fails): SIGINT to every node, SIGKILL to those still running
  # after this long. The nodes' own stop (10 damping commands, Disarm, acknowledgements) takes
  # well under a second.
  stop_timeout_s: 5
  nodes:
    - name: hardware
      args: [node, hardware, rigid_walk]
      extra_args: []
      # Its end is the run's end: the propeller node would otherwise hold the rig until Ctrl-C.
      required: true
    - name: propellers
      args: [node, propellers]
      extra_args: []
    - name: controller
      args: [node, controller, rigid_walk]
      extra_args: []
