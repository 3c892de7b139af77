#include <gtest/gtest.h>

#include "support/volume_files.hpp"

namespace volray {
namespace {

using namespace volray::test;

TEST(VolumeReader, VtiRoundTripKeepsEverything) {
  test::TempDir dir;
  Volume v = ctLike();
  v.direction = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0, 0, 1));
  writeVolume(dir.file("v.vti"), v);
  Volume r = readVolume(dir.file("v.vti"));
  expectSameVoxels(v, r);
  EXPECT_EQ(r.storedType, ScalarType::i16);
  EXPECT_EQ(r.origin, v.origin);
  EXPECT_EQ(r.direction, v.direction);
  EXPECT_EQ(r.minValue, v.minValue);
  EXPECT_EQ(r.maxValue, v.maxValue);
}

TEST(VolumeReader, TruncatedVtiIsAnErrorNotGarbage) {
  test::TempDir dir;
  Volume v = test::constantCube(16, 1.0, 7.0);
  writeVolume(dir.file("full.vti"), v);
  std::ifstream in(dir.file("full.vti"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  dir.write("cut.vti", bytes.substr(0, bytes.size() / 2));
  std::string e = errorOf(dir.file("cut.vti"));
  EXPECT_EQ(e.rfind(dir.file("cut.vti") + ": ", 0), 0u) << e;
}

}  // namespace
}  // namespace volray
