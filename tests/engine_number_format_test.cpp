// engine/number_format.h: the one place numbers become text.
#include "engine/number_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace beams {
namespace {

TEST(NumberFormat, FixedHasExactlyItsDecimalsAndNoNegativeZero) {
  EXPECT_EQ(FormatFixed(182.0, 1), "182.0");
  EXPECT_EQ(FormatFixed(182.06, 1), "182.1");
  EXPECT_EQ(FormatFixed(-1.34e-7, 4), "0.0000");
  EXPECT_EQ(FormatFixed(-0.0, 2), "0.00");
  EXPECT_EQ(FormatFixed(-0.004, 2), "0.00");
  EXPECT_EQ(FormatFixed(-0.005001, 2), "-0.01");
  EXPECT_EQ(FormatFixed(739.2, 1), "739.2");
  EXPECT_EQ(FormatFixed(12.0, 0), "12");
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::quiet_NaN(), 2), "nan");
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::infinity(), 2), "inf");
}

TEST(NumberFormat, SignificantDropsTrailingZeros) {
  EXPECT_EQ(FormatSignificant(739.2), "739.2");
  EXPECT_EQ(FormatSignificant(0.000342611, 3), "0.000343");
  EXPECT_EQ(FormatSignificant(1.5e7), "1.5e+07");
  EXPECT_EQ(FormatSignificant(-0.0), "0");
  EXPECT_EQ(FormatSignificant(22.0), "22");
}

TEST(NumberFormat, JsonReadsBackExactly) {
  for (double v : {0.1, 1.0 / 3.0, 113.1 - 1e-14, 6.02214076e23, -2.5e-300, 359.99999999999994, 3.0}) {
    const std::string text = FormatJson(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(FormatJson(0.1), "0.1");
  EXPECT_EQ(FormatJson(3.0), "3");
  EXPECT_EQ(FormatJson(-0.0), "0");
  EXPECT_EQ(FormatJson(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(FormatJson(-std::numeric_limits<double>::infinity()), "null");
}

TEST(NumberFormat, RoundSignificantRemovesConversionNoise) {
  EXPECT_EQ(RoundSignificant(113.09999999999998), 113.1);
  EXPECT_EQ(FormatJson(RoundSignificant(0.1 + 0.2)), "0.3");
  EXPECT_EQ(RoundSignificant(123456.0, 3), 123000.0);
}

TEST(NumberFormat, PrintfWithAUnit) {
  EXPECT_EQ(FormatPrintf("%+.3f deg", 0.25), "+0.250 deg");
  EXPECT_EQ(FormatPrintf("%g mW", 40.0), "40 mW");
}

}  // namespace
}  // namespace beams
