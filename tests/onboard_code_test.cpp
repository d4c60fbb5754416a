// code.h: the family C_i (eq. 6), loop distinctness (IV-D, 2) and p0, T0, phi0 (VI-B).
#include "engine/onboard/code.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

TEST(Code, FamilyMatchesEquationSix) {
  // C_3 for Nc = 5 is 1110 1111111 0.
  EXPECT_EQ(BitString(FamilyCode(3, 5)), "111011111110");
  EXPECT_EQ(BitString(FamilyCode(5, 5)), "111110111110");
  EXPECT_EQ(BitString(FamilyCode(1, 9)), "10111111111111111110");
}

TEST(Code, FamiliesFiveToNineAreLoopDistinct) {
  for (int nc = 5; nc <= 9; ++nc) {
    const std::vector<Code> family = CodeFamily(nc);
    ASSERT_EQ(family.size(), static_cast<size_t>(nc));
    std::string why, note;
    EXPECT_TRUE(CheckFamilyDistinct(family, &why, &note)) << "Nc=" << nc << ": " << why;
    // only C_Nc = (1^Nc 0)^2 equals one of its own rotations: its period is Nc + 1 bits.
    for (int i = 1; i <= nc; ++i) EXPECT_EQ(HasSelfRotation(family[i - 1]), i == nc) << "Nc=" << nc << " i=" << i;
    EXPECT_EQ(PrimitiveCode(family.back()).bits.size(), static_cast<size_t>(nc + 1));
    EXPECT_NE(note.find("C" + std::to_string(nc)), std::string::npos);
    for (const Code& c : family) {
      const CodeStats s = ComputeCodeStats(c);
      // 2 zeros and 2 Nc ones in every code: p0 = 1 / (Nc + 1), one-bit OFF runs.
      EXPECT_EQ(s.n0, 2);
      EXPECT_EQ(s.n1, 2 * nc);
      EXPECT_NEAR(s.p0, 1.0 / (nc + 1), kTolerance);
      EXPECT_EQ(s.off_run_bits, 1);
      EXPECT_TRUE(s.equal_off_runs);
    }
    // the longest burst is 2 Nc - 1 bits (C_1).
    EXPECT_EQ(ComputeCodeStats(family.front()).longest_on_bits, 2 * nc - 1);
  }
}

TEST(Code, LongestBurstAgainstTheReceiverLimit) {
  // 500 us TSOP7000 limit with 30.8 us bits: Nc = 8 fits (15 bits, 462 us), Nc = 9 gives 17 bits (523.6 us).
  const double bit_us = 30.8;
  EXPECT_LE(ComputeCodeStats(FamilyCode(1, 8)).longest_on_bits * bit_us, 500.0);
  EXPECT_GT(ComputeCodeStats(FamilyCode(1, 9)).longest_on_bits * bit_us, 500.0);
}

TEST(Code, RotationsAreDetected) {
  std::string why;
  auto a = ParseCode("0101", &why);
  ASSERT_TRUE(a);
  EXPECT_TRUE(HasSelfRotation(*a));
  auto b = ParseCode("1010", &why);
  EXPECT_TRUE(IsRotation(*a, *b));
  EXPECT_TRUE(SameInLoop(*a, *b));
  EXPECT_FALSE(CheckFamilyDistinct({*a, *b}, &why));
  // a shorter code that emits the same loop is caught too.
  auto half = ParseCode("111110", &why);
  EXPECT_TRUE(SameInLoop(*half, FamilyCode(5, 5)));
  EXPECT_FALSE(IsRotation(*half, FamilyCode(5, 5)));
  auto c = ParseCode("111101111110", &why);  // C4 rotated
  EXPECT_TRUE(IsRotation(*c, FamilyCode(4, 5)));
  EXPECT_FALSE(CheckFamilyDistinct({FamilyCode(4, 5), *c}, &why));
  EXPECT_NE(why.find("same loop"), std::string::npos);
}

TEST(Code, SameInLoopIsRotationOfPrimitivesForEveryShortCode) {
  // brute force over every pair of bit strings of 1 to 6 bits: two strings emit the same
  // loop exactly when one repeated to the common length is a rotation of the other.
  std::vector<Code> codes;
  for (size_t n = 1; n <= 6; ++n) {
    for (unsigned v = 0; v < (1u << n); ++v) {
      Code c;
      for (size_t i = 0; i < n; ++i) c.bits.push_back(static_cast<uint8_t>((v >> i) & 1u));
      codes.push_back(c);
    }
  }
  auto repeated = [](const Code& c, size_t n) {
    Code r;
    for (size_t i = 0; i < n; ++i) r.bits.push_back(c.bits[i % c.bits.size()]);
    return r;
  };
  for (const Code& a : codes) {
    for (const Code& b : codes) {
      const size_t n = a.bits.size() * b.bits.size();
      const bool expected = IsRotation(repeated(a, n), repeated(b, n));
      ASSERT_EQ(SameInLoop(a, b), expected) << BitString(a) << " " << BitString(b);
      ASSERT_EQ(SameInLoop(a.bits, b.bits), expected) << BitString(a) << " " << BitString(b);
    }
  }
  // long codes, around the 64 bits of a word: every rotation is found, one bit changed is not.
  for (size_t n : {63, 64, 65, 100}) {
    Code c;
    for (size_t i = 0; i < n; ++i) c.bits.push_back(static_cast<uint8_t>((i * i + i / 3) % 5 < 2));
    for (size_t k = 0; k < n; k += 7) {
      Code r = c;
      std::rotate(r.bits.begin(), r.bits.begin() + static_cast<std::ptrdiff_t>(k), r.bits.end());
      EXPECT_TRUE(IsRotation(c, r)) << n << " " << k;
      EXPECT_TRUE(SameInLoop(r, c)) << n << " " << k;
      r.bits[k / 2] ^= 1u;
      EXPECT_FALSE(IsRotation(c, r)) << n << " " << k;
      EXPECT_FALSE(SameInLoop(r, c)) << n << " " << k;
    }
  }
}

TEST(Code, ParseRejectsBadText) {
  std::string why;
  EXPECT_FALSE(ParseCode("1102", &why));
  EXPECT_FALSE(ParseCode("000", &why));
  EXPECT_FALSE(ParseCode("", &why));
  EXPECT_NE(why.find("at least one 1"), std::string::npos);
}

TEST(Code, TestCodesOfSectionSevenA) {
  // p0 = 0, 1/6, 2/7, 3/8 and phi0 = 0, 0.111, 0.222, 0.333 deg (section VII-A).
  const double omega = kTwoPi * 625000.0 / 62400.0;
  const double bit_s = 30.8e-6;
  const struct {
    const char* name;
    double p0;
    double phi0_deg;
  } expected[] = {{"Ck", 0.0, 0.0}, {"C5", 1.0 / 6, 0.111}, {"C5b", 2.0 / 7, 0.222}, {"C5c", 3.0 / 8, 0.333}};
  for (const auto& e : expected) {
    auto code = NamedCode(e.name);
    ASSERT_TRUE(code) << e.name;
    const CodeStats s = ComputeCodeStats(*code);
    EXPECT_NEAR(s.p0, e.p0, kTolerance) << e.name;
    EXPECT_NEAR(RadToDeg(OffAngle_rad(s, bit_s, omega)), e.phi0_deg, 5e-4) << e.name;
  }
}

TEST(Code, UnequalOffRunsAreFlagged) {
  std::string why;
  auto c = ParseCode("1110100", &why);
  ASSERT_TRUE(c);
  EXPECT_FALSE(ComputeCodeStats(*c).equal_off_runs);
}

TEST(Code, CyclicRunsStartAfterAnOffRun) {
  const std::vector<beams::Run> runs = CyclicRuns(FamilyCode(2, 5));
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0], (beams::Run{true, 2}));
  EXPECT_EQ(runs[1], (beams::Run{false, 1}));
  EXPECT_EQ(runs[2], (beams::Run{true, 8}));
  EXPECT_EQ(runs[3], (beams::Run{false, 1}));
  std::string why;
  EXPECT_EQ(CyclicRuns(*ParseCode("1", &why)).size(), 1u);
}

}  // namespace
}  // namespace beams
