# stride_runtime: the loop, pacing, metrics, the run folder and its logs. It knows only the core
# interfaces: no MuJoCo, GL or DDS (checked by tools/check_layers.sh).
add_library(stride_runtime STATIC loop.cpp pacer.cpp metrics.cpp csv_log.cpp async_sink.cpp
            run_folder.cpp scenario.cpp)
find_package(Threads REQUIRED)
target_link_libraries(stride_runtime PUBLIC stride_core stride_config stride_model stride_log
                      nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
