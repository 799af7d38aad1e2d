# ---- stride_render: offscreen pictures of a run (EGL surfaceless) and video through ffmpeg ----
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
add_library(stride_render STATIC render_params.cpp gl_context.cpp scene_renderer.cpp
                                 video_encoder.cpp video_recorder.cpp)
target_link_libraries(stride_render PUBLIC stride_sim stride_config mujoco::mujoco
                      PRIVATE OpenGL::EGL)
# ---- stride_viewer: the live GLFW window (stride view) ----------------------------------------
find_package(glfw3 3.3 REQUIRED)
add_library(stride_viewer STATIC viewer.cpp)
target_link_libraries(stride_viewer PUBLIC stride_render PRIVATE glfw OpenGL::OpenGL)
# ---- end stride_render / stride_viewer --------------------------------------------------------
