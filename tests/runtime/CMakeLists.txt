# Runtime tests: whole simulated runs through runtime::load_scenario / run_simulation, their run
# folder (summary.json, config.yaml, cycles.csv) and determinism. About 10 s of CPU in all.
stride_add_test(runtime_test SOURCES scenario_run_test.cpp
  LIBS stride_runtime nlohmann_json::nlohmann_json)
# --- experiments_test: the paper's experiments as scenarios (push, terrain, stepping in place) ---
stride_add_test(experiments_test SOURCES experiments_test.cpp
  LIBS stride_runtime nlohmann_json::nlohmann_json)
# --- end experiments_test ---

# Its own executable: it replaces the global operator new to count allocations.
stride_add_test(runtime_no_alloc_test SOURCES no_alloc_test.cpp
                ${CMAKE_SOURCE_DIR}/tests/support/update_allocations.cpp LIBS stride_runtime)
