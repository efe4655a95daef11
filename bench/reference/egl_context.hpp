// A headless OpenGL 3.3+ core context on Mesa's surfaceless EGL platform
// (EGL_MESA_platform_surfaceless), current on the calling thread with no
// surface: gl_reference.cpp renders into its own framebuffer object. Forces
// llvmpipe unless the caller chose a driver through Mesa's variables.
#pragma once

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace tessera::glref {

// Whole-word match in a space-separated EGL extension string.
inline bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool starts = p == list || p[-1] == ' ';
    const bool ends = p[n] == '\0' || p[n] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

class EglContext {
 public:
  EglContext() = default;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext() {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

  // Returns an empty string on success, else what failed.
  std::string create() {
    // On a machine with a GPU the surfaceless platform would open its render
    // node; this program is the llvmpipe reference, so ask for the software
    // rasterizer, without overriding a choice made in the environment.
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);

    const char* client_exts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client_exts, "EGL_MESA_platform_surfaceless")) {
      return "EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)";
    }
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) return "EGL has no eglGetPlatformDisplayEXT";
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY) return "no surfaceless EGL display";
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) {
      display_ = EGL_NO_DISPLAY;
      return error("eglInitialize");
    }
    const char* display_exts = eglQueryString(display_, EGL_EXTENSIONS);
    if (!has_extension(display_exts, "EGL_KHR_surfaceless_context")) {
      return "EGL display has no EGL_KHR_surfaceless_context";
    }
    if (!eglBindAPI(EGL_OPENGL_API)) return error("eglBindAPI(EGL_OPENGL_API)");

    // No default framebuffer is ever used, so no config is needed where the
    // display allows it; otherwise any OpenGL-capable config will do
    // (EGL_SURFACE_TYPE 0 matches every config, pbuffer-only ones included).
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_extension(display_exts, "EGL_KHR_no_config_context")) {
      const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
      EGLint count = 0;
      if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1) {
        return error("eglChooseConfig (no OpenGL config)");
      }
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) return error("eglCreateContext (OpenGL 3.3 core)");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      return error("eglMakeCurrent (surfaceless)");
    }
    return {};
  }

 private:
  static std::string error(const char* what) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04X", unsigned(eglGetError()));
    return std::string(what) + " failed (EGL error " + code + ")";
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace tessera::glref
