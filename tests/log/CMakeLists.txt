# Log layer: MCAP writer/reader, McapLog.
stride_add_test(log_test SOURCES mcap_test.cpp
  LIBS stride_log)
# `stride log info|export-csv` and the run folder's log.mcap, through the built tool.
stride_add_test(log_cli_test SOURCES log_cli_test.cpp)
target_compile_definitions(log_cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(log_cli_test stride)
# Independent check of log.mcap with npm @mcap/core + @foxglove/rosmsg2-serialization (Node), on a
# finished run and on a run killed with kill -9 (skipped with 77 only when node is missing).
foreach(mode full kill)
  add_test(NAME log_mcap_node_${mode}_test
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mcap_node_check.sh ${mode} $<TARGET_FILE:stride>
                   ${STRIDE_CONFIG_DIR}/scenarios/rigid_walk.yaml)
  set_tests_properties(log_mcap_node_${mode}_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# Its own executable: it replaces the global operator new to count allocations.
stride_add_test(log_no_alloc_test SOURCES no_alloc_test.cpp LIBS stride_log)
