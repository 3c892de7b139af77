// Every shaders/lib file compiles on its own (it includes what it uses), under the defines
// of several variants, and so does each compute shader: no file leans on a uniform or a
// function that another file happened to declare first.
#include <gtest/gtest.h>

#include "render/bindings.hpp"
#include "render/embedded_shaders.hpp"
#include "render/shader_variant.hpp"
#include "support/frames.hpp"
#include "support/gl_fixture.hpp"
#include "support/variants.hpp"

namespace volray {
namespace {

std::vector<Defines> variantDefines() {
  TransferFunction tf = test::constantTf({1, 1, 1}, 0.5);
  std::vector<RenderSettings> settings(5);
  settings[1].classification = Classification::preintegrated;
  settings[1].shading.model = ShadingModel::blinnPhong;
  settings[1].gradient = GradientSource::sobel;
  settings[1].gradientOpacity = glm::dvec2(1, 2);
  settings[1].jitter = true;
  settings[2].classification = Classification::pre;
  settings[2].interpolation = Interpolation::cubic;
  settings[3].blend = Blend::mip;
  settings[3].interpolation = Interpolation::nearest;
  settings[4].blend = Blend::isosurface;
  settings[4].iso = 1;
  settings[4].shading.model = ShadingModel::cookTorrance;
  std::vector<Defines> out;
  for (std::size_t k = 0; k < settings.size(); ++k) {
    Camera camera;
    camera.parallel = k % 2 == 1;
    out.push_back(test::variantOf(Volume{}, tf, camera, settings[k], 1.0).defines);
  }
  return out;
}

TEST(ShaderLibrary, EveryLibFileCompilesAlone) {
  test::sharedContext();
  std::size_t compiled = 0, libFiles = 0;
  for (const auto& [path, text] : embeddedShaders()) {
    if (path.rfind("lib/", 0) != 0) continue;
    ++libFiles;
    std::string entry = "#version 450 core\n#include \"" + path + "\"\nvoid main() {}\n";
    auto files = [&](const std::string& p) -> std::optional<std::string_view> {
      if (p == "alone.frag") return std::string_view(entry);
      return embeddedShaderFile(p);
    };
    for (const Defines& defines : variantDefines()) {
      EXPECT_NO_THROW(
          compileShader(GL_FRAGMENT_SHADER, assembleShader("alone.frag", defines, files)))
          << path;
      ++compiled;
    }
  }
  EXPECT_GE(libFiles, 20u);                                 // the library was found
  EXPECT_EQ(compiled, libFiles * variantDefines().size());  // every lib file, every variant
}

TEST(ShaderLibrary, ComputeShadersIncludeTheVolumeInsteadOfRedeclaringIt) {
  test::sharedContext();
  const auto& files = embeddedShaderFile;
  for (const char* entry : {"classify_voxels.comp", "compute_gradients.comp"}) {
    std::string text(embeddedShaders().at(entry));
    EXPECT_NE(text.find("#include \"lib/volume.glsl\""), std::string::npos) << entry;
    EXPECT_EQ(text.find("uniform sampler3D"), std::string::npos) << entry;
    Defines defines = bindingDefines();
    defines.push_back({"SOBEL", "1"});
    EXPECT_NO_THROW(compileComputeProgram(assembleShader(entry, defines, files))) << entry;
  }
}

}  // namespace
}  // namespace volray
