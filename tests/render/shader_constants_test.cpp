// The GLSL feature constants (shaders/lib/constants.glsl) must equal the C++ enums that
// render/shader_variant.cpp turns into defines: for every value of each enum's name
// table, PREFIX_NAME (capitals, '-' as '_') holds int(value), and nothing else is there.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <regex>
#include <string>

#include "core/settings.hpp"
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

template <class E>
std::map<std::string, int> expected(const std::string& prefix) {
  std::map<std::string, int> out;
  for (const auto& n : enumNames(E{})) {
    std::string name = prefix + "_" + n.name;
    for (char& c : name) c = c == '-' ? '_' : char(std::toupper(static_cast<unsigned char>(c)));
    out[name] = int(n.value);
  }
  return out;
}

TEST(ShaderConstants, EqualTheCppEnumTables) {
  std::map<std::string, int> want;
  want.merge(expected<Classification>("classify"));
  want.merge(expected<Interpolation>("interp"));
  want.merge(expected<Blend>("blend"));
  want.merge(expected<ShadingModel>("shading"));
  want.merge(expected<OpticalModel>("model"));
  want.merge(expected<PhaseFunction>("phase"));
  EXPECT_EQ(glslConstants(), want);
  EXPECT_EQ(want.at("SHADING_BLINN_PHONG"), int(ShadingModel::blinnPhong));  // the naming rule
}

}  // namespace
}  // namespace volray
