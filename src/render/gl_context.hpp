// An OpenGL context with no window and no display server: EGL on Mesa's surfaceless platform
// (llvmpipe on a machine without a GPU). MuJoCo renders into its own offscreen framebuffer, so
// the context needs no surface at all.
#pragma once

namespace stride::render {

class HeadlessGlContext {
 public:
  /// Creates the context and makes it current on this thread. Throws std::runtime_error naming
  /// the EGL call that failed (no Mesa EGL, no surfaceless platform, no OpenGL config).
  HeadlessGlContext();
  ~HeadlessGlContext();
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

  /// Makes this context current again (several contexts in one thread take turns).
  void make_current() const;

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace stride::render
