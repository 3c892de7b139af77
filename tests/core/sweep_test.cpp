// A sweep's axes and points (core/sweep.hpp): every combination once, the last axis
// fastest, each a patch the scene's own rules check; too many points refused before any.
#include "core/sweep.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/scene.hpp"

namespace volray {
namespace {

TEST(Sweep, PointsAreTheCartesianProductLastAxisFastest) {
  std::vector<SweepAxis> axes =
      parseSweeps({"step=1v,0.5v", "classification=post,pre,preintegrated"});
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[0].values, (std::vector<std::string>{"1v", "0.5v"}));
  std::vector<std::vector<std::string>> points = sweepPoints(axes, 100);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0], (std::vector<std::string>{"1v", "post"}));
  EXPECT_EQ(points[1], (std::vector<std::string>{"1v", "pre"}));
  EXPECT_EQ(points[3], (std::vector<std::string>{"0.5v", "post"}));
  EXPECT_EQ(points[5], (std::vector<std::string>{"0.5v", "preintegrated"}));
  EXPECT_THROW(sweepPoints(axes, 5), Error);  // 6 > 5, refused whole
}

TEST(Sweep, BadAxesNameTheFlag) {
  try {
    parseSweeps({"stpe=1v"});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--sweep"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseSweeps({"step="}), Error);  // no values
  EXPECT_THROW(parseSweeps({"step"}), Error);   // no '='
  // A value the scene refuses is refused when its patch is applied.
  std::vector<SweepAxis> axes = parseSweeps({"classification=sideways"});
  ScenePatch patch = sweepPatch(axes, {"sideways"});
  Json scene = {{"volume", "v.vti"}};
  patch.applyTo(scene);
  EXPECT_THROW(Scene::parse(scene, "scene.json", ".", &patch.origins()), Error);
}

}  // namespace
}  // namespace volray
