// The code designer against brute force: every binary string up to a length (loops counted
// by hand), the firmware decoder run on every phase of a window (bits needed), and every pair
// of codes (the Pareto front); and the paper's family for N = 5.
#include "engine/code_design.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/onboard/decoder.h"
#include "engine/statistics.h"

namespace beams {
namespace {

constexpr double kOmega = 6.283185307179586 * 625000.0 / 62400.0;

CodeRules Rules(int length) {
  CodeRules r;
  r.max_length_bits = length;
  return r;
}

// the rules by brute force on a bit string (cyclic): bursts 1-16 bits, single zeros, a zero.
bool MeetsRulesByHand(const std::vector<uint8_t>& bits) {
  const size_t n = bits.size();
  if (std::count(bits.begin(), bits.end(), 0) == 0) return false;
  for (size_t i = 0; i < n; ++i) {
    if (bits[i] == 0 && bits[(i + 1) % n] == 0) return false;
  }
  for (size_t i = 0; i < n; ++i) {
    if (bits[i] != 0 || bits[(i + 1) % n] != 1) continue;
    int run = 0;
    for (size_t k = 1; k <= n && bits[(i + k) % n] == 1; ++k) ++run;
    if (run > 16) return false;
  }
  return true;
}

TEST(CodeDesign, EnumeratesEveryLoopOnceBruteForce) {
  for (int length : {4, 7, 10}) {
    // every string of 2..length bits meeting the rules, grouped by loop.
    std::vector<Code> loops;
    for (int n = 2; n <= length; ++n) {
      for (uint32_t mask = 0; mask < (1u << n); ++mask) {
        Code c;
        for (int b = 0; b < n; ++b) c.bits.push_back(static_cast<uint8_t>((mask >> b) & 1u));
        if (!MeetsRulesByHand(c.bits)) continue;
        if (static_cast<int>(PrimitiveCode(c).bits.size()) != n) continue;  // counted at its own length
        bool seen = false;
        for (const Code& l : loops) seen = seen || SameInLoop(l, c);
        if (!seen) loops.push_back(c);
      }
    }
    const std::vector<CandidateCode> got = EnumerateCodes(Rules(length), kOmega);
    ASSERT_EQ(got.size(), loops.size()) << length;
    for (size_t i = 0; i < got.size(); ++i) {
      for (size_t j = i + 1; j < got.size(); ++j) EXPECT_FALSE(SameInLoop(got[i].code, got[j].code));
      EXPECT_TRUE(MeetsRulesByHand(got[i].code.bits));
      // sorted by bound.
      if (i > 0) {
        EXPECT_LE(got[i - 1].bound_rad2, got[i].bound_rad2 * (1 + 1e-9));
      }
    }
  }
}

// edges of a window [x, x + w] (in bits) of a code with phase 0, 20 ticks a bit.
std::vector<Edge> WindowEdges(const Code& code, double x, double w) {
  const double kTicks = 20.0;
  std::vector<Edge> edges;
  const int64_t n = static_cast<int64_t>(code.bits.size());
  bool open = false;
  for (int64_t i = static_cast<int64_t>(std::floor(x));; ++i) {
    const double start = static_cast<double>(i);
    const bool in = start < x + w;
    const bool on = in && code.bits[static_cast<size_t>(((i % n) + n) % n)] != 0;
    if (on && !open) edges.push_back(Edge{static_cast<int64_t>(std::lround(std::max(start, x) * kTicks)) + 1000, 1});
    if (!on && open) edges.push_back(Edge{static_cast<int64_t>(std::lround(std::min(start, x + w) * kTicks)) + 1000, 0});
    open = on;
    if (!in) break;
  }
  return edges;
}

// the smallest whole window (bits) for which the decoder accepts every phase of every code.
int DecoderBitsBruteForce(const std::vector<Code>& family) {
  DecoderDef def;
  def.bit_ticks = 20.0;
  def.timeout_ticks = 80.0;
  def.codes = family;
  for (int w = 3; w < 60; ++w) {
    bool all = true;
    for (size_t c = 0; c < family.size() && all; ++c) {
      const double period = static_cast<double>(family[c].bits.size());
      for (double x = 0.05; x < period && all; x += 0.1) {
        const std::vector<Detection> d = DecodeAll(def, WindowEdges(family[c], x, w + 0.02));
        all = d.size() == 1 && d[0].status == DetectionStatus::kAccepted && d[0].id == static_cast<int>(c);
      }
    }
    if (all) return w;
  }
  return -1;
}

std::vector<CandidateCode> Describe(const std::vector<std::string>& texts) {
  std::vector<CandidateCode> out;
  for (const std::string& t : texts) {
    std::string why;
    CandidateCode c;
    EXPECT_TRUE(DescribeCode(*ParseCode(t, &why), Rules(40), kOmega, &c, &why)) << t << ": " << why;
    out.push_back(c);
  }
  return out;
}

TEST(CodeDesign, BitsNeededMatchTheDecoderOnEveryPhase) {
  for (const std::vector<std::string>& family :
       {std::vector<std::string>{"1110"}, {"110", "11110"}, {"10111110", "11011110", "1110"},
        {"101111111110", "110111111110", "111011111110", "111101111110", "111110"}, {"1011011110", "1101110"}}) {
    const std::vector<CandidateCode> cands = Describe(family);
    std::vector<Code> codes;
    for (const CandidateCode& c : cands) codes.push_back(c.code);
    EXPECT_EQ(FamilyIdentifyBits(cands), DecoderBitsBruteForce(codes)) << family.front();
  }
}

TEST(CodeDesign, BitsNeededMatchTheDecoderForEveryPairOfShortCodes) {
  const std::vector<CandidateCode> all = EnumerateCodes(Rules(6), kOmega);
  ASSERT_GT(all.size(), 5u);
  for (size_t i = 0; i < all.size(); ++i)
    for (size_t j = i + 1; j < all.size(); ++j)
      EXPECT_EQ(FamilyIdentifyBits({all[i], all[j]}), DecoderBitsBruteForce({all[i].code, all[j].code}))
          << BitString(all[i].code) << " " << BitString(all[j].code);
}

TEST(CodeDesign, SameLoopIsNeverIdentified) {
  const std::vector<CandidateCode> cands = Describe({"110110", "110"});
  EXPECT_EQ(FamilyIdentifyBits(cands), -1);
}

TEST(CodeDesign, PaperFamilyOfFiveIsTheUniqueOptimum) {
  const DesignResult r = DesignFamilies(5, Rules(12), kOmega);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.paper_considered);
  EXPECT_EQ(r.paper.bits, 13);  // 1 + 5 + (1 + 5 + 1) bits for C5, the same for every C_i
  EXPECT_NEAR(r.paper.max_bound_rad2, ComputeCodeTheory(*NamedCode("C5"), 30.8e-6, kOmega).var_b_max_rad2, 1e-15);
  EXPECT_TRUE(r.paper_optimal);
  EXPECT_EQ(r.paper_rivals, 0);
  // the front's families: bounds up, bits strictly down.
  for (size_t i = 1; i < r.front.size(); ++i) {
    EXPECT_GT(r.front[i].max_bound_rad2, r.front[i - 1].max_bound_rad2);
    EXPECT_LT(r.front[i].bits, r.front[i - 1].bits);
  }
}

TEST(CodeDesign, ProgressCountsPairsAndCanStopTheSearch) {
  int64_t last = -1, total = 0;
  const DesignResult full = DesignFamilies(5, Rules(12), kOmega, [&](int64_t done, int64_t t) {
    EXPECT_GE(done, last);
    last = done;
    total = t;
    return true;
  });
  ASSERT_TRUE(full.ok);
  EXPECT_FALSE(full.stopped);
  // the pairs among all candidates.
  EXPECT_EQ(total, full.candidates * (full.candidates - 1) / 2);
  // stopped at once: nothing searched, nothing compared.
  const DesignResult none = DesignFamilies(5, Rules(12), kOmega, [](int64_t, int64_t) { return false; });
  ASSERT_TRUE(none.ok);
  EXPECT_TRUE(none.stopped);
  EXPECT_TRUE(none.front.empty());
  EXPECT_FALSE(none.paper_considered);
}

TEST(CodeDesign, ParetoFrontMatchesBruteForceOverPairs) {
  const CodeRules rules = Rules(9);
  const std::vector<CandidateCode> all = EnumerateCodes(rules, kOmega);
  // every pair: (worst bound, bits); the non-dominated set by hand.
  std::vector<std::pair<double, int>> points;
  for (size_t i = 0; i < all.size(); ++i)
    for (size_t j = i + 1; j < all.size(); ++j) {
      const int bits = FamilyIdentifyBits({all[i], all[j]});
      if (bits > 0) points.emplace_back(std::max(all[i].bound_rad2, all[j].bound_rad2), bits);
    }
  std::vector<std::pair<double, int>> front;
  for (const auto& p : points) {
    bool dominated = false;
    for (const auto& q : points)
      dominated = dominated || (q.first <= p.first * (1 + 1e-12) && q.second <= p.second &&
                                (q.first < p.first * (1 - 1e-12) || q.second < p.second));
    if (!dominated && std::find(front.begin(), front.end(), p) == front.end()) front.push_back(p);
  }
  std::sort(front.begin(), front.end());
  const DesignResult r = DesignFamilies(2, rules, kOmega);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.front.size(), front.size());
  for (size_t i = 0; i < front.size(); ++i) {
    EXPECT_NEAR(r.front[i].max_bound_rad2, front[i].first, 1e-15);
    EXPECT_EQ(r.front[i].bits, front[i].second);
  }
}

TEST(CodeDesign, RulesAreChecked) {
  std::string why;
  CandidateCode c;
  EXPECT_FALSE(DescribeCode(*ParseCode("1100", &why), Rules(12), kOmega, &c, &why));
  EXPECT_NE(why.find("consecutive zeros"), std::string::npos) << why;
  EXPECT_FALSE(DescribeCode(*ParseCode(std::string(17, '1') + "0", &why), Rules(40), kOmega, &c, &why));
  EXPECT_NE(why.find("burst"), std::string::npos) << why;
  EXPECT_FALSE(DescribeCode(*ParseCode("1", &why), Rules(12), kOmega, &c, &why));
  CodeRules bad = Rules(1);
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_FALSE(DesignFamilies(0, Rules(12), kOmega).ok);
}

}  // namespace
}  // namespace beams
