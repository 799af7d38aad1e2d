add_executable(stride main.cpp cmd_sim.cpp cmd_bench.cpp bench_measure.cpp bench_log.cpp
               cmd_sweep.cpp sweep_spec.cpp sweep_runner.cpp sweep_table.cpp cmd_report.cpp
               cmd_log.cpp cmd_hw.cpp)
target_link_libraries(stride PRIVATE stride_runtime stride_hw)
# stride view / stride render / stride sim --video (src/render)
target_sources(stride PRIVATE cmd_view.cpp cmd_render.cpp video_command.cpp)
target_link_libraries(stride PRIVATE stride_viewer stride_render)
# DDS nodes and tools (src/bus)
target_sources(stride PRIVATE node_support.cpp cmd_node.cpp cmd_launch.cpp cmd_topic.cpp
                              cmd_bench_dds.cpp cmd_node_propellers.cpp)
target_link_libraries(stride PRIVATE stride_bus)
target_compile_definitions(stride PRIVATE STRIDE_CONFIG_DIR="${STRIDE_CONFIG_DIR}"
                                          STRIDE_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
# The tool lands at the top of the build tree: build/release/stride
set_target_properties(stride PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# --- run page and serve: `stride page`, `stride serve` (bundle: tools/web/runpage/) ---
include(${CMAKE_SOURCE_DIR}/tools/web/runpage/runpage.cmake)
target_sources(stride PRIVATE cmd_page.cpp run_page.cpp http_server.cpp)
target_compile_definitions(stride PRIVATE STRIDE_RUNPAGE_TEMPLATE="${STRIDE_RUNPAGE_TEMPLATE}")
if(STRIDE_HAVE_RUNPAGE)
  add_dependencies(stride stride_runpage)
endif()
# --- end run page ---
