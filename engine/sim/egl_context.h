#pragma once

#include <string>

namespace heed {

// An OpenGL 3.3 core context with no window and no surface: EGL on Mesa's
// surfaceless platform (EGL_MESA_platform_surfaceless), falling back to the
// first EGL device (EGL_EXT_platform_device). Rendering goes into
// framebuffer objects the caller creates (EGL_KHR_surfaceless_context).
//
// The context is made current on the creating thread by the constructor.
// A process that also uses Qt's GL must release Qt's context
// (QOpenGLContext::doneCurrent) before MakeCurrent, or EGL answers
// EGL_BAD_ACCESS.
class EglContext {
 public:
  // Throws std::runtime_error naming the EGL call and its error code when no
  // display, configuration or context can be had.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Binds the context to the calling thread (no draw or read surface).
  // Throws std::runtime_error on failure.
  void MakeCurrent();
  // Releases the context from the calling thread.
  void DoneCurrent();

  // Which EGL platform was used: "surfaceless" or "device".
  const std::string& platform() const { return platform_; }
  // GL_RENDERER and GL_VERSION of the context, for logs and reports.
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_;
  std::string renderer_;
  std::string version_;
};

// Throws std::runtime_error naming `call` and the GL error code when
// glGetError reports one; clears the error flag either way.
void ThrowOnGlError(const char* call);

}  // namespace heed
