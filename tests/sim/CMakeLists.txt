# --- sim_sensors_test: sensor models (stride_sim_sensors) ---
stride_add_test(sim_sensors_test SOURCES sensor_models_test.cpp LIBS stride_sim_sensors
  stride_sensing)
# --- end sim_sensors_test ---
# --- sim_world_test: terrain track and disturbance rig (stride_sim, MuJoCo) ---
stride_add_test(sim_world_test SOURCES terrain_test.cpp propellers_test.cpp servo_link_test.cpp
  host_sensing_test.cpp model_error_test.cpp LIBS stride_sim)
# --- end sim_world_test ---
# --- sim_faults_test: fault injection, the simulated motor controller's watchdog and host ---
stride_add_test(sim_faults_test SOURCES faults_test.cpp LIBS stride_sim)
# --- end sim_faults_test ---
