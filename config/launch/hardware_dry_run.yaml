# stride launch config/launch/hardware_dry_run.yaml
# hardware.yaml with the hardware node in --dry-run: the whole stack runs (Config, the 1 kHz loop,
# controller over DDS, run folder runs/rigid_walk_hw/) but the motor firmware is never armed and
# every joint command goes out with mode disabled; absent sensors get stand-ins (printed). The
# propeller node runs as on the real robot: it arms the rig at zero thrust, and nothing in this
# launch requests a force (the propellers turn only for a request on /stride/propeller_command).
# Extra arguments per node as in hardware.yaml (--set 'launch.nodes.N.extra_args=[...]').
# Test: tests/hw/hw_propeller_node_test.cpp (HwLaunch.*) runs this file against the fake Arduino
# and the propeller firmware in simavr.
launch:
  name: hardware_dry_run
  stop_timeout_s: 5
  nodes:
    - name: hardware
      args: [node, hardware, rigid_walk, --dry-run]
      extra_args: []
      required: true
    - name: propellers
      args: [node, propellers]
      extra_args: []
    - name: controller
      args: [node, controller, rigid_walk]
      extra_args: []
