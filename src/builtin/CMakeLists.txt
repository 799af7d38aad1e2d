# stride_builtin: the registry of everything stride ships and the helpers that build a run.
add_library(stride_builtin STATIC builtin.cpp)
target_link_libraries(stride_builtin PUBLIC stride_runtime stride_registry stride_control
                      stride_example_controllers stride_pyctl stride_policy stride_sim stride_hw)
