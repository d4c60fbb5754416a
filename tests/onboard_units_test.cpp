// units.h: WrapTwoPi and WrapPi give the bits of the fmod definition, signed zeros included.
#include "engine/onboard/units.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace beams {
namespace {

// the definition: fmod(a, 2 pi) moved into [0, 2 pi).
double ReferenceWrapTwoPi(double a) {
  double w = std::fmod(a, kTwoPi);
  if (w < 0) w += kTwoPi;
  if (w >= kTwoPi) w = 0.0;
  return w;
}

TEST(Units, WrapTwoPiIsTheFmodDefinitionBitForBit) {
  std::vector<double> angles = {0.0, -0.0, kPi, -kPi, std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(), 1e300, -1e300};
  // every multiple of 2 pi up to five turns and its neighbours, where the branches change.
  for (int n = -5; n <= 5; ++n) {
    const double at = n * kTwoPi;
    double below = at, above = at;
    for (int k = 0; k < 4; ++k) {
      angles.push_back(below = std::nextafter(below, -INFINITY));
      angles.push_back(above = std::nextafter(above, INFINITY));
    }
    angles.push_back(at);
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> turns(-6.0 * kTwoPi, 6.0 * kTwoPi);
  for (int i = 0; i < 1000000; ++i) angles.push_back(turns(rng));
  for (double a : angles) {
    ASSERT_EQ(std::bit_cast<uint64_t>(WrapTwoPi(a)), std::bit_cast<uint64_t>(ReferenceWrapTwoPi(a))) << a;
    ASSERT_EQ(std::bit_cast<uint64_t>(WrapPi(a)), std::bit_cast<uint64_t>(ReferenceWrapTwoPi(a + kPi) - kPi)) << a;
  }
  EXPECT_TRUE(std::isnan(WrapTwoPi(NAN)));
  EXPECT_TRUE(std::isnan(WrapTwoPi(INFINITY)));
}

}  // namespace
}  // namespace beams
