# Control libraries. Each library lives in its own delimited block; add new ones below.

# ---- stride_control_s2s: H-LIP step-to-step model, adaptive S2S, Bezier gait outputs ----------
add_library(stride_control_s2s STATIC
  hlip.cpp
  adaptive_s2s.cpp
  bezier.cpp
  touchdown.cpp
)
target_link_libraries(stride_control_s2s PUBLIC Eigen3::Eigen stride_core)
# ---- end stride_control_s2s -------------------------------------------------------------------

# ---- stride_control: IK, gravity compensation, the walking controller ---------------------------
add_library(stride_control STATIC
  ik.cpp
  gravity_compensation.cpp
  walking_controller.cpp
  walking_params.cpp
  lip_estimator.cpp
  register_controllers.cpp
)
target_link_libraries(stride_control PUBLIC stride_control_s2s stride_model stride_config
                      stride_registry)
# ---- end stride_control -------------------------------------------------------------------------

add_subdirectory(servo)
