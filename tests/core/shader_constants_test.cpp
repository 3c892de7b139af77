// The GLSL feature constants must equal the C++ enums that shader_variant turns into defines.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <string>

#include "core/scene.hpp"
#include "render/embedded_shaders.hpp"

namespace volray {
namespace {

std::map<std::string, int> glslConstants() {
  std::string text(embeddedShaders().at("lib/constants.glsl"));
  std::map<std::string, int> out;
  std::regex define(R"(#define\s+(\w+)\s+(\d+))");
  for (std::sregex_iterator it(text.begin(), text.end(), define), end; it != end; ++it)
    out[(*it)[1]] = std::stoi((*it)[2]);
  return out;
}

TEST(ShaderConstants, EqualTheCppEnums) {
  auto c = glslConstants();
  EXPECT_EQ(c.at("CLASSIFY_POST"), int(Classification::post));
  EXPECT_EQ(c.at("CLASSIFY_PRE"), int(Classification::pre));
  EXPECT_EQ(c.at("CLASSIFY_PREINTEGRATED"), int(Classification::preintegrated));
  EXPECT_EQ(c.at("INTERP_NEAREST"), int(Interpolation::nearest));
  EXPECT_EQ(c.at("INTERP_LINEAR"), int(Interpolation::linear));
  EXPECT_EQ(c.at("INTERP_CUBIC"), int(Interpolation::cubic));
  EXPECT_EQ(c.at("BLEND_COMPOSITE"), int(Blend::composite));
  EXPECT_EQ(c.at("BLEND_MIP"), int(Blend::mip));
  EXPECT_EQ(c.at("BLEND_MINIP"), int(Blend::minip));
  EXPECT_EQ(c.at("BLEND_AVERAGE"), int(Blend::average));
  EXPECT_EQ(c.at("BLEND_ISOSURFACE"), int(Blend::isosurface));
  EXPECT_EQ(c.at("SHADING_NONE"), int(ShadingModel::none));
  EXPECT_EQ(c.at("SHADING_BLINN_PHONG"), int(ShadingModel::blinnPhong));
  EXPECT_EQ(c.at("SHADING_COOK_TORRANCE"), int(ShadingModel::cookTorrance));
  EXPECT_EQ(c.at("GRADIENT_CENTRAL"), int(GradientSource::central));
  EXPECT_EQ(c.at("GRADIENT_PRECOMPUTED"), int(GradientSource::precomputed));
  EXPECT_EQ(c.at("GRADIENT_SOBEL"), int(GradientSource::sobel));
  EXPECT_EQ(c.size(), 17u) << "a constant was added: check it here too";
}

}  // namespace
}  // namespace volray
