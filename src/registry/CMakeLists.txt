# stride_registry: names -> factories for controllers and back-ends (no concrete one in here).
add_library(stride_registry STATIC registry.cpp)
target_link_libraries(stride_registry PUBLIC stride_core stride_config stride_model)
