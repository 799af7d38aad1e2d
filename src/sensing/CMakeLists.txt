# stride_sensing: what the host makes of its raw sensors -- the pelvis pitch filter, the boom's
# forward speed, the foot-switch debouncer -- and the checks it latches faults on. The hardware
# back-end runs it on the real IMUs and switches, the simulation on simulated ones: one source, so
# the two cannot differ.
add_library(stride_sensing STATIC estimators.cpp host_checks.cpp)
target_include_directories(stride_sensing PUBLIC ${STRIDE_SRC})
target_compile_features(stride_sensing PUBLIC cxx_std_20)
target_link_libraries(stride_sensing PUBLIC stride_core)
