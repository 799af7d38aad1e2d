# stride launch config/launch/sim_controller.yaml
# The simulation and the walking controller as two processes talking over DDS (ROS 2 topics);
# the sim node writes the run folder runs/rigid_walk/. Ctrl-C stops both.
launch:
  name: sim_controller
  # After Ctrl-C (or when a node fails): SIGINT to every node, SIGKILL to those still running
  # after this long.
  stop_timeout_s: 5
  nodes:
    - name: sim
      args: [node, sim, rigid_walk]
    - name: controller
      args: [node, controller, rigid_walk]
