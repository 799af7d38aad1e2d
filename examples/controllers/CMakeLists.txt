# The example controller of docs/tutorials/write-a-controller.md (`controller.type: raibert`).
add_library(stride_example_controllers STATIC raibert_walker.cpp register_controllers.cpp)
target_include_directories(stride_example_controllers PUBLIC ${CMAKE_SOURCE_DIR}/examples)
target_link_libraries(stride_example_controllers PUBLIC stride_control)
