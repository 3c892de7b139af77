#include "app/view/tf_edit.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace volray::view {
namespace {

TransferFunction threePoints() {
  TransferFunction tf;
  tf.opacity = {{0, 0}, {100, 0.5}, {200, 1}};
  tf.color = {{0, {0, 0, 0}}, {200, {1, 1, 1}}};
  return tf;
}

TEST(TfEdit, AddedPointsKeepTheFunctionSortedAndValid) {
  TransferFunction tf = threePoints();
  EXPECT_EQ(addOpacityPoint(tf, 150, 0.25), 2);
  EXPECT_EQ(addOpacityPoint(tf, -50, 2.0), 0);  // opacity clamped to 1
  EXPECT_EQ(tf.opacity[0].a, 1.0);
  EXPECT_EQ(addColorPoint(tf, 100, {2, 0.5, -1}), 1);
  EXPECT_EQ(tf.color[1].rgb, glm::dvec3(1, 0.5, 0));
  EXPECT_NO_THROW(tf.validate("edited"));
  EXPECT_DOUBLE_EQ(tf.opacityAt(150), 0.25);
}

TEST(TfEdit, APointAddedAtAnExistingXMakesAStepHeldFromThere) {
  TransferFunction tf = threePoints();
  int i = addOpacityPoint(tf, 100, 0.9);
  EXPECT_EQ(i, 2);  // after the existing point at 100: it holds from 100 on
  EXPECT_DOUBLE_EQ(tf.opacityAt(100), 0.9);
  EXPECT_NO_THROW(tf.validate("edited"));
}

TEST(TfEdit, ADragCannotReorderPoints) {
  TransferFunction tf = threePoints();
  moveOpacityPoint(tf, 1, 500, 0.7);  // past its right neighbour at 200
  EXPECT_EQ(tf.opacity[1].x, 200);
  EXPECT_EQ(tf.opacity[1].a, 0.7);
  moveOpacityPoint(tf, 1, -500, -1);
  EXPECT_EQ(tf.opacity[1].x, 0);
  EXPECT_EQ(tf.opacity[1].a, 0);
  moveColorPoint(tf, 0, 1000);
  EXPECT_EQ(tf.color[0].x, 200);
  EXPECT_NO_THROW(tf.validate("edited"));
}

TEST(TfEdit, TheLastPointCannotBeRemoved) {
  TransferFunction tf = threePoints();
  EXPECT_TRUE(removeOpacityPoint(tf, 1));
  EXPECT_TRUE(removeOpacityPoint(tf, 0));
  EXPECT_FALSE(removeOpacityPoint(tf, 0));
  EXPECT_EQ(tf.opacity.size(), 1u);
  EXPECT_FALSE(removeOpacityPoint(tf, 5));
  EXPECT_TRUE(removeColorPoint(tf, 0));
  EXPECT_FALSE(removeColorPoint(tf, 0));
  EXPECT_NO_THROW(tf.validate("edited"));
}

TEST(TfEdit, WindowLevelMovesAndWidensTheWholeShape) {
  TransferFunction tf = threePoints();
  Window from = windowOf(tf);
  EXPECT_DOUBLE_EQ(from.level, 100);
  EXPECT_DOUBLE_EQ(from.width, 200);
  Window to{1000, 50};
  TransferFunction moved = windowLevel(tf, from, to);
  EXPECT_DOUBLE_EQ(moved.lowest(), 975);
  EXPECT_DOUBLE_EQ(moved.highest(), 1025);
  // The shape is the same function of the window coordinate: a(x') = a(x).
  for (double x : {0.0, 37.0, 100.0, 150.0, 200.0}) {
    double mapped = to.level + (x - from.level) * to.width / from.width;
    EXPECT_NEAR(moved.opacityAt(mapped), tf.opacityAt(x), 1e-12) << x;
    EXPECT_NEAR(moved.colorAt(mapped).r, tf.colorAt(x).r, 1e-12) << x;
  }
  // A width of zero is raised to the minimum and the order kept.
  TransferFunction narrow = windowLevel(tf, from, {0, 0}, 1.0);
  EXPECT_DOUBLE_EQ(narrow.highest() - narrow.lowest(), 1.0);
  EXPECT_NO_THROW(narrow.validate("edited"));
}

// One window/level drag for the view, the TF editor and the slice views: horizontal is the
// window (right widens), vertical the level (up raises); screen y runs down.
TEST(TfEdit, WindowLevelDragHasOneConvention) {
  const Window start{100, 200};
  Window right = windowDragged(start, 50, 0, 2.0);
  EXPECT_DOUBLE_EQ(right.level, 100);
  EXPECT_DOUBLE_EQ(right.width, 200 * std::exp(0.5));
  Window left = windowDragged(start, -50, 0, 2.0);
  EXPECT_DOUBLE_EQ(left.width, 200 * std::exp(-0.5));
  Window up = windowDragged(start, 0, -30, 2.0);  // 30 pixels up
  EXPECT_DOUBLE_EQ(up.level, 160);
  EXPECT_DOUBLE_EQ(up.width, 200);
  Window down = windowDragged(start, 0, 30, 2.0);
  EXPECT_DOUBLE_EQ(down.level, 40);
  // Back where it began, the window is the start's.
  Window back = windowDragged(start, 0, 0, 2.0);
  EXPECT_DOUBLE_EQ(back.level, start.level);
  EXPECT_DOUBLE_EQ(back.width, start.width);
}

TEST(TfEdit, OpacityFactorScalesAndClamps) {
  TransferFunction tf = threePoints();
  TransferFunction doubled = scaledOpacity(tf, 2);
  EXPECT_DOUBLE_EQ(doubled.opacity[1].a, 1.0);
  EXPECT_DOUBLE_EQ(doubled.opacity[2].a, 1.0);
  EXPECT_DOUBLE_EQ(scaledOpacity(tf, 0.5).opacity[1].a, 0.25);
  EXPECT_DOUBLE_EQ(scaledOpacity(tf, -3).opacity[2].a, 0.0);
}

TEST(TfEdit, PickingFindsTheNearestPointWithinTheRadius) {
  TransferFunction tf = threePoints();
  // 1 data unit and 0.01 opacity per pixel: (103, 0.52) is 3.6 px from point 1.
  EXPECT_EQ(pickOpacityPoint(tf, 103, 0.52, 1.0, 0.01, 8), 1);
  EXPECT_EQ(pickOpacityPoint(tf, 120, 0.52, 1.0, 0.01, 8), -1);
  EXPECT_EQ(pickColorPoint(tf, 195, 1.0, 6), 1);
  EXPECT_EQ(pickColorPoint(tf, 100, 1.0, 6), -1);
}

}  // namespace
}  // namespace volray::view
