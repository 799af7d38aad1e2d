# The host's sensor processing (src/sensing), shared by the hardware and the simulation.
stride_add_test(sensing_test SOURCES estimators_test.cpp host_checks_test.cpp LIBS stride_sensing)
