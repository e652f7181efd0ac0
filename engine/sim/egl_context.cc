#include "engine/sim/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace heed {
namespace {

std::string Hex(unsigned value) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "0x%04X", value);
  return buffer;
}

[[noreturn]] void ThrowEgl(const char* call) {
  throw std::runtime_error(std::string("EGL: ") + call + " failed with error " +
                           Hex(static_cast<unsigned>(eglGetError())));
}

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = p == extensions || p[-1] == ' ';
    const bool ends = p[length] == ' ' || p[length] == '\0';
    if (starts && ends) return true;
  }
  return false;
}

// The surfaceless platform first: it needs no device node and is what Mesa
// offers on a machine with no display and no GPU. The device platform is
// the fallback for EGL implementations without it.
EGLDisplay OpenDisplay(std::string* platform) {
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) {
    throw std::runtime_error(
        "EGL: eglGetProcAddress(\"eglGetPlatformDisplayEXT\") returned null; "
        "EGL_EXT_platform_base is required for offscreen rendering");
  }
  std::string tried;
  if (HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY) {
      EGLint major = 0, minor = 0;
      if (eglInitialize(display, &major, &minor) == EGL_TRUE) {
        *platform = "surfaceless";
        return display;
      }
      tried += "surfaceless: eglInitialize error " + Hex(static_cast<unsigned>(eglGetError())) + "; ";
    } else {
      tried +=
          "surfaceless: eglGetPlatformDisplayEXT error " + Hex(static_cast<unsigned>(eglGetError())) + "; ";
    }
  } else {
    tried += "surfaceless: EGL_MESA_platform_surfaceless not offered; ";
  }
  if (HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLint count = 0;
    if (query_devices != nullptr && query_devices(0, nullptr, &count) == EGL_TRUE && count > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
      query_devices(count, devices.data(), &count);
      for (EGLint i = 0; i < count; ++i) {
        EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (display == EGL_NO_DISPLAY) continue;
        EGLint major = 0, minor = 0;
        if (eglInitialize(display, &major, &minor) == EGL_TRUE) {
          *platform = "device";
          return display;
        }
      }
      tried += "device: no device initialised, last error " + Hex(static_cast<unsigned>(eglGetError()));
    } else {
      tried += "device: eglQueryDevicesEXT found no device";
    }
  } else {
    tried += "device: EGL_EXT_platform_device not offered";
  }
  throw std::runtime_error("EGL: no offscreen display (" + tried + ")");
}

}  // namespace

void ThrowOnGlError(const char* call) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw std::runtime_error(std::string("GL: ") + call + " failed with error " + Hex(error));
}

EglContext::EglContext() {
  EGLDisplay display = OpenDisplay(&platform_);
  display_ = display;
  try {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!HasExtension(extensions, "EGL_KHR_surfaceless_context")) {
      throw std::runtime_error("EGL: the " + platform_ + " display lacks EGL_KHR_surfaceless_context");
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) ThrowEgl("eglBindAPI(EGL_OPENGL_API)");

    // The framebuffer objects carry colour, depth and multisampling, so the
    // config only has to be an OpenGL one.
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint config_count = 0;
    if (eglChooseConfig(display, config_attributes, &config, 1, &config_count) != EGL_TRUE) {
      ThrowEgl("eglChooseConfig");
    }
    if (config_count == 0) {
      if (!HasExtension(extensions, "EGL_KHR_no_config_context")) {
        throw std::runtime_error(
            "EGL: eglChooseConfig found no OpenGL config and EGL_KHR_no_config_context is missing");
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) ThrowEgl("eglCreateContext(OpenGL 3.3 core)");
    context_ = context;
    MakeCurrent();
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    renderer_ = renderer != nullptr ? renderer : "";
    version_ = version != nullptr ? version : "";
  } catch (...) {
    if (context_ != nullptr) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, static_cast<EGLContext>(context_));
    }
    throw;
  }
}

EglContext::~EglContext() {
  EGLDisplay display = static_cast<EGLDisplay>(display_);
  if (eglGetCurrentContext() == static_cast<EGLContext>(context_)) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  // The display is not terminated: EGL displays are per process and shared,
  // so terminating one would pull the rug from any other renderer alive.
}

void EglContext::MakeCurrent() {
  // The bound API is per thread; a renderer may be driven from a thread
  // other than the one that created it.
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) ThrowEgl("eglBindAPI(EGL_OPENGL_API)");
  if (eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                     static_cast<EGLContext>(context_)) != EGL_TRUE) {
    ThrowEgl("eglMakeCurrent");
  }
}

void EglContext::DoneCurrent() {
  eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

}  // namespace heed
