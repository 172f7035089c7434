// The regularity score of Sec. 4.1: s_shape against the regular angle, and with a singular corner.
#include "nrg/patch/patch_score.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace nrg {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

double expected(double deviationDegrees, double sigma = std::numbers::pi / 4) {
  const double a = deviationDegrees * kDeg;
  return std::exp(-a * a / (2 * sigma * sigma));
}

TEST(PatchScore, ShapeScoreTakesTheWorstCorner) {
  const std::array<double, 4> square{90 * kDeg, 90 * kDeg, 90 * kDeg, 90 * kDeg};
  EXPECT_DOUBLE_EQ(shapeScore(square), 1.0);
  const std::array<double, 4> kite{80 * kDeg, 100 * kDeg, 75 * kDeg, 105 * kDeg};
  EXPECT_NEAR(shapeScore(kite), expected(15), 1e-12);
  const std::array<double, 3> equilateral{60 * kDeg, 60 * kDeg, 60 * kDeg};
  EXPECT_DOUBLE_EQ(shapeScore(equilateral), 1.0);
}

// A cube corner's quad: 120° at the corner. Against 90° everywhere it deviates by 30°; with the
// singular angle 120° its worst corner is the next one.
TEST(PatchScore, ASingularCornerIsScoredAgainstTheSingularAngle) {
  const double beta = 120 * kDeg;
  const std::array<double, 4> corner{120 * kDeg, 84 * kDeg, 92 * kDeg, 85 * kDeg};
  EXPECT_NEAR(shapeScore(corner), expected(30), 1e-12);
  EXPECT_NEAR(shapeScore(corner, {}, beta), expected(6), 1e-12);
  // Only one corner is freed: two at 120° leave the second one's 30°.
  const std::array<double, 4> two{120 * kDeg, 90 * kDeg, 120 * kDeg, 90 * kDeg};
  EXPECT_NEAR(shapeScore(two, {}, beta), expected(30), 1e-12);
  // A regular quad never scores lower with the singular angle.
  const std::array<double, 4> near{95 * kDeg, 88 * kDeg, 91 * kDeg, 86 * kDeg};
  EXPECT_DOUBLE_EQ(shapeScore(near, {}, beta), shapeScore(near));
  // Through the score input, as the candidate stage calls it.
  const std::array<double, 4> none{};
  PatchScoreInput input{{}, {}, corner, none, 1.0};
  EXPECT_NEAR(regularityScore(input), expected(30), 1e-12);
  input.singularAngle = beta;
  EXPECT_NEAR(regularityScore(input), expected(6), 1e-12);
}

}  // namespace
}  // namespace nrg
