# --- evaluate_test: benchmark files, trial expansion and draws, judging, Wilson intervals, the
# scorecard's headline numbers (no simulation runs: `stride evaluate` end to end is in tests/app) ---
stride_add_test(evaluate_test SOURCES evaluate_test.cpp LIBS stride_evaluate)
# --- end evaluate_test ---
