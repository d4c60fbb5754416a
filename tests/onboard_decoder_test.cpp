// decoder.h on hand-built edge streams: one beacon, two overlapping beacons (Figure 11),
// a stray noise burst, timeout grouping, a constant code, wrap-around at the zero switch.
#include "engine/onboard/decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;
constexpr int64_t kBit = 20;  // ticks per bit in these tests

DecoderDef TestDef() {
  DecoderDef d;
  d.bit_ticks = kBit;
  d.timeout_ticks = 4.0 * kBit;
  d.bit_tolerance = 0.4;
  d.min_code_hits = 1;
  d.steps_per_turn = 62400;
  d.codes = CodeFamily(5);
  return d;
}

// the edges of `code` looping from tick `origin`, seen only inside [from, to].
std::vector<Edge> CodeEdges(const Code& code, int64_t origin, int64_t from, int64_t to) {
  std::vector<Edge> edges;
  const int64_t n = static_cast<int64_t>(code.bits.size());
  bool on = false;
  for (int64_t t = from; t < to; ++t) {
    const int64_t bit = ((t - origin) / kBit % n + n) % n;
    const bool now = code.bits[static_cast<size_t>(bit)] != 0;
    if (now != on) edges.push_back(Edge{t, static_cast<uint8_t>(now)});
    on = now;
  }
  if (on) edges.push_back(Edge{to, 0});
  return edges;
}

TEST(Decoder, OneBeaconIsIdentified) {
  // C3 = 111 0 1111111 0 from tick 1000, window [1010, 1650]: 32 bits, partial bursts at both ends.
  const std::vector<Edge> edges = CodeEdges(FamilyCode(3, 5), 1000, 1010, 1650);
  const std::vector<Detection> det = DecodeAll(TestDef(), edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << det[0].reason;
  EXPECT_EQ(det[0].id, 2);
  EXPECT_EQ(det[0].bad_durations, 0);
  EXPECT_GE(det[0].code_hits[2], 3);
  EXPECT_EQ(det[0].tick_r, 1010);
  EXPECT_EQ(det[0].tick_f, 1650);
  // Phi_b is the centre of the window: tick 1330, the centre of that tick is 1330.5.
  EXPECT_NEAR(det[0].phi_b_rad, kTwoPi * 1330.5 / 62400.0, kTolerance);
  EXPECT_NEAR(det[0].phi_w_rad, kTwoPi * 640.0 / 62400.0, kTolerance);
  EXPECT_NEAR(det[0].phi_r_rad, kTwoPi * 1010.5 / 62400.0, kTolerance);
}

TEST(Decoder, DurationsWithinTheBitToleranceAndNoFurther) {
  // every falling edge but the last moved k ticks later: each burst k ticks long, each gap k
  // short. With 20-tick bits and a tolerance of 0.4 bit (8 ticks) k = 7 still decodes as
  // C3, k = 9 fits no whole number of bits.
  for (const int64_t k : {int64_t{7}, int64_t{9}}) {
    std::vector<Edge> edges = CodeEdges(FamilyCode(3, 5), 1000, 1010, 1650);
    for (size_t i = 1; i + 1 < edges.size(); ++i)
      if (edges[i].level == 0) edges[i].tick += k;
    const std::vector<Detection> det = DecodeAll(TestDef(), edges);
    ASSERT_EQ(det.size(), 1u) << k;
    if (k == 7) {
      EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << det[0].reason;
      EXPECT_EQ(det[0].id, 2);
      EXPECT_EQ(det[0].bad_durations, 0);
    } else {
      EXPECT_NE(det[0].status, DetectionStatus::kAccepted);
      EXPECT_GT(det[0].bad_durations, 0);
    }
  }
}

TEST(Decoder, EveryFamilyCodeIsIdentifiedAtEveryPhase) {
  const DecoderDef def = TestDef();
  for (int i = 1; i <= 5; ++i) {
    for (int64_t phase = 0; phase < 12 * kBit; phase += 7) {
      const std::vector<Edge> edges = CodeEdges(FamilyCode(i, 5), phase, 5000, 5000 + 30 * kBit);
      const std::vector<Detection> det = DecodeAll(def, edges);
      ASSERT_EQ(det.size(), 1u);
      EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << "C" << i << " phase " << phase << ": " << det[0].reason;
      EXPECT_EQ(det[0].id, i - 1);
    }
  }
}

TEST(Decoder, OverlappingBeaconsAreCompound) {
  // Figure 11: codes 3 and 5 slightly overlapping in one window, ORed on the channel.
  std::vector<Edge> a = CodeEdges(FamilyCode(3, 5), 0, 2000, 2600);
  std::vector<Edge> b = CodeEdges(FamilyCode(5, 5), 7, 2540, 3200);
  // OR of the two level signals, rebuilt tick by tick.
  auto level = [](const std::vector<Edge>& e, int64_t t) {
    int l = 0;
    for (const Edge& x : e)
      if (x.tick <= t) l = x.level;
    return l;
  };
  std::vector<Edge> both;
  int prev = 0;
  for (int64_t t = 1990; t <= 3210; ++t) {
    const int l = level(a, t) | level(b, t);
    if (l != prev) both.push_back(Edge{t, static_cast<uint8_t>(l)});
    prev = l;
  }
  const std::vector<Detection> det = DecodeAll(TestDef(), both);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kCompound);
  EXPECT_GT(det[0].code_hits[2], 0);
  EXPECT_GT(det[0].code_hits[4], 0);
  EXPECT_EQ(det[0].id, -1);
}

TEST(Decoder, StrayNoiseBurstIsABadDuration) {
  std::vector<Edge> edges = CodeEdges(FamilyCode(2, 5), 0, 0, 24 * kBit);
  // C2 = 11 0 11111111 0: the gap at bits 2..3 (ticks 40..60) gets a 4-tick noise burst.
  std::vector<Edge> noisy;
  for (const Edge& e : edges) {
    noisy.push_back(e);
    if (e.tick == 40 && e.level == 0) {
      noisy.push_back(Edge{48, 1});
      noisy.push_back(Edge{52, 0});
    }
  }
  const std::vector<Detection> det = DecodeAll(TestDef(), noisy);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_GE(det[0].bad_durations, 1);
  EXPECT_EQ(det[0].status, DetectionStatus::kBadDuration);
}

TEST(Decoder, TimeoutSeparatesWindows) {
  // gaps longer than 4 bits split windows; shorter ones do not.
  std::vector<Edge> edges = CodeEdges(FamilyCode(1, 5), 0, 0, 30 * kBit);
  std::vector<Edge> second = CodeEdges(FamilyCode(4, 5), 0, 30 * kBit + 81, 60 * kBit + 81);
  edges.insert(edges.end(), second.begin(), second.end());
  std::vector<Detection> det = DecodeAll(TestDef(), edges);
  ASSERT_EQ(det.size(), 2u);
  EXPECT_EQ(det[0].id, 0);
  EXPECT_EQ(det[1].id, 3);

  const std::vector<Edge> close = {{0, 1}, {100, 0}, {179, 1}, {300, 0}};
  det = DecodeAll(TestDef(), close);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].bursts, 2);
}

TEST(Decoder, BeaconHiddenInALongBurstIsInconsistent) {
  // C1 = 1 0 111111111 0 seen for 20 bits, then a second beacon fills every gap: the last
  // "burst" lasts 30 bits, longer than any run of C1, so the window is not C1 alone.
  std::vector<Edge> edges = CodeEdges(FamilyCode(1, 5), 0, 0, 20 * kBit);
  ASSERT_EQ(edges.back().level, 0);
  if (edges.back().tick == 20 * kBit) edges.pop_back();
  else edges.push_back(Edge{20 * kBit, 1});
  edges.push_back(Edge{50 * kBit, 0});
  const std::vector<Detection> det = DecodeAll(TestDef(), edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kInconsistent) << det[0].reason;
  EXPECT_EQ(det[0].id, -1);
}

TEST(Decoder, TooShortWindowIsUnknown) {
  // two partial bursts and one gap: no complete burst, nothing to identify.
  const std::vector<Edge> edges = {{0, 1}, {30, 0}, {50, 1}, {75, 0}};
  const std::vector<Detection> det = DecodeAll(TestDef(), edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kUnknown);
}

TEST(Decoder, NarrowWindowIsRefused) {
  // C1 = 1 0 111111111 0: its gap, lone burst and gap, with 5 ticks of the bursts on either
  // side: 3.5 bits, one complete pattern.
  const std::vector<Edge> edges = CodeEdges(FamilyCode(1, 5), 0, 11 * kBit - 5, 14 * kBit + 5);
  DecoderDef def = TestDef();
  std::vector<Detection> det = DecodeAll(def, edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << det[0].reason;
  EXPECT_EQ(det[0].id, 0);
  def.min_window_bits = 3.6;
  det = DecodeAll(def, edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kNarrow);
  EXPECT_EQ(det[0].id, -1);
  EXPECT_NE(det[0].reason.find("3.5 bits"), std::string::npos) << det[0].reason;
  def.min_window_bits = 0.0;
  EXPECT_EQ(DecodeAll(def, edges)[0].status, DetectionStatus::kAccepted);
}

TEST(Decoder, MinCodeHitsIsEnforced) {
  DecoderDef def = TestDef();
  def.min_code_hits = 100;
  const std::vector<Detection> det = DecodeAll(def, CodeEdges(FamilyCode(3, 5), 0, 0, 40 * kBit));
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kUnknown);
}

TEST(Decoder, ConstantCodeIsOneBurst) {
  DecoderDef def = TestDef();
  def.codes = {*NamedCode("Ck")};
  const std::vector<Detection> det = DecodeAll(def, {{100, 1}, {700, 0}});
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kAccepted);
  EXPECT_EQ(det[0].id, 0);
  EXPECT_NEAR(det[0].phi_b_rad, kTwoPi * 400.5 / 62400.0, kTolerance);
}

TEST(Decoder, WindowAcrossTheZeroSwitchWraps) {
  // a window from tick 62300 to 62500 is centred on tick 62400 = angle 0 (+ half a tick).
  DecoderDef def = TestDef();
  def.codes = {*NamedCode("Ck")};
  const std::vector<Detection> det = DecodeAll(def, {{62300, 1}, {62500, 0}});
  ASSERT_EQ(det.size(), 1u);
  EXPECT_NEAR(det[0].phi_b_rad, kTwoPi * 0.5 / 62400.0, kTolerance);
  EXPECT_GT(det[0].phi_r_rad, kPi);
  EXPECT_LT(det[0].phi_f_rad, 0.1);
}

TEST(Decoder, ZeroReferenceShiftsAngles) {
  DecoderDef def = TestDef();
  def.codes = {*NamedCode("Ck")};
  def.zero_reference_rad = DegToRad(90.0);
  const std::vector<Detection> det = DecodeAll(def, {{15600 - 100, 1}, {15600 + 99, 0}});
  ASSERT_EQ(det.size(), 1u);
  EXPECT_NEAR(det[0].phi_b_rad, DegToRad(180.0), 1e-9);
}

TEST(Decoder, OutOfOrderAndRepeatedEdgesAreIgnored) {
  Decoder decoder(TestDef());
  std::vector<Detection> out;
  decoder.Push({100, 1}, &out);
  decoder.Push({90, 0}, &out);   // earlier than the last edge
  decoder.Push({110, 1}, &out);  // a second rise in a row
  decoder.Push({200, 0}, &out);
  decoder.Flush(&out);
  EXPECT_EQ(decoder.ignored_edges(), 2);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].tick_r, 100);
  EXPECT_EQ(out[0].tick_f, 200);
}

TEST(Decoder, AdvanceClosesAWindowAfterTheTimeout) {
  Decoder decoder(TestDef());
  std::vector<Detection> out;
  decoder.Push({0, 1}, &out);
  decoder.Push({50, 0}, &out);
  decoder.AdvanceTo(50 + 80, &out);
  EXPECT_TRUE(out.empty());
  decoder.AdvanceTo(50 + 81, &out);
  EXPECT_EQ(out.size(), 1u);
}

// the edges of `code` looping from tick 0 with bits of `bit_ticks` (a beacon whose clock
// runs off the decoder's), seen inside [0, to].
std::vector<Edge> DriftedCodeEdges(const Code& code, double bit_ticks, int64_t to) {
  std::vector<Edge> edges;
  const size_t n = code.bits.size();
  bool on = false;
  for (int64_t t = 0; t < to; ++t) {
    const bool now = code.bits[static_cast<size_t>(std::floor((static_cast<double>(t) + 0.5) / bit_ticks)) % n] != 0;
    if (now != on) edges.push_back(Edge{t, static_cast<uint8_t>(now)});
    on = now;
  }
  if (on) edges.push_back(Edge{to, 0});
  return edges;
}

TEST(Decoder, AnEdgeOffTheBitGridIsRefused) {
  // C3 = 111 0 1111111 0 from tick 1000 seen over [1010, 1650]. The grid tolerances of the
  // default receiver (5 sigma of the difference of two edges plus a tick, 20-tick bits):
  // rising 5 sqrt(2) 0.375 + 1 = 3.65 ticks, falling 5 sqrt(2) 0.1875 + 1 = 2.33 ticks.
  // Moving one interior edge later by k ticks changes the runs on both sides by k, well
  // within the 0.4-bit (8-tick) run tolerance, but takes it off its polarity's grid past
  // the tolerance: the third rising edge (edges[4], tick 1240), the second falling edge
  // (edges[3], tick 1220).
  struct Move {
    size_t edge;
    Edge at;
    int64_t k;
    bool accepted;
  };
  const Move moves[] = {{4, {1240, 1}, 3, true}, {4, {1240, 1}, 4, false}, {4, {1240, 1}, 7, false},
                        {3, {1220, 0}, 2, true}, {3, {1220, 0}, 3, false}};
  for (const Move& m : moves) {
    std::vector<Edge> edges = CodeEdges(FamilyCode(3, 5), 1000, 1010, 1650);
    ASSERT_EQ(edges[m.edge], m.at);
    edges[m.edge].tick += m.k;
    const std::vector<Detection> det = DecodeAll(TestDef(), edges);
    ASSERT_EQ(det.size(), 1u);
    SCOPED_TRACE(std::to_string(m.at.tick) + " + " + std::to_string(m.k) + ": " + det[0].reason);
    EXPECT_EQ(det[0].bad_durations, 0);
    if (m.accepted) {
      EXPECT_EQ(det[0].status, DetectionStatus::kAccepted);
      continue;
    }
    EXPECT_EQ(det[0].status, DetectionStatus::kOffGrid);
    EXPECT_EQ(det[0].id, -1);
    // the moved edge is the one named, (edge - first rise) in bits.
    char at[32];
    std::snprintf(at, sizeof at, "edge %.3g bits", static_cast<double>(edges[m.edge].tick - 1010) / kBit);
    EXPECT_NE(det[0].reason.find(at), std::string::npos);
    EXPECT_NE(det[0].reason.find("fits C3"), std::string::npos);
    // off: the window is accepted as before the grid existed.
    DecoderDef off = TestDef();
    off.grid_sigmas = 0.0;
    EXPECT_EQ(DecodeAll(off, edges)[0].status, DetectionStatus::kAccepted);
  }
  // no jitter: the latch alone, one tick.
  std::vector<Edge> edges = CodeEdges(FamilyCode(3, 5), 1000, 1010, 1650);
  edges[4].tick += 2;
  DecoderDef exact = TestDef();
  exact.rise_jitter_ticks = exact.fall_jitter_ticks = 0.0;
  EXPECT_EQ(DecodeAll(exact, edges)[0].status, DetectionStatus::kOffGrid);
  edges[4].tick -= 1;
  EXPECT_EQ(DecodeAll(exact, edges)[0].status, DetectionStatus::kAccepted);
  EXPECT_STREQ(ToString(DetectionStatus::kOffGrid), "off_grid");
}

TEST(Decoder, LongerBurstsKeepTheirEdgesOnTheGrid) {
  // a receiver that lengthens every burst by 0.35 bit moves every falling edge alike: each
  // polarity is checked against its own first edge, so the window stays accepted.
  std::vector<Edge> edges = CodeEdges(FamilyCode(3, 5), 1000, 1010, 1650);
  for (size_t i = 1; i + 1 < edges.size(); ++i)
    if (edges[i].level == 0) edges[i].tick += 7;
  const std::vector<Detection> det = DecodeAll(TestDef(), edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << det[0].reason;
}

TEST(Decoder, TheGridWidensWithTheClockDrift) {
  // C2 at bits 1 % long (10000 ppm) for 40 bits: the last interior edges sit about 0.38
  // bit late on the decoder's grid, every run within 0.09 bit of its length.
  const std::vector<Edge> edges = DriftedCodeEdges(FamilyCode(2, 5), kBit * 1.01, 40 * kBit);
  DecoderDef def = TestDef();
  def.clock_drift_ppm = 100.0;
  std::vector<Detection> det = DecodeAll(def, edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kOffGrid) << det[0].reason;
  EXPECT_EQ(det[0].bad_durations, 0);
  // the drift allowed: 1 % of the distance on top (0.36 bit at 36 bits).
  def.clock_drift_ppm = 10000.0;
  det = DecodeAll(def, edges);
  ASSERT_EQ(det.size(), 1u);
  EXPECT_EQ(det[0].status, DetectionStatus::kAccepted) << det[0].reason;
  EXPECT_EQ(det[0].id, 1);
}

TEST(Decoder, ValidateRejectsBadDefinitions) {
  DecoderDef def = TestDef();
  std::string why;
  EXPECT_TRUE(def.Validate(&why)) << why;
  def.bit_ticks = 0;
  EXPECT_FALSE(def.Validate(&why));
  def = TestDef();
  def.codes.push_back(FamilyCode(2, 5));
  EXPECT_FALSE(def.Validate(&why));
  def = TestDef();
  def.min_window_bits = -1.0;
  EXPECT_FALSE(def.Validate(&why));
  EXPECT_NE(why.find("min_window_bits"), std::string::npos) << why;
  for (const double sigmas : {-0.1, 1001.0, static_cast<double>(NAN)}) {
    def = TestDef();
    def.grid_sigmas = sigmas;
    EXPECT_FALSE(def.Validate(&why)) << sigmas;
    EXPECT_NE(why.find("grid_sigmas"), std::string::npos) << why;
  }
  def = TestDef();
  def.fall_jitter_ticks = -1.0;
  EXPECT_FALSE(def.Validate(&why));
  EXPECT_NE(why.find("fall_jitter_ticks"), std::string::npos) << why;
  def = TestDef();
  def.grid_sigmas = 0.0;
  EXPECT_TRUE(def.Validate(&why)) << why;
  def.clock_drift_ppm = -1.0;
  EXPECT_FALSE(def.Validate(&why));
  EXPECT_NE(why.find("clock_drift_ppm"), std::string::npos) << why;
}

}  // namespace
}  // namespace beams
