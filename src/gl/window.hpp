// The viewer's on-screen OpenGL 4.5 core context: a GLFW window (GLX or Wayland through
// GLFW). The same Raycaster and shaders draw into it as into OSMesa and EGL.
#pragma once

#include <string>

#include "gl/context.hpp"

struct GLFWwindow;

namespace volray {

class GlfwWindow final : public GlContext {
 public:
  // Throws Error("view", ...) when there is no display or no 4.5 core context.
  GlfwWindow(int width, int height, const std::string& title);
  ~GlfwWindow() override;
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  void makeCurrent() override;
  GLFWwindow* handle() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace volray
