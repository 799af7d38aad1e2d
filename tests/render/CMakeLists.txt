# --- render_test: offscreen frames (EGL) show the robot where the camera projects it; ffmpeg
# pipe and render settings fail clearly ---
stride_add_test(render_test SOURCES render_test.cpp LIBS stride_render stride_runtime)
# --- end render_test ---
