# --- policy_test: the exported-policy evaluator and its file reader ---
stride_add_test(policy_test SOURCES mlp_test.cpp LIBS stride_policy)
