add_library(stride_config STATIC config.cpp)
target_link_libraries(stride_config PUBLIC stride_core yaml-cpp)
# The shipped configuration tree, searched after the working directory's config/.
target_compile_definitions(stride_config PRIVATE STRIDE_CONFIG_DIR="${STRIDE_CONFIG_DIR}")
