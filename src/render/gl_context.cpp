#include "render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace stride::render {
namespace {

[[noreturn]] void fail(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  throw std::runtime_error(std::string("offscreen rendering: ") + what + " failed (EGL error " +
                           code + "); needs Mesa's EGL (libegl-mesa0, libgl1-mesa-dri)");
}

}  // namespace

HeadlessGlContext::HeadlessGlContext() {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
  EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (dpy == EGL_NO_DISPLAY) fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (eglInitialize(dpy, &major, &minor) != EGL_TRUE) fail("eglInitialize");
  const EGLint attribs[] = {EGL_RENDERABLE_TYPE,
                            EGL_OPENGL_BIT,
                            EGL_SURFACE_TYPE,
                            EGL_PBUFFER_BIT,
                            EGL_RED_SIZE,
                            8,
                            EGL_GREEN_SIZE,
                            8,
                            EGL_BLUE_SIZE,
                            8,
                            EGL_ALPHA_SIZE,
                            8,
                            EGL_DEPTH_SIZE,
                            24,
                            EGL_STENCIL_SIZE,
                            8,
                            EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(dpy, attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
    fail("eglChooseConfig(OpenGL, RGBA8, depth 24, stencil 8)");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) fail("eglBindAPI(EGL_OPENGL_API)");
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) fail("eglCreateContext");
  display_ = dpy;
  context_ = ctx;
  make_current();
}

HeadlessGlContext::~HeadlessGlContext() {
  EGLDisplay dpy = static_cast<EGLDisplay>(display_);
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(dpy, static_cast<EGLContext>(context_));
  // No eglTerminate: the surfaceless display is one per process and shared by every context in
  // it; terminating it would pull the others' resources away.
}

void HeadlessGlContext::make_current() const {
  if (eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    fail("eglMakeCurrent(surfaceless)");
  }
}

}  // namespace stride::render
