// One OSMesa context for a whole test binary (creating one costs ~50 ms), and a helper
// that renders a volume the way `volray render` does.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <string>

#include "gl/context.hpp"
#include "gl/shader_source.hpp"
#include "render/embedded_shaders.hpp"
#include "render/raycaster.hpp"
#include "render/shader_variant.hpp"
#include "support/frames.hpp"

namespace volray::test {

inline GlContext& sharedContext() {
  static std::unique_ptr<GlContext> context = GlContext::create(Backend::osmesa);
  context->makeCurrent();
  return *context;
}

inline Image renderFrame(const Volume& volume, const Frame& frame,
                         TextureFormat format = TextureFormat::r32f) {
  Raycaster raycaster(sharedContext());
  raycaster.upload(volume, format);
  return raycaster.render(frame);
}

inline Image renderVolume(const Volume& volume, const TransferFunction& tf, const Camera& camera,
                          const RenderSettings& settings, double step,
                          TextureFormat format = TextureFormat::r32f) {
  return renderFrame(volume, frameOf(volume, tf, camera, settings, step), format);
}

// The uniforms the GLSL compiler kept in `program` (it drops those the variant does not
// use), by name, with their types.
inline std::map<std::string, GLenum> activeUniforms(GLuint program) {
  std::map<std::string, GLenum> uniforms;
  GLint count = 0;
  glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
  for (GLint k = 0; k < count; ++k) {
    char name[128];
    GLsizei length = 0;
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(program, GLuint(k), sizeof(name), &length, &size, &type, name);
    uniforms[name] = type;
  }
  return uniforms;
}

// The uniform blocks a linked program reads (render/uniforms.hpp), by block name.
inline std::set<std::string> activeUniformBlocks(GLuint program) {
  std::set<std::string> blocks;
  GLint count = 0;
  glGetProgramInterfaceiv(program, GL_UNIFORM_BLOCK, GL_ACTIVE_RESOURCES, &count);
  for (GLint k = 0; k < count; ++k) {
    char name[128];
    glGetProgramResourceName(program, GL_UNIFORM_BLOCK, GLuint(k), sizeof(name), nullptr, name);
    blocks.insert(name);
  }
  return blocks;
}

// A TF of one constant colour and opacity.
inline TransferFunction constantTf(glm::dvec3 color, double opacity, double unitDistance = 1.0) {
  TransferFunction tf;
  tf.color = {{0, color}};
  tf.opacity = {{0, opacity}};
  tf.unitDistance = unitDistance;
  return tf;
}

}  // namespace volray::test
