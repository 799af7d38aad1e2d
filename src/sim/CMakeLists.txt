# --- stride_sim_sensors: encoder, IMU, boom speed and contact switch models (no MuJoCo) ---
add_library(stride_sim_sensors STATIC sensor_models.cpp)
target_include_directories(stride_sim_sensors PUBLIC ${STRIDE_SRC})
target_compile_features(stride_sim_sensors PUBLIC cxx_std_20)
target_link_libraries(stride_sim_sensors PUBLIC stride_servo)
# --- end stride_sim_sensors ---
# --- stride_sim_loader: owning mjModel/mjData handles, MJCF from a string via the 2.2.2 VFS ---
add_library(stride_sim_loader STATIC mujoco_loader.cpp)
target_link_libraries(stride_sim_loader PUBLIC stride_core mujoco::mujoco)
# --- end stride_sim_loader ---

# ---- stride_sim: the MuJoCo back-end (physics + servo + sensors, lockstep) ----------------------
add_library(stride_sim STATIC mujoco_backend.cpp sim_params.cpp faults.cpp terrain.cpp propellers.cpp
            model_error.cpp register_backend.cpp)
target_link_libraries(stride_sim PUBLIC stride_sim_loader stride_sim_sensors stride_model
                      stride_servo stride_config stride_protocol stride_registry stride_sensing)
# ---- end stride_sim ----------------------------------------------------------------------------
