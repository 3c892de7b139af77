// Empty-space skipping does not change the image: skipping on against off within 1e-6 on
// every channel, per blend mode and classification, on the blob phantom and (when
// fetched) the real CT and MRI; MIP and MinIP through a ramp that is nowhere flat and
// through one flat at both ends (their extremum starts at the flat end); and it does
// skip: most of the CT's bricks are empty under ct-bone, and its MIP takes fewer samples.
#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>

#include "core/bricks.hpp"
#include "io/volume_reader.hpp"
#include "support/gl_fixture.hpp"
#include "support/image_checks.hpp"
#include "support/phantoms.hpp"

namespace volray {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  Blend blend;
  Classification classification;
  ShadingModel shading;
  Interpolation interpolation = Interpolation::linear;
};

const Case kCases[] = {
    {"composite post", Blend::composite, Classification::post, ShadingModel::none},
    {"composite pre", Blend::composite, Classification::pre, ShadingModel::none},
    {"composite preintegrated", Blend::composite, Classification::preintegrated,
     ShadingModel::none},
    {"composite shaded", Blend::composite, Classification::post, ShadingModel::blinnPhong},
    {"composite shaded preintegrated", Blend::composite, Classification::preintegrated,
     ShadingModel::blinnPhong},
    {"composite nearest", Blend::composite, Classification::post, ShadingModel::none,
     Interpolation::nearest},
    {"composite cubic", Blend::composite, Classification::post, ShadingModel::none,
     Interpolation::cubic},
    {"mip", Blend::mip, Classification::post, ShadingModel::none},
    {"mip cubic", Blend::mip, Classification::post, ShadingModel::none, Interpolation::cubic},
    {"mip nearest", Blend::mip, Classification::post, ShadingModel::none, Interpolation::nearest},
    {"minip", Blend::minip, Classification::post, ShadingModel::none},
    {"isosurface", Blend::isosurface, Classification::post, ShadingModel::blinnPhong},
};

// `tf` for compositing and the isosurface; MIP and MinIP see every value through a grey
// ramp that is nowhere transparent, so their images are not empty either, and through a
// ramp flat below 30 % and above 70 % of the range (MIP: black and clear to white and
// opaque; MinIP the reverse, so that the minima it finds are not clear).
void expectSkippingChangesNothing(const Volume& v, const TransferFunction& tf, double iso,
                                  int size) {
  Camera cam = CameraSpec{}.resolve(v.bounds());
  TransferFunction ramp, flatEnded, flatEndedReversed;
  ramp.color = {{v.minValue, {0, 0, 0}}, {v.maxValue, {1, 1, 1}}};
  ramp.opacity = {{v.minValue, 0.2}, {v.maxValue, 1}};
  double lo = v.minValue + 0.3 * (v.maxValue - v.minValue);
  double hi = v.minValue + 0.7 * (v.maxValue - v.minValue);
  flatEnded.color = {{lo, {0, 0, 0}}, {hi, {1, 1, 1}}};
  flatEnded.opacity = {{lo, 0}, {hi, 1}};
  flatEndedReversed.color = {{lo, {1, 1, 1}}, {hi, {0, 0, 0}}};
  flatEndedReversed.opacity = {{lo, 1}, {hi, 0}};
  for (const Case& c : kCases)
    for (const TransferFunction* extremumTf : {&ramp, &flatEnded}) {
      bool extremum = c.blend == Blend::mip || c.blend == Blend::minip;
      if (!extremum && extremumTf != &ramp) continue;
      RenderSettings s;
      s.width = s.height = size;
      s.blend = c.blend;
      s.classification = c.classification;
      s.shading.model = c.shading;
      s.interpolation = c.interpolation;
      s.iso = iso;
      double step = 0.5 * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
      s.skipEmpty = true;
      const TransferFunction& used = !extremum                 ? tf
                                     : extremumTf == &ramp     ? ramp
                                     : c.blend == Blend::minip ? flatEndedReversed
                                                               : flatEnded;
      const char* which = extremumTf == &ramp ? "" : " (flat-ended TF)";
      Image on = test::renderVolume(v, used, cam, s, step);
      s.skipEmpty = false;
      Image off = test::renderVolume(v, used, cam, s, step);
      EXPECT_LE(test::maxDifference(on, off, 4), 1e-6) << c.name << which;
      EXPECT_GT(test::maxDifference(off, Image(size, size), 4), 0.05)
          << c.name << which << ": empty image";
    }
}

// Samples the walk took for the whole frame (the shader's own count, COUNT_SAMPLES).
double samplesTaken(const Volume& v, const Frame& frame) {
  Raycaster raycaster(test::sharedContext());
  raycaster.upload(v, TextureFormat::r32f);
  std::vector<float> counts = raycaster.countSamples(frame);
  return std::accumulate(counts.begin(), counts.end(), 0.0);
}

TEST(EmptySpaceSkipping, ChangesNothingOnThePhantom) {
  Volume v = test::blobPhantom();
  TransferFunction tf;
  tf.color = {{0, {0.2, 0.4, 0.8}}, {300, {1, 0.8, 0.6}}};
  tf.opacity = {{0, 0}, {60, 0}, {120, 0.3}, {300, 0.9}};  // the outer shell is empty
  expectSkippingChangesNothing(v, tf, 80, 64);
}

const Volume* fetched(const char* relative) {
  static std::map<std::string, std::optional<Volume>> cache;
  auto& slot = cache[relative];
  fs::path p = fs::path(VOLRAY_SOURCE_DIR) / relative;
  if (!slot && fs::exists(p)) slot = readVolume(p.string());
  return slot ? &*slot : nullptr;
}

TEST(EmptySpaceSkipping, ChangesNothingOnTheRealCtAndMri) {
  const Volume* ct = fetched("data/cranium_ct.vti");
  const Volume* mri = fetched("data/mri/ch2better.nii.gz");
  if (!ct || !mri) GTEST_SKIP() << "the real CT or MRI is absent: run tools/fetch_data.sh";
  expectSkippingChangesNothing(*ct, preset("ct-bone", ct->minValue, ct->maxValue), 400, 96);
  expectSkippingChangesNothing(*mri, preset("ramp", mri->minValue, mri->maxValue), 60, 96);
  // Most bricks of the CT are empty for bone: the skipping has something to skip.
  BrickGrid g = buildBrickGrid(*ct);
  std::vector<std::uint8_t> empty =
      emptyBricks(g, preset("ct-bone", ct->minValue, ct->maxValue), 1.0);
  double share = double(std::count(empty.begin(), empty.end(), 1)) / double(empty.size());
  EXPECT_GT(share, 0.4);
  // The CT's MIP through a TF flat below -200 HU (VTK's MIP scene) takes far fewer samples
  // than without skipping (0.21 of them at 96² from the default view).
  TransferFunction mipTf;
  mipTf.color = {{-200, {0, 0, 0}}, {2000, {1, 1, 1}}};
  mipTf.opacity = {{-1024, 1}};
  RenderSettings s;
  s.width = s.height = 96;
  s.blend = Blend::mip;
  Camera cam = CameraSpec{}.resolve(ct->bounds());
  double skipped = samplesTaken(*ct, test::frameOf(*ct, mipTf, cam, s, 0.5));
  s.skipEmpty = false;
  double all = samplesTaken(*ct, test::frameOf(*ct, mipTf, cam, s, 0.5));
  EXPECT_GT(all, 0);
  EXPECT_LT(skipped, 0.35 * all) << skipped << " of " << all;
}

TEST(EmptySpaceSkipping, BrickRangesCoverTheirMargin) {
  // A single hot voxel is inside the range of every brick whose samples can touch it.
  for (int hot : {15, 16}) {
    Volume v = test::constantCube(33, 1.0, 0.0);
    v.editValues()[(std::size_t(hot) * 33 + hot) * 33 + hot] = 5;  // voxel (hot, hot, hot)
    v.finalize("cube");
    BrickGrid g = buildBrickGrid(v), cubic = mergedWithNeighbours(g);
    ASSERT_EQ(g.count, glm::ivec3(5));
    for (int b = 0; b < 5; ++b) {
      // Brick b covers index points [8b, 8b + 8]. Trilinear samples there read voxels
      // 8b .. 8b + 9: voxel 15 only brick 1's, voxel 16 bricks 1 and 2 (at 16 exactly
      // brick 2's, and brick 1's cells up to 17). Cubic reads one more voxel on each side:
      // 15 is then brick 2's too (from 15.0), 16 brick 1's and 2's; widened grids hold at
      // least those.
      bool trilinear = b == 1 || (b == 2 && hot == 16);
      bool bicubic = b == 1 || b == 2;
      glm::vec2 r = g.range[(std::size_t(b) * 5 + b) * 5 + b];
      EXPECT_EQ(r.y, trilinear ? 5.0f : 0.0f) << hot << " " << b;
      if (bicubic) {
        EXPECT_EQ(cubic.range[(std::size_t(b) * 5 + b) * 5 + b].y, 5.0f) << hot << " " << b;
      }
    }
  }
  TransferFunction tf;
  tf.color = {{0, {1, 1, 1}}};
  tf.opacity = {{0, 0}, {1, 0}, {2, 0.5}};
  EXPECT_DOUBLE_EQ(maxOpacity(tf, -1, 0.5), 0);
  EXPECT_DOUBLE_EQ(maxOpacity(tf, 0.5, 1.5), 0.25);
  EXPECT_DOUBLE_EQ(maxOpacity(tf, 1.5, 9), 0.5);
}

// An 8-voxel brick reads the voxels of the 2 x 2 x 2 block of 4-voxel bricks at its low
// corner, and a block's range is the merge of its bricks', clipped at the grid's edge.
TEST(EmptySpaceSkipping, CoarseAndBlockGridsMatchTheirFineBricks) {
  Volume v = test::constantCube(37, 1.0, 0.0);
  std::uint32_t state = 12345;
  for (float& x : v.editValues()) {
    state = state * 1664525u + 1013904223u;
    x = float(state >> 20);
  }
  v.finalize("noise");
  BrickGrid fine = buildBrickGrid(v, 4);
  BrickGrid direct = buildBrickGrid(v, 8), block = mergedWithUpperNeighbours(fine);
  ASSERT_EQ(fine.count, glm::ivec3(10));
  ASSERT_EQ(direct.count, glm::ivec3(5));
  EXPECT_EQ(direct.edge, 8);
  auto at = [](int x, int y, int z) { return (std::size_t(z) * 10 + y) * 10 + x; };
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        ASSERT_EQ(direct.range[(std::size_t(z) * 5 + y) * 5 + x],
                  block.range[at(2 * x, 2 * y, 2 * z)])
            << x << " " << y << " " << z;
  for (int z : {0, 4, 9})
    for (int y : {0, 9})
      for (int x : {3, 9}) {
        glm::vec2 want = fine.range[at(x, y, z)];
        for (int dz = 0; dz <= 1; ++dz)
          for (int dy = 0; dy <= 1; ++dy)
            for (int dx = 0; dx <= 1; ++dx)
              if (x + dx < 10 && y + dy < 10 && z + dz < 10) {
                glm::vec2 o = fine.range[at(x + dx, y + dy, z + dz)];
                want = glm::vec2(std::min(want.x, o.x), std::max(want.y, o.y));
              }
        EXPECT_EQ(block.range[at(x, y, z)], want) << x << " " << y << " " << z;
      }
}

// The grid of slices read back from a 16-bit texture (texel u, value = origin + scale u)
// equals the grid of the float values those texels stand for.
TEST(EmptySpaceSkipping, GridFromTexelSlicesMatchesTheVolumes) {
  const glm::ivec3 dims(13, 9, 11);
  const double origin = -1024, scale = 0.5;
  std::vector<std::uint16_t> texels(std::size_t(dims.x) * dims.y * dims.z);
  std::uint32_t state = 777;
  for (std::uint16_t& u : texels) {
    state = state * 1664525u + 1013904223u;
    u = std::uint16_t(state >> 16);
  }
  Volume v = test::constantCube(1, 1.0, 0.0);
  v.dims = dims;
  std::vector<float>& f = v.editValues();
  f.resize(texels.size());
  for (std::size_t n = 0; n < f.size(); ++n) f[n] = float(origin + scale * texels[n]);
  v.finalize("texels");
  for (int edge : {4, 8}) {
    BrickGridBuilder builder(dims, edge);
    for (int k = 0; k < dims.z; ++k)
      builder.addSlice(&texels[std::size_t(k) * dims.x * dims.y], origin, scale);
    BrickGrid fromTexels = std::move(builder).finish(), fromVolume = buildBrickGrid(v, edge);
    ASSERT_EQ(fromTexels.count, fromVolume.count);
    ASSERT_EQ(fromTexels.count, brickCount(dims, edge));
    for (std::size_t b = 0; b < fromVolume.range.size(); ++b)
      ASSERT_EQ(fromTexels.range[b], fromVolume.range[b]) << edge << " " << b;
  }
  BrickGridBuilder cut(dims, 8);
  cut.addSlice(texels.data(), origin, scale);
  EXPECT_THROW(std::move(cut).finish(), std::logic_error);
}

TEST(EmptySpaceSkipping, OctantLeapDistancesAreTheLargestEmptyBoxesAhead) {
  // Against brute force on a 7 x 5 x 4 grid with a few occupied bricks, and with none.
  const glm::ivec3 c(7, 5, 4);
  const std::vector<glm::ivec3> occupied = {{1, 1, 0}, {6, 4, 3}, {3, 0, 2}};
  std::vector<std::uint8_t> empty(std::size_t(c.x) * c.y * c.z, 1);
  auto at = [&](glm::ivec3 b) { return (std::size_t(b.z) * c.y + b.y) * c.x + b.x; };
  auto inside = [&](glm::ivec3 b) {
    return glm::all(glm::greaterThanEqual(b, glm::ivec3(0))) && glm::all(glm::lessThan(b, c));
  };
  for (glm::ivec3 b : occupied) empty[at(b)] = 0;
  int leapsFurther = 0;  // bricks where an octant's box reaches past the chessboard distance
  for (int o = 0; o < 8; ++o) {
    std::vector<float> d = octantLeapDistances(empty, c, o);
    ASSERT_EQ(d.size(), empty.size());
    const glm::ivec3 s((o & 1) ? -1 : 1, (o & 2) ? -1 : 1, (o & 4) ? -1 : 1);
    for (int z = 0; z < c.z; ++z)
      for (int y = 0; y < c.y; ++y)
        for (int x = 0; x < c.x; ++x) {
          glm::ivec3 p(x, y, z);
          // The largest D <= 7 whose box p + s v, v in [0, D - 1]^3, holds no occupied brick.
          int want = 0;
          for (int D = 1; D <= 7; ++D) {
            bool clear = true;
            for (int i = 0; i < D && clear; ++i)
              for (int j = 0; j < D && clear; ++j)
                for (int k = 0; k < D && clear; ++k) {
                  glm::ivec3 q = p + s * glm::ivec3(k, j, i);
                  if (inside(q) && !empty[at(q)]) clear = false;
                }
            if (!clear) break;
            want = D;
          }
          EXPECT_EQ(d[at(p)], float(want)) << o << ": " << x << " " << y << " " << z;
          int chessboard = 1 << 20;
          for (glm::ivec3 b : occupied)
            chessboard = std::min(
                chessboard, std::max({std::abs(x - b.x), std::abs(y - b.y), std::abs(z - b.z)}));
          EXPECT_GE(want, std::min(chessboard, 7));  // never shorter than the symmetric box
          leapsFurther += want > chessboard;
        }
  }
  EXPECT_GT(leapsFurther, 0);
  for (int o = 0; o < 8; ++o) {
    std::vector<float> none = octantLeapDistances(std::vector<std::uint8_t>(empty.size(), 1), c, o);
    EXPECT_EQ(*std::min_element(none.begin(), none.end()), 7.0f);  // the largest count
  }
  // A grid longer than a half float counts whole numbers: capped, never rounded up.
  const glm::ivec3 line(3000, 1, 1);
  std::vector<float> open = octantLeapDistances(std::vector<std::uint8_t>(3000, 1), line, 0);
  EXPECT_EQ(*std::max_element(open.begin(), open.end()), float(kLargestLeapDistance));
}

}  // namespace
}  // namespace volray
