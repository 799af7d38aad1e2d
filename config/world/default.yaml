# The world the robot walks in: what the simulation, the hardware's estimators and the metrics
# (costs of transport) share.
gravity_mps2: 9.81
