// The viewer's layouts and slice-view model (app/view/slice_views.hpp).
#include "app/view/slice_views.hpp"

#include <gtest/gtest.h>

namespace volray::view {
namespace {

Volume boxVolume() {
  Volume v;
  v.dims = {11, 21, 6};
  v.spacing = {0.5, 0.5, 2};
  v.values.held().assign(v.voxelCount(), 1.0f);
  v.values.held()[0] = 0;
  v.finalize("test");
  return v;
}

TEST(SliceViews, LayoutsTileTheAreaWithoutOverlap) {
  for (const auto& entry : enumNames(ViewLayout{})) {
    std::vector<ViewRect> views = layoutViews(entry.value, std::nullopt, 890, 560);
    long area = 0;
    for (std::size_t a = 0; a < views.size(); ++a) {
      const ViewRect& r = views[a];
      EXPECT_GE(r.x, 0);
      EXPECT_GE(r.y, 0);
      EXPECT_LE(r.x + r.width, 890) << entry.name;
      EXPECT_LE(r.y + r.height, 560) << entry.name;
      area += long(r.width) * r.height;
      for (std::size_t b = a + 1; b < views.size(); ++b) {
        const ViewRect& o = views[b];
        bool apart = r.x + r.width <= o.x || o.x + o.width <= r.x || r.y + r.height <= o.y ||
                     o.y + o.height <= r.y;
        EXPECT_TRUE(apart) << entry.name << " views " << a << " and " << b;
      }
    }
    EXPECT_GT(area, 890L * 560 * 98 / 100) << entry.name;  // the gaps only
  }
  EXPECT_EQ(layoutViews(ViewLayout::fourUp, std::nullopt, 800, 600).size(), 4u);
  std::vector<ViewRect> one = layoutViews(ViewLayout::fourUp, ViewKind::coronal, 800, 600);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].kind, ViewKind::coronal);
  EXPECT_EQ(one[0].width, 800);
  EXPECT_EQ(nextLayout(ViewLayout::threeD), ViewLayout::fourUp);
  EXPECT_EQ(nextLayout(ViewLayout::sagittal), ViewLayout::threeD);
}

TEST(SliceViews, ScrollMovesOneVoxelStepWithinTheExtent) {
  Volume v = boxVolume();
  SliceViews settings;
  SliceViewsModel m(v, settings);
  EXPECT_EQ(m.crosshair, v.bounds().centre());
  double z = m.crosshair.z;
  m.scroll(v, settings, ViewKind::axial, 1);
  EXPECT_DOUBLE_EQ(m.crosshair.z, z + 2);  // the k spacing
  m.scroll(v, settings, ViewKind::coronal, -3);
  EXPECT_DOUBLE_EQ(m.crosshair.y, v.bounds().centre().y - 1.5);
  m.scroll(v, settings, ViewKind::axial, 100);
  EXPECT_DOUBLE_EQ(m.crosshair.z, v.bounds().hi.z);  // clamped
}

TEST(SliceViews, AClickMovesTheCrosshairInThatPlaneOnly) {
  Volume v = boxVolume();
  SliceViews settings;
  SliceViewsModel m(v, settings);
  ViewRect axial{ViewKind::axial, 100, 50, 200, 400};
  SliceGrid g = m.grid(v, settings, axial);
  double z = m.crosshair.z;
  // The top-left pixel's centre: the right-anterior corner of the extent's fitted grid.
  m.moveCrosshair(g, axial, 100.5, 50.5);
  EXPECT_DOUBLE_EQ(m.crosshair.z, z);
  EXPECT_NEAR(m.crosshair.x, g.first.x, 1e-12);
  EXPECT_NEAR(m.crosshair.y, g.first.y, 1e-12);
  // The other planes pass through the new point.
  ViewRect coronal{ViewKind::coronal, 0, 0, 200, 200};
  EXPECT_NEAR(m.grid(v, settings, coronal).position(), m.crosshair.y, 1e-12);
}

TEST(SliceViews, CropBoxSectionAndItsEdges) {
  Volume v = boxVolume();  // x 0..5, y 0..10, z 0..10 mm
  SliceViews settings;
  SliceViewsModel m(v, settings);
  ViewRect axial{ViewKind::axial, 0, 0, 101, 201};
  SliceGrid g = m.grid(v, settings, axial);
  CropBox crop{{1, 2, 0}, {4, 8, 10}};
  auto section = cropSection(g, crop);
  ASSERT_TRUE(section);
  glm::dvec2 lo = g.pixelOf(crop.lo), hi = g.pixelOf(crop.hi);
  EXPECT_EQ((*section)[0], glm::min(lo, hi));
  // The right edge (x = 4 mm, radiological: +x to the image's right) is the high x face.
  glm::dvec2 onRight((*section)[1].x + 1, 0.5 * ((*section)[0].y + (*section)[1].y));
  auto edge = cropEdgeNear(g, crop, onRight, 3);
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->axis, 0);
  EXPECT_TRUE(edge->high);
  EXPECT_FALSE(cropEdgeNear(g, crop, onRight + glm::dvec2(10, 0), 3));
  dragCropEdge(crop, *edge, g, g.pixelOf({4.5, 5, 5}), v);
  EXPECT_NEAR(crop.hi.x, 4.5, 1e-9);
  dragCropEdge(crop, *edge, g, g.pixelOf({-3, 5, 5}), v);
  EXPECT_NEAR(crop.hi.x, crop.lo.x + v.spacing.x, 1e-9);  // a voxel from the other face
  // Neurological: the same face is at the image's left.
  settings.convention = SliceConvention::neurological;
  SliceGrid n = m.grid(v, settings, axial);
  CropBox c2{{1, 2, 0}, {4, 8, 10}};
  auto left = cropEdgeNear(n, c2, n.pixelOf({4, 5, 5}), 1);
  ASSERT_TRUE(left);
  EXPECT_TRUE(left->high);
  EXPECT_LT(n.pixelOf({4, 5, 5}).x, n.pixelOf({1, 5, 5}).x);
  // A slice outside the box's z range misses it.
  CropBox thin{{1, 2, 0}, {4, 8, 1}};
  EXPECT_FALSE(cropSection(g, thin));
}

TEST(SliceViews, ClipPlaneLineLiesOnThePlane) {
  Volume v = boxVolume();
  SliceViews settings;
  SliceViewsModel m(v, settings);
  SliceGrid g = m.grid(v, settings, {ViewKind::coronal, 0, 0, 120, 90});
  ClipPlane plane{{2, 3, 4}, glm::normalize(glm::dvec3(1, 0.5, 2))};
  auto line = clipLine(g, plane);
  ASSERT_TRUE(line);
  for (const glm::dvec2& p : *line)
    EXPECT_NEAR(glm::dot(g.worldAt(p.x, p.y) - plane.origin, plane.normal), 0, 1e-9);
  EXPECT_GT(glm::length((*line)[1] - (*line)[0]), 120);
  EXPECT_FALSE(clipLine(g, {{0, 0, 0}, {0, 1, 0}}));  // parallel to the coronal plane
}

TEST(SliceViews, WindowLevelDrag) {
  WindowLevel wl = windowLevelDragged({100, 40}, 10, -5, 2);
  EXPECT_DOUBLE_EQ(wl.window, 120);
  EXPECT_DOUBLE_EQ(wl.level, 50);
  EXPECT_GT(windowLevelDragged({100, 40}, -1000, 0, 2).window, 0);
}

}  // namespace
}  // namespace volray::view
