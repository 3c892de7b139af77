// NaN-masked volumes (CONTRACT §11) on the GPU and in the reference: a sample whose
// reconstruction weighs a non-finite voxel is empty, for every blend mode and
// classification; against a depth computed here and against each other.
#include <gtest/gtest.h>

#include <cmath>

#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

// An 11^3 constant cube seen along +y by an orthographic camera, with its first five
// j-slices (j = 0 .. 4) NaN: trilinear samples are valid from y = 5 mm on (the cell [4, 5]
// weighs slice 4), nearest ones from y = 4.5 mm (the nearest voxel is finite).
Volume halfMasked() {
  Volume v = test::constantCube(11, 1.0, 1.0);
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 11; ++i) v.editValues()[(std::size_t(k) * 11 + j) * 11 + i] = NAN;
  v.finalize("half-masked");
  return v;
}

Camera alongY(const Volume& v) {
  CameraSpec spec;
  spec.parallelScale = 2.0;
  return spec.resolve(v.bounds());
}

TEST(MaskedVolume, OnlyTheValidDepthAttenuates) {
  Volume v = halfMasked();
  const double kappa = 0.2, a = 1 - std::exp(-kappa);
  TransferFunction tf = test::constantTf({1, 1, 1}, a);
  RenderSettings s;
  s.width = s.height = 9;
  s.termination = 0;
  for (Interpolation interp : {Interpolation::linear, Interpolation::nearest}) {
    double depth = interp == Interpolation::linear ? 5.0 : 5.5;
    for (Classification c :
         {Classification::post, Classification::pre, Classification::preintegrated}) {
      s.interpolation = interp;
      s.classification = c;
      Frame frame = test::frameOf(v, tf, alongY(v), s, 0.25);
      Image gpu = test::renderFrame(v, frame);
      EXPECT_NEAR(gpu.at(4, 4).a, 1 - std::exp(-kappa * depth), 2e-3)
          << toString(interp) << " " << toString(c);
      if (c != Classification::preintegrated) {  // one truth for post and pre-integrated
        ReferenceResult ref = renderReference(v, frame, {});
        EXPECT_NEAR(ref.image.at(4, 4).a, 1 - std::exp(-kappa * depth), 1e-3) << toString(interp);
      }
    }
  }
}

// The blob phantom with a NaN slab through it and scattered infinite voxels: every blend
// mode, classification and model agrees with the reference, and no pixel is NaN. The
// valid region's boundary is a discontinuity the ray caster's midpoint samples place to
// within half a step (pre-integrated: a segment with an invalid cut is dropped whole;
// shaded: no normal where an offset sample is invalid), so the tolerances are wider than
// the unmasked 4e-3; measured at steps 0.1 / 0.05 mm: post 0.0041 / 0.0020, pre-integrated
// 0.0091 / 0.0059, Blinn-Phong 0.0094 / 0.0083, single scattering 0.0045 at 0.1.
TEST(MaskedVolume, EveryBlendModeAgreesWithTheReference) {
  Volume blob = test::blobPhantom();
  for (int k = 0; k < blob.dims.z; ++k)
    for (int j = 0; j < blob.dims.y; ++j)
      for (int i = 0; i < blob.dims.x; ++i) {
        float& x = blob.editValues()[(std::size_t(k) * blob.dims.y + j) * blob.dims.x + i];
        if (i >= 20 && i < 26) x = NAN;  // a slab through the balls
        if ((i * 7 + j * 13 + k * 3) % 97 == 0) x = (i % 2) ? INFINITY : -INFINITY;  // specks
      }
  blob.finalize("masked blob");
  ASSERT_TRUE(blob.masked());
  TransferFunction tf = test::blueToOrange(blob, 0.6);
  Camera camera = test::obliqueView(blob);
  struct Case {
    const char* name;
    Blend blend;
    Classification classification;
    ShadingModel shading;
    OpticalModel model;
    double tolerance;
  };
  for (const Case& k :
       {Case{"composite post", Blend::composite, Classification::post, ShadingModel::none,
             OpticalModel::emissionAbsorption, 6e-3},
        Case{"composite pre-integrated", Blend::composite, Classification::preintegrated,
             ShadingModel::none, OpticalModel::emissionAbsorption, 1.2e-2},
        Case{"composite Blinn-Phong", Blend::composite, Classification::post,
             ShadingModel::blinnPhong, OpticalModel::emissionAbsorption, 1.2e-2},
        Case{"single scattering", Blend::composite, Classification::post, ShadingModel::none,
             OpticalModel::singleScattering, 8e-3},
        Case{"mip", Blend::mip, Classification::post, ShadingModel::none,
             OpticalModel::emissionAbsorption, 1e-2},
        Case{"minip", Blend::minip, Classification::post, ShadingModel::none,
             OpticalModel::emissionAbsorption, 1e-2},
        Case{"average", Blend::average, Classification::post, ShadingModel::none,
             OpticalModel::emissionAbsorption, 1e-2},
        Case{"isosurface", Blend::isosurface, Classification::post, ShadingModel::blinnPhong,
             OpticalModel::emissionAbsorption, 0}}) {
    RenderSettings s;
    s.width = s.height = 32;
    s.termination = 0;
    s.blend = k.blend;
    s.classification = k.classification;
    s.shading.model = k.shading;
    s.model = k.model;
    if (k.blend == Blend::isosurface) s.iso = 60;
    // Shadow rays of 0.4 mm: at 0.2 mm some walks pass software GL's 65535 iterations.
    s.scattering.shadowStep = 4;
    Frame frame = test::frameOf(blob, tf, camera, s, 0.1);
    Image gpu = test::renderFrame(blob, frame);
    for (const auto& p : gpu.pixels)
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c])) << k.name;
    ReferenceResult ref = renderReference(blob, frame, {});
    if (k.blend == Blend::isosurface) {
      // Hits near the slab's faces may differ by a pixel's worth of bisection: count them.
      int differing = 0;
      for (std::size_t p = 0; p < gpu.pixels.size(); ++p)
        differing += std::abs(gpu.pixels[p].a - ref.image.pixels[p].a) > 0.5;
      EXPECT_LE(differing, 8) << k.name;
    } else {
      EXPECT_LT(test::maxDifference(gpu, ref.image, 4), k.tolerance) << k.name;
    }
  }
}

// An infinite voxel never wins the maximum: the MIP with +inf at the phantom's centre
// equals the plain phantom's away from it, and is no brighter at it (the cells around the
// voxel are empty, so the central ray's maximum is what lies outside them).
TEST(MaskedVolume, AnInfiniteVoxelIsNoMaximum) {
  Volume plain = test::blobPhantom(), speck = plain;
  speck.editValues()[(std::size_t(20) * speck.dims.y + 24) * speck.dims.x + 24] = INFINITY;
  speck.finalize("inf at the centre");
  EXPECT_EQ(speck.maxValue, plain.maxValue);
  TransferFunction grey;
  grey.color = {{plain.minValue, {0, 0, 0}}, {plain.maxValue, {1, 1, 1}}};
  grey.opacity = {{plain.minValue, 1.0}};
  RenderSettings s;
  s.width = s.height = 25;
  s.blend = Blend::mip;
  Camera camera = CameraSpec{}.resolve(plain.bounds());
  Image a = test::renderVolume(plain, grey, camera, s, 0.25);
  Image b = test::renderVolume(speck, grey, camera, s, 0.25);
  double away = 0;
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 25; ++i)
      if (std::abs(i - 12) > 1 || std::abs(j - 12) > 1)
        away = std::max(away, double(std::abs(a.at(i, j).r - b.at(i, j).r)));
  EXPECT_LT(away, 1e-6);
  EXPECT_LE(b.at(12, 12).r, a.at(12, 12).r);
  EXPECT_GT(b.at(12, 12).r, 0.0f);
}

}  // namespace
}  // namespace volray
