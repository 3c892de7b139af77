// Slices of a volume (CONTRACT §15): planes through the patient frame (LPS), resliced by
// trilinear interpolation in each volume's own index coordinates, displayed in the
// radiological convention by default. What `volray slice` writes and the viewer's slice
// views show: one geometry, one reslice, one display mapping.
//
// A slice is a grid of square pixels whose centres are world points
//   p(c, r) = first + pixelMm * (c * right + r * down),
// `right` and `down` unit directions in the plane and `normal` across it; the slice's
// position is p . normal (mm). Radiological display (as 3D Slicer, ITK-SNAP):
//   axial    right = +x (the patient's left on the image's right), down = +y (anterior up)
//   coronal  right = +x, down = -z (superior up)
//   sagittal right = +y (anterior on the left), down = -z
// The neurological convention mirrors axial and coronal (right = -x); sagittal is the same.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/figure.hpp"
#include "core/image.hpp"
#include "core/json_fields.hpp"
#include "core/volume.hpp"

namespace volray {

struct TransferFunction;

enum class SlicePlane { axial, coronal, sagittal };
inline constexpr EnumName<SlicePlane> kSlicePlaneNames[] = {{SlicePlane::axial, "axial"},
                                                            {SlicePlane::coronal, "coronal"},
                                                            {SlicePlane::sagittal, "sagittal"}};
constexpr std::span<const EnumName<SlicePlane>> enumNames(SlicePlane) {
  return kSlicePlaneNames;
}

enum class SliceConvention { radiological, neurological };
inline constexpr EnumName<SliceConvention> kSliceConventionNames[] = {
    {SliceConvention::radiological, "radiological"},
    {SliceConvention::neurological, "neurological"}};
constexpr std::span<const EnumName<SliceConvention>> enumNames(SliceConvention) {
  return kSliceConventionNames;
}

// world: planes of the patient frame, an oblique volume resliced across its voxels;
// volume: the planes of the volume's own index axes nearest to them.
enum class SliceAlign { world, volume };
inline constexpr EnumName<SliceAlign> kSliceAlignNames[] = {{SliceAlign::world, "world"},
                                                            {SliceAlign::volume, "volume"}};
constexpr std::span<const EnumName<SliceAlign>> enumNames(SliceAlign) {
  return kSliceAlignNames;
}

// The viewer's views: the 3D view alone; four-up (axial, 3D / coronal, sagittal, as 3D
// Slicer's Four-Up); conventional (the 3D view over the three slices in a row, as
// Slicer's Conventional); one slice alone.
enum class ViewLayout { threeD, fourUp, conventional, axial, coronal, sagittal };
inline constexpr EnumName<ViewLayout> kViewLayoutNames[] = {
    {ViewLayout::threeD, "3d"},
    {ViewLayout::fourUp, "four-up"},
    {ViewLayout::conventional, "conventional"},
    {ViewLayout::axial, "axial"},
    {ViewLayout::coronal, "coronal"},
    {ViewLayout::sagittal, "sagittal"}};
constexpr std::span<const EnumName<ViewLayout>> enumNames(ViewLayout) {
  return kViewLayoutNames;
}

struct WindowLevel {
  double window = 1, level = 0.5;  // grey 0 at level - window / 2, 1 at level + window / 2
  bool operator==(const WindowLevel&) const = default;
};

// The scene's "slices": how slices are shown (the viewer's slice views, `volray slice`).
struct SliceViews {
  ViewLayout layout = ViewLayout::threeD;
  SliceConvention convention = SliceConvention::radiological;
  SliceAlign align = SliceAlign::world;
  std::optional<glm::dvec3> crosshair;     // LPS mm; none: the volume's centre
  std::optional<WindowLevel> windowLevel;  // none: defaultWindowLevel
  bool tfColors = false;                   // the TF's colours over the grey
  bool planesIn3d = true;                  // the viewer's 3D view outlines the slices' planes
  bool operator==(const SliceViews&) const = default;
};
SliceViews parseSliceViews(JsonFields f);
Json sliceViewsJson(const SliceViews& s);

// The directions of a plane's grid (unit, orthogonal; right x down = normal or -normal).
struct SliceFrame {
  glm::dvec3 right{1, 0, 0}, down{0, 1, 0}, normal{0, 0, 1};
  bool operator==(const SliceFrame&) const = default;
};
SliceFrame sliceFrame(SlicePlane plane, SliceConvention convention, SliceAlign align,
                      const Volume& volume);

// The volume's box of voxel centres along a frame's axes, [lo, hi] mm each.
struct SliceExtent {
  glm::dvec2 right{0.0}, down{0.0}, normal{0.0};
};
SliceExtent sliceExtent(const Volume& volume, const SliceFrame& frame);

struct SliceGrid {
  SlicePlane plane = SlicePlane::axial;
  int width = 0, height = 0;
  double pixelMm = 1;
  glm::dvec3 first{0.0};  // the centre of pixel (0, 0)
  SliceFrame frame;
  bool operator==(const SliceGrid&) const = default;
  double position() const { return glm::dot(first, frame.normal); }
  glm::dvec3 worldAt(double col, double row) const {
    return first + pixelMm * (col * frame.right + row * frame.down);
  }
  // The pixel coordinates of a world point projected on the plane (centres at integers).
  glm::dvec2 pixelOf(const glm::dvec3& p) const {
    return glm::dvec2(glm::dot(p - first, frame.right), glm::dot(p - first, frame.down)) / pixelMm;
  }
};

// Where the grid lies on its plane.
struct SliceFit {
  glm::ivec2 size{0};   // pixels; 0 x 0: the extent at the smallest spacing, square pixels
  double zoom = 1;      // > 1 magnifies, about the centre
  glm::dvec2 pan{0.0};  // mm along right and down: the point shown at the centre
};
// The grid at `position` mm along the frame's normal: the volume's extent in the plane,
// centred, with square pixels (the smallest spacing, or what fits `fit.size`).
SliceGrid sliceGrid(const Volume& volume, SlicePlane plane, const SliceFrame& frame,
                    double position, const SliceFit& fit = {});
// The default position: the centre of the volume's extent along the normal.
double centrePosition(const Volume& volume, const SliceFrame& frame);

// `count` positions evenly through the extent along the normal, each at the middle of its
// share: lo + (k + 1/2)(hi - lo)/count (a montage, batch's slice views).
std::vector<double> evenlySpacedPositions(const Volume& volume, const SliceFrame& frame, int count);

// The volume's value at each pixel, row-major from the top: trilinear in its index
// coordinates; NaN where the point lies outside the box of voxel centres, +infinity where
// the stencil weighs a non-finite voxel (CONTRACT §11).
std::vector<float> reslice(const Volume& volume, const SliceGrid& grid);
// One point, as reslice samples it.
float sampleTrilinear(const Volume& volume, const glm::dvec3& world);

// The window of the values between the 0.5th and 99.5th percentiles (as Slicer's
// automatic window/level); named presets for CT in HU (Slicer's: brain, bone, lung,
// soft-tissue).
WindowLevel defaultWindowLevel(const Volume& volume);
std::optional<WindowLevel> windowPreset(const std::string& name);
std::vector<std::string> windowPresetNames();

// The displayed slice: grey by the window, the TF's colour over it by the TF's opacity
// when `tf` is given; outside black, masked the TF's nanColor (black without). Alpha 1.
Image sliceImage(const std::vector<float>& values, const SliceGrid& grid, const WindowLevel& wl,
                 const TransferFunction* tf = nullptr);

// A volume after the first drawn over a slice (CONTRACT §15): a label map's visible labels
// in their colours, each by its opacity (the table's, at its unit distance) times
// `opacity`; an intensity volume's TF colour by the TF's opacity times `opacity`. Each
// sampled in its own index coordinates: labels by their reconstruction (the vote or the
// nearest voxel, never a number between two labels), values trilinear.
struct FrameLayer;
struct SliceOverlay {
  const FrameLayer* layer = nullptr;  // at opacity factor 1
  double opacity = 1;                 // the volume's opacity factor, in [0, 1]
};
void overlaySlice(Image& image, const SliceGrid& grid, const std::vector<SliceOverlay>& overlays);

// The patient directions at the image's four edges ('L' 'R' 'P' 'A' 'S' 'I' of each
// edge's direction by its largest LPS component).
struct SliceLetters {
  char left, right, top, bottom;
};
SliceLetters sliceLetters(const SliceFrame& frame);
// "axial z = 12.5 mm" (world alignment) or "axial 12.5 mm" (the volume's planes).
std::string slicePositionText(const SliceGrid& grid, SliceAlign align);

// The annotations of a slice drawn at (x0, y0) of `figure`'s canvas: the four edges'
// letters (with `letters`), the position at the top left and a scale bar at the bottom
// right, as the viewer's slice views show them.
void addSliceAnnotations(Figure& figure, const SliceGrid& grid, SliceAlign align, int x0, int y0,
                         bool letters);

}  // namespace volray
