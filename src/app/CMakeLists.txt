add_executable(stride main.cpp cmd_sim.cpp cmd_bench.cpp bench_measure.cpp
               cmd_sweep.cpp sweep_spec.cpp sweep_runner.cpp sweep_table.cpp cmd_report.cpp
               cmd_hw.cpp)
target_link_libraries(stride PRIVATE stride_runtime stride_hw)
target_compile_definitions(stride PRIVATE STRIDE_CONFIG_DIR="${STRIDE_CONFIG_DIR}"
                                          STRIDE_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
# The tool lands at the top of the build tree: build/release/stride
set_target_properties(stride PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
