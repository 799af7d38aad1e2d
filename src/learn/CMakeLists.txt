# stride_learn: the learning environment's core (one simulated robot stepped by a policy's
# actions, and a batch of them), under the Python module's stride.envs (python/, docs/python.md).
add_library(stride_learn STATIC walk_env.cpp)
target_link_libraries(stride_learn PUBLIC stride_evaluate stride_builtin stride_policy)
