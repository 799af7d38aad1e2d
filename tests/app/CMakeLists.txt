# Tests of the `stride` command-line tool: they run the built executable (STRIDE_EXE).
# --- bench_test: `stride bench` end to end (JSON keys, closed loop vs bare mj_step, exit codes) ---
stride_add_test(bench_test SOURCES bench_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(bench_test stride)
# --- end bench_test ---
# --- cli_test: `stride sim` / `stride help` as a user runs them (exit codes, stdout, stderr, files) ---
stride_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(cli_test stride)
# --- end cli_test ---
