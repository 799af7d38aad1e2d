# --- sim_sensors_test: sensor models (stride_sim_sensors) ---
stride_add_test(sim_sensors_test SOURCES sensor_models_test.cpp LIBS stride_sim_sensors)
# --- end sim_sensors_test ---
