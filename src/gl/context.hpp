// Offscreen OpenGL 4.5 core contexts. makeCurrent() also (re)loads the glad entry points
// from this context type's get-proc-address, so one process can switch between OSMesa,
// EGL and (later) a GLFW window. libGL is never linked: calls through its exported symbols
// silently draw nothing into an OSMesa context.
#pragma once

#include <memory>
#include <string>

namespace volray {

enum class Backend { osmesa, egl };
const char* toString(Backend b);
Backend backendFromString(const std::string& s);

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void makeCurrent() = 0;
  virtual Backend backend() const = 0;
  // GL_RENDERER of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;
  // True for Mesa's software rasterisers (llvmpipe, softpipe).
  bool isSoftware() const;

  // Creates the context and makes it current. Throws Error when it cannot.
  static std::unique_ptr<GlContext> create(Backend backend);
};

}  // namespace volray
