// RAII owners of OpenGL objects: one small type each, movable, not copyable.
#pragma once

#include <glad/gl.h>

#include <glm/glm.hpp>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace volray::gl {

// Owns one GL name; Delete is a functor that frees it.
template <class Delete>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() {
    if (id_) Delete{}(id_);
  }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      if (id_) Delete{}(id_);
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  GLuint id_ = 0;
};

struct DeleteBuffer {
  void operator()(GLuint id) const { glDeleteBuffers(1, &id); }
};
struct DeleteTexture {
  void operator()(GLuint id) const { glDeleteTextures(1, &id); }
};
struct DeleteFramebuffer {
  void operator()(GLuint id) const { glDeleteFramebuffers(1, &id); }
};
struct DeleteVertexArray {
  void operator()(GLuint id) const { glDeleteVertexArrays(1, &id); }
};
struct DeleteProgram {
  void operator()(GLuint id) const { glDeleteProgram(id); }
};
struct DeleteShader {
  void operator()(GLuint id) const { glDeleteShader(id); }
};

using Buffer = Handle<DeleteBuffer>;
using Texture = Handle<DeleteTexture>;
using Framebuffer = Handle<DeleteFramebuffer>;
using VertexArray = Handle<DeleteVertexArray>;
using Program = Handle<DeleteProgram>;
using Shader = Handle<DeleteShader>;

inline Texture createTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}
inline Buffer createBuffer() {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  return Buffer(id);
}
inline Framebuffer createFramebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return Framebuffer(id);
}
inline VertexArray createVertexArray() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return VertexArray(id);
}

// A 3D texture with linear filtering and clamp-to-edge (CONTRACT §1's reconstruction).
inline Texture create3dTexture(GLenum format, const glm::ivec3& dims) {
  Texture texture = createTexture(GL_TEXTURE_3D);
  GLuint t = texture.id();
  glTextureStorage3D(t, 1, format, dims.x, dims.y, dims.z);
  glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(t, wrap, GL_CLAMP_TO_EDGE);
  return texture;
}

// Throws an Error naming `what` if GL reports one (out of memory said as such).
inline void checkError(const char* what) {
  GLenum e = glGetError();
  if (e == GL_OUT_OF_MEMORY) throw Error(what, "the GPU ran out of memory");
  if (e != GL_NO_ERROR) throw Error(what, "OpenGL error " + std::to_string(e));
}

}  // namespace volray::gl
