# Runtime tests: the loop, pacing, the log ring and the metrics alone (fakes, an injected clock,
# hand-worked series); then whole simulated runs through the builtin registry, their run folder
# and determinism.
stride_add_test(runtime_loop_test SOURCES loop_test.cpp LIBS stride_runtime)
# The metrics against series worked out by hand, and the outcome of a run.
stride_add_test(runtime_metrics_test SOURCES metrics_test.cpp
  LIBS stride_runtime nlohmann_json::nlohmann_json)
stride_add_test(runtime_test SOURCES scenario_run_test.cpp
  LIBS stride_builtin nlohmann_json::nlohmann_json)
target_compile_definitions(runtime_test PRIVATE
                           STRIDE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# --- experiments_test: the paper's experiments as scenarios (push, terrain, stepping in place) ---
stride_add_test(experiments_test SOURCES experiments_test.cpp
  LIBS stride_builtin nlohmann_json::nlohmann_json)
# --- end experiments_test ---

# --- runtime_fault_test: fault trials (sim.faults) run as stride sim runs them, and their validation ---
stride_add_test(runtime_fault_test SOURCES fault_run_test.cpp
  LIBS stride_builtin nlohmann_json::nlohmann_json)
# --- end runtime_fault_test ---

# Its own executable: it replaces the global operator new to count allocations.
stride_add_test(runtime_no_alloc_test SOURCES no_alloc_test.cpp
                ${CMAKE_SOURCE_DIR}/tests/support/update_allocations.cpp LIBS stride_builtin)
