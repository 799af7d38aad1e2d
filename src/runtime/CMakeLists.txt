add_library(stride_runtime STATIC loop.cpp metrics.cpp csv_log.cpp scenario.cpp)
target_link_libraries(stride_runtime PUBLIC stride_control stride_sim stride_config stride_log
                      nlohmann_json::nlohmann_json)
