add_library(stride_model STATIC robot_description.cpp rig_description.cpp planar_model.cpp mjcf.cpp)
target_link_libraries(stride_model PUBLIC stride_core stride_config Eigen3::Eigen)
