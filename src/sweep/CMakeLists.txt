# stride_sweep: sweep files expanded into cells, cells run as child processes (parallel,
# resumable, sharded), the results table (`stride sweep`, docs/sweep.md).
add_library(stride_sweep STATIC sweep_spec.cpp sweep_runner.cpp sweep_table.cpp)
target_link_libraries(stride_sweep PUBLIC stride_builtin nlohmann_json::nlohmann_json)
