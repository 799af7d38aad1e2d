# stride_evaluate: benchmark files expanded into seeded trials run by the sweep machinery, and
# their scorecard (`stride evaluate`, docs/benchmark.md).
add_library(stride_evaluate STATIC benchmark.cpp scorecard.cpp)
target_link_libraries(stride_evaluate PUBLIC stride_sweep nlohmann_json::nlohmann_json)
