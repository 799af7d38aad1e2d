# The tutorial's example controller, run in the simulation (~10 s of CPU).
stride_add_test(examples_test SOURCES raibert_walker_test.cpp LIBS stride_runtime)
