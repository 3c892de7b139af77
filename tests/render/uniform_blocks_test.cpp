// The C++ mirrors of the uniform blocks (render/uniforms.hpp) lay every member where the
// GL puts it: for each block of a variant that reads all of them, every member's offset as
// the linked program reports it (std140) equals the C++ member's, the members are the same
// in number, and the C++ struct covers the block's size. A member added on one side only,
// or padded differently, fails here rather than reading another member's bytes.
#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "render/uniforms.hpp"
#include "support/gl_fixture.hpp"
#include "support/phantoms.hpp"
#include "support/variants.hpp"

namespace volray {
namespace {

struct Member {
  std::string name;
  std::size_t offset;
};
struct BlockLayout {
  std::size_t size;
  std::vector<Member> members;
};

#define MEMBER(Type, instance, member)                          \
  Member {                                                      \
    std::string(instance) + "." #member, offsetof(Type, member) \
  }
#define ARRAY(Type, instance, member)                                 \
  Member {                                                            \
    std::string(instance) + "." #member "[0]", offsetof(Type, member) \
  }

// The layers block: an array of LayerUniforms, every element's members.
BlockLayout layersLayout() {
  BlockLayout l{sizeof(LayersUniforms), {}};
  for (int k = 0; k < kMaxLayers; ++k) {
    std::string at = "uLayers[" + std::to_string(k) + "]";
    std::size_t base = offsetof(LayersUniforms, layers) + std::size_t(k) * sizeof(LayerUniforms);
    for (Member m :
         {MEMBER(LayerUniforms, at, indexFromWorld),
          MEMBER(LayerUniforms, at, worldFromIndexGradient), MEMBER(LayerUniforms, at, dims),
          MEMBER(LayerUniforms, at, valueScale), MEMBER(LayerUniforms, at, valueOffset),
          MEMBER(LayerUniforms, at, tableLo), MEMBER(LayerUniforms, at, tableHi),
          MEMBER(LayerUniforms, at, tableSize), MEMBER(LayerUniforms, at, gradientThreshold)}) {
      m.offset += base;
      l.members.push_back(m);
    }
  }
  return l;
}

const std::map<std::string, BlockLayout>& cppLayouts() {
  static const std::map<std::string, BlockLayout> layouts = {
      {"CameraBlock",
       {sizeof(CameraUniforms),
        {MEMBER(CameraUniforms, "uCamera", eye), MEMBER(CameraUniforms, "uCamera", tanHalfAngle),
         MEMBER(CameraUniforms, "uCamera", forward),
         MEMBER(CameraUniforms, "uCamera", parallelScale), MEMBER(CameraUniforms, "uCamera", right),
         MEMBER(CameraUniforms, "uCamera", up), MEMBER(CameraUniforms, "uCamera", background),
         MEMBER(CameraUniforms, "uCamera", imageSize)}}},
      {"VolumeBlock",
       {sizeof(VolumeUniforms),
        {MEMBER(VolumeUniforms, "uVolumeUniforms", indexFromWorld),
         MEMBER(VolumeUniforms, "uVolumeUniforms", worldFromIndexGradient),
         MEMBER(VolumeUniforms, "uVolumeUniforms", dims),
         MEMBER(VolumeUniforms, "uVolumeUniforms", valueScale),
         MEMBER(VolumeUniforms, "uVolumeUniforms", valueOffset),
         MEMBER(VolumeUniforms, "uVolumeUniforms", gradientVolumeScale),
         MEMBER(VolumeUniforms, "uVolumeUniforms", gradientThreshold)}}},
      {"TransferBlock",
       {sizeof(TransferUniforms),
        {MEMBER(TransferUniforms, "uTransfer", tableLo),
         MEMBER(TransferUniforms, "uTransfer", tableHi),
         MEMBER(TransferUniforms, "uTransfer", tableSize),
         MEMBER(TransferUniforms, "uTransfer", unitDistance),
         MEMBER(TransferUniforms, "uTransfer", preintegrationLo),
         MEMBER(TransferUniforms, "uTransfer", preintegrationHi),
         MEMBER(TransferUniforms, "uTransfer", preintegrationSize),
         MEMBER(TransferUniforms, "uTransfer", tinted)}}},
      {"BlendBlock",
       {sizeof(BlendUniforms),
        {MEMBER(BlendUniforms, "uBlend", step), MEMBER(BlendUniforms, "uBlend", maxSegments),
         MEMBER(BlendUniforms, "uBlend", termination), MEMBER(BlendUniforms, "uBlend", isoValue),
         MEMBER(BlendUniforms, "uBlend", gradientOpacityLow),
         MEMBER(BlendUniforms, "uBlend", gradientOpacityHigh)}}},
      {"CropBlock",
       {sizeof(CropUniforms),
        {MEMBER(CropUniforms, "uCrop", cropLo), MEMBER(CropUniforms, "uCrop", cropHi),
         MEMBER(CropUniforms, "uCrop", clipOrigin), MEMBER(CropUniforms, "uCrop", clipNormal)}}},
      {"ShadingBlock",
       {sizeof(ShadingUniforms),
        {MEMBER(ShadingUniforms, "uShading", ambient), MEMBER(ShadingUniforms, "uShading", diffuse),
         MEMBER(ShadingUniforms, "uShading", specular),
         MEMBER(ShadingUniforms, "uShading", shininess),
         MEMBER(ShadingUniforms, "uShading", roughness),
         MEMBER(ShadingUniforms, "uShading", fresnelF0),
         MEMBER(ShadingUniforms, "uShading", lightDirection),
         MEMBER(ShadingUniforms, "uShading", lightColor)}}},
      {"SkipBlock",
       {sizeof(SkipUniforms),
        {MEMBER(SkipUniforms, "uSkip", brickSize), MEMBER(SkipUniforms, "uSkip", brickCount),
         MEMBER(SkipUniforms, "uSkip", extremumStart), MEMBER(SkipUniforms, "uSkip", skipMargin)}}},
      {"ScatteringBlock",
       {sizeof(ScatteringUniforms),
        {ARRAY(ScatteringUniforms, "uScattering", lightPlacement),
         ARRAY(ScatteringUniforms, "uScattering", lightRadiance),
         MEMBER(ScatteringUniforms, "uScattering", lightVolumeSize),
         MEMBER(ScatteringUniforms, "uScattering", lightMinDistance2),
         MEMBER(ScatteringUniforms, "uScattering", albedo),
         MEMBER(ScatteringUniforms, "uScattering", surfaceWeight),
         MEMBER(ScatteringUniforms, "uScattering", phaseG),
         MEMBER(ScatteringUniforms, "uScattering", phaseG2),
         MEMBER(ScatteringUniforms, "uScattering", phaseWeight),
         MEMBER(ScatteringUniforms, "uScattering", shadowStep),
         MEMBER(ScatteringUniforms, "uScattering", maxShadowSegments),
         MEMBER(ScatteringUniforms, "uScattering", shadowTermination)}}},
      {"LayersBlock", layersLayout()},
  };
  return layouts;
}

// name -> offset of every member of block `index` in `program`.
std::map<std::string, GLint> glMembers(GLuint program, GLint index) {
  std::map<std::string, GLint> members;
  GLint count = 0;
  glGetProgramInterfaceiv(program, GL_UNIFORM, GL_ACTIVE_RESOURCES, &count);
  for (GLint k = 0; k < count; ++k) {
    const GLenum props[2] = {GL_BLOCK_INDEX, GL_OFFSET};
    GLint values[2] = {-1, -1};
    glGetProgramResourceiv(program, GL_UNIFORM, GLuint(k), 2, props, 2, nullptr, values);
    if (values[0] != index) continue;
    char name[128];
    glGetProgramResourceName(program, GL_UNIFORM, GLuint(k), sizeof(name), nullptr, name);
    members[name] = values[1];
  }
  return members;
}

TEST(UniformBlocks, TheCppMirrorsLayEveryMemberWhereTheGlDoes) {
  test::sharedContext();
  // A variant that reads every block but the layers': single scattering, shaded, cropped
  // and clipped, with skipping (on by default); and a shaded composite with a volume after
  // the first (single scattering renders one volume), which reads the layers block.
  RenderSettings s;
  s.model = OpticalModel::singleScattering;
  s.shading.model = ShadingModel::blinnPhong;
  s.crop = CropBox{{0, 0, 0}, {1, 1, 1}};
  s.clipPlane = ClipPlane{};
  auto compiled = [](const ShaderVariant& v) {
    return compileProgram(assembleShader("raycast.vert", {}, embeddedShaderFile),
                          assembleShader("raycast.frag", v.defines, embeddedShaderFile));
  };
  gl::Program p =
      compiled(test::variantOf(Volume{}, test::constantTf({1, 1, 1}, 1), Camera{}, s, 1));
  RenderSettings composite;
  composite.shading.model = ShadingModel::blinnPhong;
  Volume one = test::constantCube(2, 1.0, 1.0);
  Frame layered = test::frameOf(one, test::constantTf({1, 1, 1}, 1), Camera{}, composite, 1);
  std::vector<FrameLayer> layers(kMaxLayers);
  for (FrameLayer& l : layers) l.volume = std::make_shared<const Volume>(one);
  layered.setLayers(layers);
  gl::Program q = compiled(shaderVariant(layered, plan(layered, one)));
  std::set<std::string> blocks = test::activeUniformBlocks(p.id());
  EXPECT_EQ(blocks.size(), std::size_t(kUniformBlockCount) - 1);
  EXPECT_TRUE(test::activeUniformBlocks(q.id()).count("LayersBlock"));
  for (const auto& [block, layout] : cppLayouts()) {
    SCOPED_TRACE(block);
    GLuint program = block == "LayersBlock" ? q.id() : p.id();
    GLuint index = glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, block.c_str());
    ASSERT_NE(index, GL_INVALID_INDEX);
    const GLenum sizeProp = GL_BUFFER_DATA_SIZE;
    GLint size = 0;
    glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, index, 1, &sizeProp, 1, nullptr, &size);
    EXPECT_GE(layout.size, std::size_t(size));
    std::map<std::string, GLint> members = glMembers(program, GLint(index));
    EXPECT_EQ(members.size(), layout.members.size());
    for (const Member& m : layout.members) {
      ASSERT_TRUE(members.count(m.name)) << m.name;
      EXPECT_EQ(std::size_t(members.at(m.name)), m.offset) << m.name;
    }
  }
}

}  // namespace
}  // namespace volray
