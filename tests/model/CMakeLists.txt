# model_test: planar model and generated MJCF, checked against MuJoCo 2.2.2; the rig description.
stride_add_test(model_test
  SOURCES planar_model_test.cpp mjcf_test.cpp rig_description_test.cpp model_test_support.cpp
  LIBS stride_model stride_sim_loader)
