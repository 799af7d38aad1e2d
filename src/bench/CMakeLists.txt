# stride_bench: the measurements behind `stride bench` (controller tick, closed loop, bare
# mj_step, logging cost), on the scenario's generated model.
add_library(stride_bench STATIC bench_measure.cpp bench_log.cpp)
target_link_libraries(stride_bench PUBLIC stride_builtin)
