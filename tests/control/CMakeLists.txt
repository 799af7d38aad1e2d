# Control-layer tests. Each executable lives in its own delimited block; add new ones below.

# ---- control_s2s_test: H-LIP, adaptive S2S, Bezier gait outputs, touchdown rules --------------
stride_add_test(control_s2s_test
  SOURCES hlip_test.cpp adaptive_s2s_test.cpp bezier_test.cpp touchdown_test.cpp
  LIBS stride_control_s2s
)
# ---- end control_s2s_test ---------------------------------------------------------------------

stride_add_test(control_walking_test SOURCES ik_test.cpp LIBS stride_control)

# ---- control_controller_test: gravity compensation, LIP estimator, walking controller ---------
stride_add_test(control_controller_test
  SOURCES gravity_compensation_test.cpp lip_estimator_test.cpp walking_controller_test.cpp
  LIBS stride_control
)
# ---- end control_controller_test --------------------------------------------------------------
