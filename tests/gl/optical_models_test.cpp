// The optical models of CONTRACT §10 on the GPU and in the CPU reference, against answers
// derived here for a homogeneous slab, and against each other on the blob phantom.
#include <gtest/gtest.h>

#include <cmath>

#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

// An 11^3 constant cube of unit spacing, seen straight on along +y by an orthographic
// camera: every pixel's ray crosses D = 10 mm of it, and a light along y reaches every
// sample through the faces y = 0 or y = 10 only.
const Volume& cube() {
  static Volume v = test::constantCube(11, 1.0, 1.0);
  return v;
}
constexpr double kDepth = 10.0;

Camera straightOn() {
  CameraSpec spec;
  spec.parallelScale = 2.0;
  return spec.resolve(cube().bounds());
}

RenderSettings slabSettings(OpticalModel model) {
  RenderSettings s;
  s.width = s.height = 9;  // pixel 4 is the centre
  s.termination = 0;
  s.model = model;
  s.background = {0.2, 0.3, 0.4};
  return s;
}

// kappa = 0.2 per mm: kappa D = 2.
const double kKappa = 0.2, kOpacity = 1 - std::exp(-kKappa);  // per 1 mm unit distance

glm::dvec3 centre(const Image& im) {
  return glm::dvec3(im.at(4, 4));
}

void expectNear(const glm::dvec3& got, const glm::dvec3& want, double tolerance,
                const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << " channel " << c;
}

// Both renderers of the same frame against the same analytic colour.
void expectBoth(const RenderSettings& s, const TransferFunction& tf, const glm::dvec3& want,
                double gpuTolerance, const std::string& what) {
  Frame frame = test::frameOf(cube(), tf, straightOn(), s, 0.25);
  expectNear(centre(test::renderFrame(cube(), frame)), want, gpuTolerance, what + " (GPU)");
  ReferenceOptions o;
  o.tolerance = 1e-6;
  expectNear(centre(renderReference(cube(), frame, o).image), want, 1e-4, what + " (reference)");
}

// Single scattering in the slab, colour c, albedo A, one directional light of irradiance E
// along y, isotropic phase p = 1/(4 pi). With s the depth along the view ray (T(s) = e^-ks):
//   emission of the absorbed share: int_0^D (1 - A) c k e^-ks ds = (1 - A) c (1 - e^-kD);
//   lit from the front (the light behind the camera, T_l(s) = e^-ks, scattered back, cos = -1):
//     int_0^D A c k E p e^-2ks ds = A c E p (1 - e^-2kD) / 2;
//   lit from behind (T_l(s) = e^-k(D - s), scattered forward, cos = +1):
//     int_0^D A c k E p e^-ks e^-k(D - s) ds = A c E p k D e^-kD;
// plus the background through the slab, bg e^-kD.
TEST(OpticalModels, SingleScatteringInASlabIsTheAnalyticIntegral) {
  const glm::dvec3 c(0.9, 0.6, 0.3);
  const double A = 0.7, E = 3.0, p = 1 / (4 * M_PI);
  TransferFunction tf = test::constantTf(c, kOpacity);
  RenderSettings s = slabSettings(OpticalModel::singleScattering);
  s.scattering.albedo = A;
  Light light;
  light.intensity = E;
  const double kD = kKappa * kDepth, through = std::exp(-kD);
  const glm::dvec3 emission = (1 - A) * c * (1 - through), behind = s.background * through;

  light.direction = glm::dvec3(0, -1, 0);  // toward the camera's side: lit from the front
  s.scattering.lights = {light};
  expectBoth(s, tf, emission + A * c * E * p * (1 - std::exp(-2 * kD)) / 2.0 + behind, 1e-3,
             "front");
  light.direction = glm::dvec3(0, 1, 0);  // lit from behind
  s.scattering.lights = {light};
  expectBoth(s, tf, emission + A * c * E * p * kD * through + behind, 1e-3, "behind");
  // The light volume holds the same transmittance on a coarser grid: exact for the slab's
  // exponential to within its 16-bit floats and trilinear interpolation of e^-k(D - s).
  s.scattering.shadows = ShadowMethod::lightVolume;
  Frame frame = test::frameOf(cube(), tf, straightOn(), s, 0.25);
  expectNear(centre(test::renderFrame(cube(), frame)),
             emission + A * c * E * p * kD * through + behind, 3e-3, "behind, light volume");
}

TEST(OpticalModels, AlbedoZeroIsEmissionAbsorption) {
  Volume blob = test::blobPhantom();
  TransferFunction tf = test::blueToOrange(blob, 0.6);
  Camera camera = test::obliqueView(blob);
  RenderSettings ea;
  ea.width = ea.height = 32;
  RenderSettings ss = ea;
  ss.model = OpticalModel::singleScattering;
  ss.scattering.albedo = 0;
  Image a = test::renderVolume(blob, tf, camera, ea, 0.5);
  Image b = test::renderVolume(blob, tf, camera, ss, 0.5);
  EXPECT_LT(test::maxDifference(a, b, 4), 1e-6);
  EXPECT_GT(test::maxDifference(a, Image(32, 32), 4), 0.1);  // not an empty picture
}

TEST(OpticalModels, EmissionOnlyOfAConstantFieldIsColourTimesOpticalDepth) {
  const glm::dvec3 c(0.1, 0.2, 0.3);
  RenderSettings s = slabSettings(OpticalModel::emissionOnly);
  // L = c k D + background (nothing attenuates), alpha = 1 - e^-kD.
  expectBoth(s, test::constantTf(c, kOpacity), c * kKappa * kDepth + s.background, 1e-4,
             "emission-only");
  Frame frame = test::frameOf(cube(), test::constantTf(c, kOpacity), straightOn(), s, 0.25);
  EXPECT_NEAR(test::renderFrame(cube(), frame).at(4, 4).a, 1 - std::exp(-kKappa * kDepth), 1e-5);
  // An opaque TF value emits as a = 1 - 1e-6: finite.
  Image opaque = test::renderFrame(
      cube(), test::frameOf(cube(), test::constantTf(c, 1.0), straightOn(), s, 0.25));
  expectNear(centre(opaque), c * (-std::log(1e-6)) * kDepth + s.background, 1e-3, "opaque");
}

TEST(OpticalModels, AbsorptionOnlyAttenuatesTheBackground) {
  RenderSettings s = slabSettings(OpticalModel::absorptionOnly);
  s.background = {1, 1, 1};
  // A grey TF attenuates every channel by e^-kD; a coloured one by e^-k (1 - c) D.
  const double through = std::exp(-kKappa * kDepth);
  expectBoth(s, test::constantTf({0.5, 0.5, 0.5}, kOpacity), glm::dvec3(through), 1e-4, "grey");
  expectBoth(s, test::constantTf({1.0, 0.5, 0.0}, kOpacity),
             glm::dvec3(1.0, std::exp(-0.5 * kKappa * kDepth), through), 1e-4, "tinted");
  // Opaque: black, except where the tint lets a channel through untouched.
  expectBoth(s, test::constantTf({1.0, 0.5, 0.0}, 1.0), glm::dvec3(1.0, 0.0, 0.0), 1e-6, "opaque");
}

// Every model against the reference on the phantom, at a fine step: the GPU converges to
// the same integral (shadow rays with their own step of 2 primary steps).
TEST(OpticalModels, EachModelAgreesWithTheReferenceOnThePhantom) {
  Volume blob = test::blobPhantom();
  TransferFunction tf = test::blueToOrange(blob, 0.5);
  Camera camera = test::obliqueView(blob);
  struct Case {
    const char* name;
    OpticalModel model;
    PhaseFunction phase;
    bool pointLight, shaded;
  };
  for (const Case& k : {Case{"emission-only", OpticalModel::emissionOnly, {}, false, false},
                        Case{"absorption-only", OpticalModel::absorptionOnly, {}, false, false},
                        Case{"single, HG", OpticalModel::singleScattering,
                             PhaseFunction::henyeyGreenstein, false, false},
                        Case{"single, point light, Rayleigh", OpticalModel::singleScattering,
                             PhaseFunction::rayleigh, true, false},
                        Case{"single, surface blend", OpticalModel::singleScattering,
                             PhaseFunction::schlick, false, true}}) {
    RenderSettings s;
    s.width = s.height = 24;
    s.termination = 0;
    s.model = k.model;
    s.background = {0.3, 0.3, 0.3};
    if (k.model == OpticalModel::absorptionOnly) s.background = {1, 1, 1};
    s.scattering.phase.function = k.phase;
    s.scattering.phase.g = 0.4;
    Light light;
    if (k.pointLight)
      light.position = glm::dvec3(30, -40, 20);  // outside the box, lighting it from one side
    else
      light.direction = glm::normalize(glm::dvec3(1, -1, 1));
    light.intensity = k.pointLight ? 4 * M_PI * 2500 : 4 * M_PI;
    s.scattering.lights = {light};
    if (k.shaded) s.shading.model = ShadingModel::blinnPhong;
    Frame frame = test::frameOf(blob, tf, camera, s, 0.125);
    Image gpu = test::renderFrame(blob, frame);
    ReferenceResult ref = renderReference(blob, frame, {});
    EXPECT_LT(test::maxDifference(gpu, ref.image), 4e-3) << k.name;
    EXPECT_GT(test::maxDifference(ref.image, Image(24, 24)), 0.05) << k.name << ": not empty";
  }
}

}  // namespace
}  // namespace volray

namespace volray {
namespace {

// llvmpipe ends all of a pixel's loops once they have run 65535 iterations together, so
// shadow rays inside a fine walk would be cut short silently: the ray caster sees which
// walks did not end by their own rule and refuses the image, naming the way out.
TEST(OpticalModels, ShadowRaysBeyondSoftwareGlsLoopBudgetAreRefusedNotShown) {
  ASSERT_TRUE(test::sharedContext().isSoftware());  // the OSMesa context of the tests
  RenderSettings s = slabSettings(OpticalModel::singleScattering);
  Light light;
  light.direction = glm::dvec3(0, 1, 0);
  s.scattering.lights = {light};
  TransferFunction tf = test::constantTf({1, 1, 1}, kOpacity);
  // 1000 segments along the slab, each with a shadow ray of up to 500: far past 65535.
  Frame fine = test::frameOf(cube(), tf, straightOn(), s, 0.01);
  try {
    test::renderFrame(cube(), fine);
    ADD_FAILURE() << "a cut-short image was returned";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pixels' shadow rays need more than the 65535 loop "
                                         "iterations software GL runs per pixel"),
              std::string::npos)
        << e.what();
  }
  // The same slab with the light volume (one shadow ray per texel) renders.
  s.scattering.shadows = ShadowMethod::lightVolume;
  Image im = test::renderFrame(cube(), test::frameOf(cube(), tf, straightOn(), s, 0.01));
  EXPECT_GT(im.at(4, 4).a, 0.8f);
}

// The light volume depends on the lights, the TF and the cropping, not on the primary step:
// the viewer's interaction frames (twice the step) draw with the one already built.
TEST(OpticalModels, TheLightVolumeIsKeptAcrossPrimarySteps) {
  RenderSettings s = slabSettings(OpticalModel::singleScattering);
  s.scattering.shadows = ShadowMethod::lightVolume;
  TransferFunction tf = test::constantTf({1, 1, 1}, kOpacity);
  Raycaster r(test::sharedContext());
  r.upload(cube(), TextureFormat::r32f);
  r.render(test::frameOf(cube(), tf, straightOn(), s, 0.25));
  EXPECT_GT(r.lastLightVolumeMs(), 0.0);  // built
  r.render(test::frameOf(cube(), tf, straightOn(), s, 0.5));
  EXPECT_EQ(r.lastLightVolumeMs(), 0.0);  // kept
  s.scattering.lights = {Light{.direction = glm::dvec3(1, 0, 0)}};
  r.render(test::frameOf(cube(), tf, straightOn(), s, 0.5));
  EXPECT_GT(r.lastLightVolumeMs(), 0.0);  // another light: built again
}

}  // namespace
}  // namespace volray
