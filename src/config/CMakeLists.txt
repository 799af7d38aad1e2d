add_library(stride_config STATIC config.cpp)
target_link_libraries(stride_config PUBLIC stride_core yaml-cpp)
