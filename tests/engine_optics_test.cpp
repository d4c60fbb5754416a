// optics.h: window vs distance (IV-C, Figure 9), range ~ sqrt(S Pe) (V-B), 20 bits at 6 m (V-A).
#include "engine/optics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-9;

TEST(Optics, PowerIsSymmetricAndPeaksOnTheBeacon) {
  const SensorDef s;
  const double peak = ReceivedPower_w(s, 0.1, 2.0, 0.0);
  EXPECT_NEAR(peak, PeakPower_w(s, 0.1, 2.0), 1e-20);
  for (double off : {0.001, 0.01, 0.05}) {
    EXPECT_LT(ReceivedPower_w(s, 0.1, 2.0, off), peak);
    EXPECT_DOUBLE_EQ(ReceivedPower_w(s, 0.1, 2.0, off), ReceivedPower_w(s, 0.1, 2.0, -off));
  }
}

TEST(Optics, ThresholdIsMetAtTheWindowEdges) {
  const SensorDef s;
  for (double d : {0.5, 1.0, 3.0, 6.0}) {
    const double h = HalfWindow_rad(s, 0.1, d);
    ASSERT_GT(h, 0.0);
    EXPECT_NEAR(ReceivedPower_w(s, 0.1, d, h) / s.threshold_w, 1.0, kTolerance) << d;
  }
}

TEST(Optics, WindowShrinksWithDistance) {
  const SensorDef s;
  double last = kPi;
  for (double d = 0.2; d < 7.0; d += 0.2) {
    const double h = HalfWindow_rad(s, 0.1, d);
    EXPECT_LT(h, last);
    last = h;
  }
}

TEST(Optics, AboutTwentyBitsAtSixMetres) {
  const SensorDef s;
  const double bits = BitsInWindow(s, 2.0 * HalfWindow_rad(s, 0.1, 6.0));
  EXPECT_NEAR(bits, 20.0, 1.0);
}

TEST(Optics, NothingBeyondTheWorkingRange) {
  const SensorDef s;
  const double range = MaxRange_m(s, 0.1);
  EXPECT_GT(range, 6.0);
  EXPECT_LT(range, 7.5);
  EXPECT_EQ(HalfWindow_rad(s, 0.1, range * 1.0001), 0.0);
  EXPECT_GT(HalfWindow_rad(s, 0.1, range * 0.999), 0.0);
}

TEST(Optics, RangeGrowsAsSqrtOfLensTimesPower) {
  // V-B: Pe x 4 and S x 9 multiply the working distance by 6.
  SensorDef s;
  const double base = MaxRange_m(s, 0.1);
  s.lens_area_m2 *= 9.0;
  EXPECT_NEAR(MaxRange_m(s, 0.4) / base, 6.0, kTolerance);
  // and the window at 6x the distance is the same.
  SensorDef s0;
  EXPECT_NEAR(HalfWindow_rad(s, 0.4, 6.0 * 3.0), HalfWindow_rad(s0, 0.1, 3.0), kTolerance);
}

TEST(Optics, InversesRoundTrip) {
  const SensorDef s;
  for (double w_deg : {1.0, 2.5, 5.0, 8.0}) {
    const double w = DegToRad(w_deg);
    const double d = DistanceForWindow_m(s, 0.1, w);
    EXPECT_NEAR(2.0 * HalfWindow_rad(s, 0.1, d), w, kTolerance);
    const double p = PowerForWindow_w(s, 1.0, w);
    EXPECT_NEAR(2.0 * HalfWindow_rad(s, p, 1.0), w, kTolerance);
  }
}

TEST(Optics, TouchingDistanceIsClamped) {
  const SensorDef s;
  EXPECT_TRUE(std::isfinite(HalfWindow_rad(s, 0.1, 0.0)));
  EXPECT_LE(HalfWindow_rad(s, 0.1, 0.0), kPi);
}

}  // namespace
}  // namespace beams
