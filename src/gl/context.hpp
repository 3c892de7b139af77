// Offscreen OpenGL 4.5 core contexts. makeCurrent() also (re)loads the glad entry points
// from this context type's get-proc-address, so one process can switch between OSMesa,
// EGL and the viewer's GLFW window (app/view). libGL is never linked: calls through its exported
// symbols silently draw nothing into an OSMesa context.
#pragma once

#include <memory>
#include <string>

#include "core/enum_names.hpp"

namespace volray {

enum class Backend { osmesa, egl };
inline constexpr EnumName<Backend> kBackendNames[] = {{Backend::osmesa, "osmesa"},
                                                      {Backend::egl, "egl"}};
constexpr std::span<const EnumName<Backend>> enumNames(Backend) {
  return kBackendNames;
}
// Throws Error("--backend", ...) listing the names when `s` is none of them.
Backend backendFromString(const std::string& s);

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  // GL_RENDERER of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;
  // True for Mesa's software rasterisers (llvmpipe, softpipe).
  bool isSoftware() const;

  // Creates the context and makes it current. Throws Error when it cannot (and leaks
  // nothing). Debug builds (no NDEBUG) also turn on KHR_debug output: GL errors and
  // high-severity messages go to stderr as they happen.
  static std::unique_ptr<GlContext> create(Backend backend);
};

// Loads the glad entry points through a context type's get-proc-address and checks for
// 4.5 (Error naming `what` otherwise); for context types outside this file (the viewer's
// GLFW window).
using GlProc = void (*)();
void loadGlEntryPoints(GlProc (*getProcAddress)(const char*), const char* what);

}  // namespace volray
