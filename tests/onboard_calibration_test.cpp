#include "engine/onboard/calibration.h"

#include <gtest/gtest.h>

#include <vector>

namespace beams {
namespace {

constexpr double kExact = 1e-15;

// knots (1, 0), (2, 1), (4, 2): secants d0 = 1, d1 = 0.5 over h0 = 1, h1 = 2. By hand
// (Fritsch-Carlson): inside m1 = (w1 + w2) / (w1 / d0 + w2 / d1) with w1 = 2 h1 + h0 = 5,
// w2 = h1 + 2 h0 = 4: 9 / 13; ends m0 = ((2 h0 + h1) d0 - h0 d1) / (h0 + h1) = 7 / 6 and
// m2 = ((2 h1 + h0) d1 - h1 d0) / (h0 + h1) = 1 / 6.
CodeCalibration ThreeKnots() {
  CodeCalibration t;
  t.code = "C1";
  t.bits = {1, 0, 1, 1, 0, 0};
  t.window_min_rad = 0.5;
  t.window_max_rad = 5.0;
  t.knots = {{1.0, 0.0, 0.01, 0.1, 10}, {2.0, 1.0, 0.02, 0.2, 10}, {4.0, 2.0, 0.04, 0.4, 10}};
  return t;
}
constexpr double kM0 = 7.0 / 6.0, kM1 = 9.0 / 13.0, kM2 = 1.0 / 6.0;

TEST(Calibration, PiecewiseCubicByHand) {
  const CodeCalibration t = ThreeKnots();
  std::string why;
  ASSERT_TRUE(t.Validate(&why)) << why;
  // at the knots: their values.
  for (const CalibrationKnot& k : t.knots) {
    const BiasCorrectionResult r = Evaluate(t, k.window_rad);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.bias_rad, k.bias_rad, kExact);
    EXPECT_NEAR(r.sigma_rad, k.sigma_rad, kExact);
  }
  // halfway in each interval, the Hermite basis at s = 1/2: 1/2, h/8, 1/2, -h/8.
  const BiasCorrectionResult a = Evaluate(t, 1.5);
  EXPECT_NEAR(a.bias_rad, 0.5 + 0.125 * kM0 - 0.125 * kM1, kExact);
  EXPECT_NEAR(a.slope, 1.5 - 0.25 * kM0 - 0.25 * kM1, kExact);
  EXPECT_NEAR(a.bias_sigma_rad, 0.015, kExact);
  EXPECT_NEAR(a.sigma_rad, 0.15, kExact);
  const BiasCorrectionResult b = Evaluate(t, 3.0);
  EXPECT_NEAR(b.bias_rad, 1.5 + 0.25 * kM1 - 0.25 * kM2, kExact);
  EXPECT_NEAR(b.slope, 0.75 - 0.25 * kM1 - 0.25 * kM2, kExact);
  // between an end knot and the edge of the seen windows: the knot's value, its uncertainty
  // grown by the end slope times the distance.
  const BiasCorrectionResult lo = Evaluate(t, 0.5), hi = Evaluate(t, 5.0);
  EXPECT_NEAR(lo.bias_rad, 0.0, kExact);
  EXPECT_NEAR(lo.bias_sigma_rad, 0.01 + 0.5 * kM0, kExact);
  EXPECT_EQ(lo.slope, 0.0);
  EXPECT_NEAR(hi.bias_rad, 2.0, kExact);
  EXPECT_NEAR(hi.bias_sigma_rad, 0.04 + 1.0 * kM2, kExact);
  // outside them: refused.
  EXPECT_EQ(Evaluate(t, 0.49).status, CorrectionStatus::kOutOfRange);
  EXPECT_EQ(Evaluate(t, 5.01).status, CorrectionStatus::kOutOfRange);
  // monotone between the knots, as the knots are.
  double last = -1.0;
  for (double w = 1.0; w <= 4.0; w += 1e-3) {
    const double v = Evaluate(t, w).bias_rad;
    EXPECT_GE(v, last) << "at " << w;
    last = v;
  }
}

// two knots: the secant's line; one knot: flat.
TEST(Calibration, FewKnots) {
  CodeCalibration t = ThreeKnots();
  t.knots.pop_back();
  EXPECT_NEAR(Evaluate(t, 1.25).bias_rad, 0.25, kExact);
  EXPECT_NEAR(Evaluate(t, 1.25).slope, 1.0, kExact);
  t.knots.pop_back();
  EXPECT_NEAR(Evaluate(t, 0.7).bias_rad, 0.0, kExact);
  EXPECT_NEAR(Evaluate(t, 3.0).bias_sigma_rad, 0.01, kExact);
}

// a table is found by its code's bits, any rotation of them, or them repeated.
TEST(Calibration, FindsTheCodeInAnyRotation) {
  Calibration c;
  c.codes.push_back(ThreeKnots());
  CodeCalibration other = ThreeKnots();
  other.code = "C2";
  other.bits = {1, 1, 1, 0};
  c.codes.push_back(other);
  std::string why;
  ASSERT_TRUE(c.Validate(&why)) << why;
  EXPECT_EQ(c.Find(Code{"C1", {1, 0, 1, 1, 0, 0}}), &c.codes[0]);
  EXPECT_EQ(c.Find(Code{"rotated", {1, 1, 0, 0, 1, 0}}), &c.codes[0]);
  EXPECT_EQ(c.Find(Code{"twice", {0, 1, 1, 1, 0, 1, 1, 1}}), &c.codes[1]);
  EXPECT_EQ(c.Find(Code{"C3", {1, 0, 0, 0}}), nullptr);
  EXPECT_EQ(Correct(c, Code{"C3", {1, 0, 0, 0}}, 2.0).status, CorrectionStatus::kUnknownCode);
  EXPECT_NEAR(Correct(c, Code{"rotated", {0, 1, 1, 0, 0, 1}}, 1.5).bias_rad, 0.5 + 0.125 * kM0 - 0.125 * kM1, kExact);
  // two tables of one loop are refused.
  other.bits = {0, 1, 1, 0, 0, 1};
  c.codes[1] = other;
  EXPECT_FALSE(c.Validate(&why));
  EXPECT_NE(why.find("one table per code"), std::string::npos) << why;
}

}  // namespace
}  // namespace beams
