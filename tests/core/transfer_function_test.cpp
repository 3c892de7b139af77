#include "core/transfer_function.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace volray {
namespace {

TransferFunction twoPoint() {
  TransferFunction tf;
  tf.color = {{0, {0, 0, 0}}, {10, {1, 0.5, 0.25}}};
  tf.opacity = {{2, 0.0}, {6, 0.8}};
  return tf;
}

TEST(TransferFunction, IsPiecewiseLinearAndConstantBeyondTheEnds) {
  TransferFunction tf = twoPoint();
  EXPECT_DOUBLE_EQ(tf.opacityAt(4), 0.4);
  EXPECT_DOUBLE_EQ(tf.opacityAt(-100), 0.0);
  EXPECT_DOUBLE_EQ(tf.opacityAt(100), 0.8);
  EXPECT_DOUBLE_EQ(tf.colorAt(2.5).g, 0.125);
  EXPECT_DOUBLE_EQ(tf.colorAt(-1).r, 0.0);
  EXPECT_DOUBLE_EQ(tf.colorAt(11).b, 0.25);
}

TEST(TransferFunction, TwoPointsAtOneXMakeAStepWhereTheLaterHolds) {
  TransferFunction tf = twoPoint();
  tf.opacity = {{0, 0.0}, {5, 0.1}, {5, 0.9}, {10, 0.9}};
  EXPECT_DOUBLE_EQ(tf.opacityAt(4.999999), 0.1 * 4.999999 / 5);
  EXPECT_DOUBLE_EQ(tf.opacityAt(5), 0.9);
  EXPECT_DOUBLE_EQ(tf.opacityAt(7), 0.9);
}

TEST(TransferFunction, ExtinctionIsMinusLogOfOneMinusOpacityOverUnitDistance) {
  TransferFunction tf = twoPoint();
  tf.unitDistance = 2.0;
  EXPECT_NEAR(tf.extinctionAt(6), -std::log(0.2) / 2.0, 1e-12);
  tf.opacity = {{0, 1.0}};
  EXPECT_TRUE(std::isinf(tf.extinctionAt(3)));
}

TEST(TransferFunction, TableTexelsSitOnEvenlySpacedValues) {
  TransferFunction tf = twoPoint();
  auto table = tf.table(5, 0, 8);  // x = 0, 2, 4, 6, 8
  ASSERT_EQ(table.size(), 5u);
  EXPECT_FLOAT_EQ(table[2].a, 0.4f);
  EXPECT_FLOAT_EQ(table[3].a, 0.8f);
  EXPECT_FLOAT_EQ(table[4].r, 0.8f);
}

// twoPoint over [0, 10] in 11 texels (x = 0, 1, ..., 10): its colour changes all the way
// from 0 to 10, so only texel 0 holds texel 0's entry and only texel 10 the last's. A TF
// that is black and clear up to 4 and white and opaque from 7 is flat over texels 0..4
// and 7..10.
TEST(TransferFunction, FlatEndsAreWhereTheTableHoldsItsEndEntries) {
  TransferFunction tf = twoPoint();
  TableFlatEnds ends = flatEnds(tf.table(11, 0, 10), 0, 10);
  EXPECT_DOUBLE_EQ(ends.low, -0.5);   // half a texel below x_0
  EXPECT_DOUBLE_EQ(ends.high, 10.5);  // half a texel above x_10
  tf.color = {{4, {0, 0, 0}}, {7, {1, 1, 1}}};
  tf.opacity = {{4, 0.0}, {7, 1.0}};
  ends = flatEnds(tf.table(11, 0, 10), 0, 10);
  EXPECT_DOUBLE_EQ(ends.low, 3.5);
  EXPECT_DOUBLE_EQ(ends.high, 7.5);
  // A filtered lookup at or below `low` mixes only texels equal to texel 0 (x <= 4).
  EXPECT_EQ(tf.table(11, 0, 10)[4], tf.table(11, 0, 10)[0]);
  EXPECT_NE(tf.table(11, 0, 10)[5], tf.table(11, 0, 10)[0]);
}

// The segment table holds the same colours, and each texel's opacity corrected for the
// segment length: 1 - (1 - a)^(l / u), here l / u = 0.5 / 2.
TEST(TransferFunction, SegmentTableCorrectsEachTexelForTheSegmentLength) {
  TransferFunction tf = twoPoint();
  tf.unitDistance = 2.0;
  auto table = tf.segmentTable(5, 0, 8, 0.5);  // x = 0, 2, 4, 6, 8: a = 0, 0, 0.4, 0.8, 0.8
  ASSERT_EQ(table.size(), 5u);
  EXPECT_FLOAT_EQ(table[0].a, 0.0f);
  EXPECT_FLOAT_EQ(table[2].a, float(1 - std::pow(0.6, 0.25)));
  EXPECT_FLOAT_EQ(table[3].a, float(1 - std::pow(0.2, 0.25)));
  EXPECT_FLOAT_EQ(table[4].r, 0.8f);
  EXPECT_FLOAT_EQ(table[4].b, 0.2f);
  tf.opacity = {{0, 1.0}};
  EXPECT_EQ(tf.segmentTable(3, 0, 8, 1e-6)[1].a, 1.0f);  // opaque stays opaque
}

TEST(OpacityCorrection, MatchesTheSlabLaw) {
  EXPECT_NEAR(correctedOpacity(0.3, 1.0, 1.0), 0.3, 1e-15);
  EXPECT_NEAR(correctedOpacity(0.3, 2.0, 1.0), 1 - 0.7 * 0.7, 1e-15);
  EXPECT_NEAR(correctedOpacity(0.3, 0.5, 0.25), 1 - std::pow(0.7, 2.0), 1e-15);
  EXPECT_EQ(correctedOpacity(1.0, 1e-6, 1.0), 1.0);
  EXPECT_EQ(correctedOpacity(0.0, 5.0, 1.0), 0.0);
  // Tiny opacities keep their relative precision: 1 - (1 - a)^(1/2) ~ a / 2.
  EXPECT_NEAR(correctedOpacity(1e-12, 0.5, 1.0) / 0.5e-12, 1.0, 1e-9);
  // Composing two half-steps equals one full step: the image does not depend on the step.
  double half = correctedOpacity(0.6, 0.5, 1.0);
  EXPECT_NEAR(1 - (1 - half) * (1 - half), 0.6, 1e-15);
}

JsonFields fieldsOf(const Json& j) {
  return JsonFields(j, "tf.json", "");
}

TEST(TransferFunction, ParsesTheSceneObject) {
  Json j = Json::parse(R"({"color": [[0, 1, 0, 0], [1, 0, 0, 1]], "opacity": [[0, 0], [1, 0.5]],
                           "unit_distance": 2.5})");
  TransferFunction tf = TransferFunction::fromJson(fieldsOf(j));
  EXPECT_EQ(tf.color.size(), 2u);
  EXPECT_DOUBLE_EQ(tf.unitDistance, 2.5);
  EXPECT_DOUBLE_EQ(tf.opacityAt(0.5), 0.25);
  TransferFunction back = TransferFunction::fromJson(fieldsOf(tf.toJson()));
  EXPECT_DOUBLE_EQ(back.colorAt(0.25).b, tf.colorAt(0.25).b);
}

void expectError(const std::string& json, const std::string& fragment) {
  try {
    TransferFunction::fromJson(fieldsOf(Json::parse(json)));
    FAIL() << "no error for " << json;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(TransferFunction, BadPointsAreErrorsThatNameThePoint) {
  expectError(R"({"color": [[0,0,0,0]], "opacity": [[0, 0], [1, 1.5]]})",
              "tf.json: /opacity/1: opacity 1.500000 is outside [0, 1]");
  expectError(R"({"color": [[5,0,0,0], [1,1,1,1]], "opacity": [[0, 0]]})",
              "/color/1: x = 1.000000 is below the previous point's x");
  expectError(R"({"color": [], "opacity": [[0, 0]]})", "/color: needs at least one point");
  expectError(R"({"color": [[0,0,0]], "opacity": [[0, 0]]})", "/color/0");
  expectError(R"({"color": [[0,0,0,0]], "opacity": [[0, 0]], "gamma": 2})",
              "/gamma: unknown field");
}

TEST(Presets, LoadAndRescaleNormalisedOnes) {
  auto names = presetNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ct-bone"), names.end());
  TransferFunction bone = preset("ct-bone", -1024, 3071);
  EXPECT_EQ(bone.opacityAt(0), 0.0);  // soft tissue is transparent
  EXPECT_GT(bone.opacityAt(1000), 0.5);
  TransferFunction ramp = preset("ramp", 100, 200);
  EXPECT_DOUBLE_EQ(ramp.lowest(), 100);
  EXPECT_DOUBLE_EQ(ramp.highest(), 200);
  EXPECT_EQ(defaultPresetFor(-1024, 3000), "ct-bone");
  EXPECT_EQ(defaultPresetFor(0, 255), "ramp");
  EXPECT_THROW(loadTransferFunction("no-such-preset", 0, 1), Error);
}

}  // namespace
}  // namespace volray
