# Tests of the `stride` command-line tool: they run the built executable (STRIDE_EXE).
# --- bench_test: `stride bench` end to end (JSON keys, closed loop vs bare mj_step, exit codes) ---
stride_add_test(bench_test SOURCES bench_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(bench_test stride)
# --- end bench_test ---
# --- cli_args_test: the option parser and every command's arguments, without running one ---
stride_add_test(cli_args_test SOURCES cli_args_test.cpp LIBS stride_cli)
target_compile_definitions(cli_args_test PRIVATE STRIDE_VERSION="${PROJECT_VERSION}")
# --- end cli_args_test ---
# --- cli_test: `stride sim` / `stride help` as a user runs them (exit codes, stdout, stderr, files) ---
stride_add_test(cli_test SOURCES cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(cli_test stride)
# --- end cli_test ---
# --- sweep_test: `stride sweep` end to end (table, resume, fail-fast validation, shards, Ctrl-C) ---
stride_add_test(sweep_test SOURCES sweep_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(sweep_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(sweep_test stride)
# --- end sweep_test ---
# --- report_test: `stride report` end to end (run and sweep folders, PNG/SVG, index.html, exit codes) ---
stride_add_test(report_test SOURCES report_test.cpp)
target_compile_definitions(report_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(report_test stride)
# The report in a real browser: headless chromium loads index.html and every figure (skipped
# with exit code 77 without /usr/bin/chromium or python3-matplotlib).
add_test(NAME report_browser_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.sh $<TARGET_FILE:stride>)
set_tests_properties(report_browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# --- end report_test ---
# --- page and serve: `stride page`, `stride serve`, the run page in headless chromium ---
stride_add_test(page_test SOURCES page_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(page_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(page_test stride)
stride_add_test(serve_test SOURCES serve_test.cpp LIBS stride_web)
# Skipped (exit 77) only without /usr/bin/chromium; without node or tools/web/node_modules it
# fails (both are installed by scripts/install-deps.sh).
find_program(STRIDE_NODE_FOR_TESTS node)
add_test(NAME runpage_browser_test
         COMMAND ${STRIDE_NODE_FOR_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/runpage_browser_test.mjs
                 $<TARGET_FILE:stride> ${CMAKE_SOURCE_DIR}/tools/web/node_modules)
set_tests_properties(runpage_browser_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# --- end page and serve ---
# --- evaluate_cli_test: `stride evaluate` end to end (scorecard, resume, shards, bad input, and the
# shipped benchmark's --quick battery, which CI runs this way) ---
stride_add_test(evaluate_cli_test SOURCES evaluate_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(evaluate_cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>"
                                                     STRIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(evaluate_cli_test stride)
# --- end evaluate_cli_test ---
