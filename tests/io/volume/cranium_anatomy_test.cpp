// The bundled head CT faces the way the patient frame says (LPS, CONTRACT §1): the face
// anterior (-y), the top of the skull superior (+z). Checked against the anatomy, in world
// coordinates, so that a conversion that flips or mirrors an axis fails: the teeth (enamel
// and fillings, > 2000 HU) lie anterior to the skull's centre and in its lowest part, and
// the vertex (the highest bone) lies above the teeth. (tools/data/convert_cranium.py.)
#include <gtest/gtest.h>

#include <filesystem>

#include "io/volume_reader.hpp"

namespace volray {
namespace {

struct Centroid {
  glm::dvec3 sum{0.0};
  double count = 0;
  glm::dvec3 mean() const { return sum / count; }
};

TEST(CraniumAnatomy, TheFaceIsAnteriorAndTheVertexSuperior) {
  std::filesystem::path path = std::filesystem::path(VOLRAY_SOURCE_DIR) / "data/cranium_ct.vti";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << "the real CT is absent: run tools/fetch_data.sh";
  Volume v = readVolume(path.string());
  Centroid teeth, bone;
  double highestBone = -1e30;
  for (int k = 0; k < v.dims.z; ++k)
    for (int j = 0; j < v.dims.y; ++j)
      for (int i = 0; i < v.dims.x; ++i) {
        double hu = v.value((std::size_t(k) * v.dims.y + j) * v.dims.x + i);
        glm::dvec3 world = v.worldFromIndex(glm::dvec3(i, j, k));
        if (hu > 2000) teeth.sum += world, ++teeth.count;
        if (hu > 300) {
          bone.sum += world, ++bone.count;
          highestBone = std::max(highestBone, world.z);
        }
      }
  ASSERT_GT(teeth.count, 100);  // the teeth are there to be found
  const Box box = v.bounds();
  const glm::dvec3 centre = box.centre(), size = box.size();
  // Anterior is -y in LPS: the teeth lie in front of the skull's centre by a good margin.
  EXPECT_LT(teeth.mean().y, bone.mean().y - 0.15 * size.y)
      << "teeth at y " << teeth.mean().y << ", bone centre " << bone.mean().y;
  // Inferior is -z: the teeth in the lowest fifth, the vertex near the top.
  EXPECT_LT(teeth.mean().z, box.lo.z + 0.2 * size.z) << teeth.mean().z;
  EXPECT_GT(highestBone, centre.z + 0.4 * size.z) << highestBone;
  // Left and right: the teeth sit on the midline (a mirrored head still passes this; the
  // mirror shows in y alone, since x and z are as the scanner wrote them).
  EXPECT_NEAR(teeth.mean().x, bone.mean().x, 0.1 * size.x);
}

}  // namespace
}  // namespace volray
