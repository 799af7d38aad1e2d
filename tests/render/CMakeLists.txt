# --- render_test: offscreen frames (EGL) show the robot where the camera projects it; ffmpeg
# pipe and render settings fail clearly ---
stride_add_test(render_test SOURCES render_test.cpp LIBS stride_render stride_builtin)
# --- end render_test ---
# --- render_cli_test: stride sim --video / stride render (ffprobe: size, fps, frames), stride view
# without a display, and their bad options ---
stride_add_test(render_cli_test SOURCES render_cli_test.cpp)
target_compile_definitions(render_cli_test PRIVATE STRIDE_EXE="$<TARGET_FILE:stride>")
add_dependencies(render_cli_test stride)
# stride view under Xvfb: a screenshot from outside (xwd -root) shows the robot; SIGTERM and
# --exit-after end it with exit code 0 (skipped with 77 without xvfb-run/xwd/xwdtopnm).
add_test(NAME view_xvfb_test
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/view_xvfb_test.sh $<TARGET_FILE:stride>)
set_tests_properties(view_xvfb_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# --- end render_cli_test / view_xvfb_test ---
