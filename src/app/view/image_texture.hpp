// An Image as an RGBA8 texture the panels draw (ImGui::Image): the preset thumbnails and
// the slice views. Each channel quantised to the nearest of 256 codes (core/image.hpp).
#pragma once

#include <vector>

#include "core/image.hpp"
#include "gl/objects.hpp"

namespace volray::view {

// `opaque`: alpha written as 1 (a render's alpha is its coverage, not a panel's);
// `nearest`: no filtering between texels (a slice shown one texel a pixel).
inline gl::Texture rgba8Texture(const Image& image, bool opaque, bool nearest) {
  std::vector<unsigned char> rgba(image.pixels.size() * 4);
  for (std::size_t n = 0; n < image.pixels.size(); ++n)
    for (int c = 0; c < 4; ++c)
      rgba[4 * n + c] =
          static_cast<unsigned char>(quantised(opaque && c == 3 ? 1.0 : image.pixels[n][c], 255));
  gl::Texture texture = gl::createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(texture.id(), 1, GL_RGBA8, image.width, image.height);
  if (nearest) {
    glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture.id(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                      rgba.data());
  return texture;
}

}  // namespace volray::view
