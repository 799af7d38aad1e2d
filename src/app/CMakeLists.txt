# The `stride` command-line tool: one file per command; the libraries do the work.
# stride_cli: the one option parser (cli.cpp, on CLI11) and every command's arguments (args.cpp);
# the tool and tests/app/cli_args_test link it.
find_package(CLI11 CONFIG REQUIRED)
add_library(stride_cli STATIC cli.cpp args.cpp)
target_include_directories(stride_cli PUBLIC ${STRIDE_SRC})
# The argument structs hold runtime::Override; render::is_picture_key routes --set render.*.
target_link_libraries(stride_cli PUBLIC CLI11::CLI11 stride_runtime PRIVATE stride_render)
target_compile_definitions(stride_cli PRIVATE STRIDE_VERSION="${PROJECT_VERSION}")
add_executable(stride main.cpp cmd_sim.cpp cmd_bench.cpp cmd_sweep.cpp cmd_evaluate.cpp cmd_report.cpp cmd_log.cpp
               cmd_hw.cpp cmd_view.cpp cmd_render.cpp pictures.cpp cmd_page.cpp)
target_link_libraries(stride PRIVATE stride_cli stride_runtime stride_hw stride_sweep stride_evaluate stride_bench
                      stride_web stride_viewer stride_render)
# DDS nodes and tools (src/bus)
target_sources(stride PRIVATE node_support.cpp cmd_node.cpp cmd_launch.cpp cmd_topic.cpp
                              cmd_bench_dds.cpp cmd_node_propellers.cpp)
target_link_libraries(stride PRIVATE stride_bus)
target_compile_definitions(stride PRIVATE STRIDE_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools"
                                         STRIDE_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
# `stride bench` measures the Python environment too (python/stride/bench.py).
add_dependencies(stride stride_python)
# The tool lands at the top of the build tree: build/release/stride
set_target_properties(stride PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
