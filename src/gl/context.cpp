#include "gl/context.hpp"

#include <glad/gl.h>
// After glad: osmesa.h includes GL/gl.h, whose guard glad has already defined.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <cstdio>
#include <vector>

#include "core/error.hpp"

namespace volray {

Backend backendFromString(const std::string& s) {
  if (auto b = enumFromName<Backend>(s)) return *b;
  throw Error("--backend", "\"" + s + "\" is not one of " + enumChoices<Backend>());
}

std::string GlContext::renderer() const {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

bool GlContext::isSoftware() const {
  std::string r = renderer();
  return r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos;
}

namespace {

#ifndef NDEBUG
void GLAPIENTRY printDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                                  const GLchar* message, const void*) {
  if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH)
    std::fprintf(stderr, "volray: GL debug: %s\n", message);
}
#endif

void loadGl(GLADloadfunc getProcAddress, const char* what) {
  int version = gladLoadGL(getProcAddress);
  if (version == 0) throw Error(what, "could not load the OpenGL entry points");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
    throw Error(what, "OpenGL 4.5 is required, the context gives " +
                          std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                          std::to_string(GLAD_VERSION_MINOR(version)));
#ifndef NDEBUG
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);  // the message arrives inside the failing call
  glDebugMessageCallback(printDebugMessage, nullptr);
#endif
}

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context_)
      throw Error("osmesa", "OSMesaCreateContextAttribs failed to give a 4.5 core context");
    try {
      makeCurrent();
    } catch (...) {  // the destructor does not run for a constructor that throws
      OSMesaDestroyContext(context_);
      throw;
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }
  void makeCurrent() override {
    // Rendering goes to framebuffer objects; the default buffer only has to exist.
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw Error("osmesa", "OSMesaMakeCurrent failed");
    loadGl(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress), "osmesa");
  }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(4);
};

class EglContext final : public GlContext {
 public:
  EglContext() {
    display_ = openDisplay();
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw Error("egl", "eglInitialize failed");
    if (!eglBindAPI(EGL_OPENGL_API)) {
      eglTerminate(display_);
      throw Error("egl", "the display has no desktop OpenGL");
    }
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, configAttribs, &config, 1, &count) || count == 0)
      config = nullptr;  // EGL_KHR_no_config_context: surfaceless needs no config
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttribs);
    if (context_ == EGL_NO_CONTEXT) {
      eglTerminate(display_);
      throw Error("egl", "eglCreateContext failed to give a 4.5 core context");
    }
    try {
      makeCurrent();
    } catch (...) {  // the destructor does not run for a constructor that throws
      eglDestroyContext(display_, context_);
      eglTerminate(display_);
      throw;
    }
  }
  ~EglContext() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  void makeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw Error("egl",
                  "eglMakeCurrent without a surface failed (needs EGL_KHR_surfaceless_context)");
    loadGl(reinterpret_cast<GLADloadfunc>(eglGetProcAddress), "egl");
  }

 private:
  // The first EGL device (a GPU, or Mesa's software device), else Mesa's surfaceless
  // platform; both work without a window system.
  static EGLDisplay openDisplay() {
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    auto queryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (!getPlatformDisplay) throw Error("egl", "EGL_EXT_platform_base is missing");
    if (queryDevices) {
      EGLDeviceEXT devices[8];
      EGLint n = 0;
      if (queryDevices(8, devices, &n) && n > 0) {
        EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
        EGLint ma, mi;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &ma, &mi)) return d;
      }
    }
    EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d == EGL_NO_DISPLAY) throw Error("egl", "no EGL device and no surfaceless platform");
    return d;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

void loadGlEntryPoints(GlProc (*getProcAddress)(const char*), const char* what) {
  loadGl(getProcAddress, what);
}

std::unique_ptr<GlContext> GlContext::create(Backend backend) {
  if (backend == Backend::osmesa) return std::make_unique<OsMesaContext>();
  return std::make_unique<EglContext>();
}

}  // namespace volray
