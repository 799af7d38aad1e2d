# The tutorial's example controller, run in the simulation (~10 s of CPU).
stride_add_test(examples_test SOURCES raibert_walker_test.cpp LIBS stride_builtin)
# Its own executable: it replaces the global operator new to count allocations.
stride_add_test(examples_no_alloc_test SOURCES raibert_no_alloc_test.cpp
                ${CMAKE_SOURCE_DIR}/tests/support/update_allocations.cpp LIBS stride_builtin)
