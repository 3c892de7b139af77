// The ray caster's render target: the float colour target (and the walk record), cleared
// to what a missing ray gives, and the draw scissored to the pixels whose rays can meet
// the volume.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "render/raycaster.hpp"

namespace volray {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

// The float colour target, and with `loopCount` a second one for each pixel's walk record
// (shaders/raycast.frag: LOOP_BUDGET's cut-short flag, or COUNT_SAMPLES' count).
void Raycaster::ensureTarget(int width, int height, bool walkRecord) {
  Target& t = target_;
  if (t.framebuffer && t.size == glm::ivec2(width, height) && bool(t.walkRecord) == walkRecord)
    return;
  t = {};
  t.color = gl::createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(t.color.id(), 1, GL_RGBA32F, width, height);
  gl::Framebuffer fbo = gl::createFramebuffer();
  glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, t.color.id(), 0);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  if (walkRecord) {
    t.walkRecord = gl::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.walkRecord.id(), 1, GL_R32F, width, height);
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT1, t.walkRecord.id(), 0);
  }
  glNamedFramebufferDrawBuffers(fbo.id(), walkRecord ? 2 : 1, buffers);
  if (GLenum status = glCheckNamedFramebufferStatus(fbo.id(), GL_FRAMEBUFFER);
      status != GL_FRAMEBUFFER_COMPLETE) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "this GL context cannot make a %d x %d float framebuffer (%.2g GiB; status "
                  "0x%x)",
                  width, height, double(width) * height * 16 / double(1 << 30), unsigned(status));
    throw Error("/render/width, /render/height (--size)", text);
  }
  gl::checkError("framebuffer");
  t.framebuffer = std::move(fbo);
  t.size = {width, height};
}

// The pixels whose rays can meet what is rendered: the box of voxel centres, and the crop
// box within it (the clip plane is not used: the rectangle need only be conservative).
PixelRect Raycaster::pixelsMeetingVolume(const Frame& frame) const {
  const RenderSettings& settings = frame.settings();
  std::array<glm::dvec3, 8> corners =
      boxCorners(glm::dvec3(0.0), glm::dvec3(volume_.geometry.dims - 1));
  for (glm::dvec3& p : corners)
    p = glm::dvec3(volume_.geometry.worldFromIndex * glm::dvec4(p, 1.0));
  PixelRect rect = frame.camera().pixelsMeeting(corners, settings.width, settings.height);
  if (settings.crop) {
    PixelRect cropRect = frame.camera().pixelsMeeting(
        boxCorners(settings.crop->lo, settings.crop->hi), settings.width, settings.height);
    rect = {std::max(rect.i0, cropRect.i0), std::max(rect.j0, cropRect.j0),
            std::min(rect.i1, cropRect.i1), std::min(rect.j1, cropRect.j1)};
  }
  return rect.empty() ? PixelRect{} : rect;
}

// The bound program's full-screen triangle into the target, timed from glFinish to
// glFinish; the window's framebuffer is bound again after (before any refusal, so that a
// window draws to itself again). The target is cleared first, within the time, to what a
// ray that misses the volume gives, (background, 0) and no walk record; the draw is
// scissored to the pixels whose rays can meet the volume (software GL runs no fragment
// outside), and the ray caster discards the rest of those that miss it (raycast.frag).
double Raycaster::drawIntoTarget(const Frame& frame) {
  const RenderSettings& settings = frame.settings();
  const int width = settings.width, height = settings.height;
  PixelRect rect = pixelsMeetingVolume(frame);
  glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer.id());
  glViewport(0, 0, width, height);
  // State a user interface in the same context may have left on.
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glBindVertexArray(vertexArray_.id());
  glFinish();
  auto start = std::chrono::steady_clock::now();
  const glm::vec3 background(settings.background);
  const GLfloat missed[4] = {background.r, background.g, background.b, 0.0f};
  const GLfloat noRecord[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, missed);
  if (target_.walkRecord) glClearBufferfv(GL_COLOR, 1, noRecord);
  if (!rect.empty()) {
    // GL's window rows run up from the bottom; the rectangle's down from the top.
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect.i0, height - rect.j1, rect.i1 - rect.i0, rect.j1 - rect.j0);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_SCISSOR_TEST);
  }
  glFinish();
  double ms = millisecondsSince(start);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return ms;
}

}  // namespace volray
