// sweep.h: tick/angle maths (IV-B), bearings from geometry, the edge stream's shape, the
// AND hypothesis (VII-E) and the OR of beacons on one channel (IV-D).
#include "engine/onboard_defs.h"
#include "engine/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/optics.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

SceneDef IdealScene() {
  SceneDef s = DefaultScene();
  s.sensor.receiver = ReceiverDef::Ideal();
  return s;
}

TEST(Turret, TicksAndAngles) {
  const SensorDef s;
  // 625000 / 62400 = 10.016 turn/s, 0.00577 deg per step.
  EXPECT_NEAR(s.omega_rad_per_s() / kTwoPi, 10.016025641025641, 1e-12);
  EXPECT_NEAR(360.0 / s.steps_per_turn, 0.005769, 1e-6);
  EXPECT_NEAR(s.turn_s(), 0.09984, kTolerance);
  EXPECT_NEAR(s.tick_s(), 1.6e-6, kTolerance);
  // phi0 = omega T0 = 0.111 deg (eq. 8).
  EXPECT_NEAR(RadToDeg(s.omega_rad_per_s() * s.bit_s), 0.111, 5e-4);
}

TEST(Geometry, BearingOfAThreeFourFiveTriangle) {
  SceneDef s = DefaultScene();
  s.beacons[0].pos_m = {4.0, 3.0};
  Pose2 pose;
  BeaconView v = ViewBeacon(s, 0, pose);
  EXPECT_NEAR(v.distance_m, 5.0, kTolerance);
  EXPECT_NEAR(v.bearing_rad, std::atan2(3.0, 4.0), kTolerance);
  pose.heading_rad = DegToRad(90.0);
  v = ViewBeacon(s, 0, pose);
  EXPECT_NEAR(v.bearing_rad, kTwoPi + std::atan2(3.0, 4.0) - kPi / 2, kTolerance);
  // a beacon straight behind: pi.
  pose.heading_rad = std::atan2(3.0, 4.0) + kPi;
  EXPECT_NEAR(ViewBeacon(s, 0, pose).bearing_rad, kPi, 1e-12);
}

TEST(Sweep, EdgesAlternateAndIncrease) {
  const SceneDef s = DefaultScene();
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  for (int t = 0; t < 50; ++t) sweep.Turn(s.robots[0].pose, &edges, &truths);
  sweep.Flush(&edges);
  ASSERT_GT(edges.size(), 100u);
  EXPECT_EQ(edges.front().level, 1);
  for (size_t i = 1; i < edges.size(); ++i) {
    EXPECT_NE(edges[i].level, edges[i - 1].level);
    EXPECT_GE(edges[i].tick, edges[i - 1].tick);
  }
  EXPECT_EQ(truths.size(), 150u);
}

TEST(Sweep, IdealReceiverIsTheAndOfEmissionAndWindow) {
  // with every receiver effect off, the edges lie inside the true window and interior
  // bursts and gaps last whole bits (+- one tick of quantisation).
  const SceneDef s = IdealScene();
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  sweep.Turn(s.robots[0].pose, &edges, &truths);
  sweep.Flush(&edges);
  const double bit_ticks = s.sensor.bit_s * s.sensor.timer_hz;
  for (const WindowTruth& t : truths) {
    std::vector<Edge> in;
    for (const Edge& e : edges)
      if (e.tick >= t.tick_r && e.tick <= t.tick_f + 1) in.push_back(e);
    ASSERT_GE(in.size(), 6u);
    for (size_t i = 1; i + 2 < in.size(); ++i) {
      const double d = static_cast<double>(in[i + 1].tick - in[i].tick);
      const double bits = std::round(d / bit_ticks);
      EXPECT_GE(bits, 1.0);
      EXPECT_LE(std::abs(d - bits * bit_ticks), 1.0 + 1e-9) << "duration " << d;
    }
  }
}

TEST(Sweep, AndHypothesisDropsShortBursts) {
  SceneDef s = DefaultScene();
  s.sensor.receiver.natural_noise = s.sensor.receiver.edge_jitter = s.sensor.receiver.agc = false;
  const double min_ticks = s.sensor.receiver.min_burst_fraction * s.sensor.bit_s * s.sensor.timer_hz;
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  for (int t = 0; t < 200; ++t) sweep.Turn(s.robots[0].pose, &edges, &truths);
  sweep.Flush(&edges);
  for (size_t i = 0; i + 1 < edges.size(); i += 2)
    EXPECT_GE(static_cast<double>(edges[i + 1].tick - edges[i].tick), std::floor(min_ticks));
}

TEST(Sweep, GapsUnderTheReceiverMinimumMergeTheBursts) {
  // the family's gaps are one bit (30.8 us) long: with the receiver's minimum gap above a
  // bit every window is one burst (2 edges per beacon per turn); just below a bit, or with
  // merging off, every gap is seen.
  SceneDef s = IdealScene();
  const auto edges_per_turn = [&](bool merge, double min_gap_bits) {
    SceneDef c = s;
    c.sensor.receiver.merge_gaps = merge;
    c.sensor.receiver.min_gap_s = min_gap_bits * c.sensor.bit_s;
    Sweep sweep(c, 0);
    std::vector<Edge> edges;
    std::vector<WindowTruth> truths;
    for (int t = 0; t < 10; ++t) sweep.Turn(c.robots[0].pose, &edges, &truths);
    sweep.Flush(&edges);
    return static_cast<double>(edges.size()) / 10.0;
  };
  const double seen = edges_per_turn(false, 1.2);
  EXPECT_EQ(edges_per_turn(true, 1.2), 2.0 * static_cast<double>(s.beacons.size()));
  EXPECT_EQ(edges_per_turn(true, 0.8), seen);
  EXPECT_GT(seen, 10.0 * static_cast<double>(s.beacons.size()));
}

// the receiver level at `tick` of an edge stream that starts low.
int LevelAt(const std::vector<Edge>& edges, int64_t tick) {
  int level = 0;
  for (const Edge& e : edges) {
    if (e.tick > tick) break;
    level = e.level;
  }
  return level;
}

// the edges of one turn of the ideal receiver with only the beacons in `lit` in range (the
// others far too weak to be seen, so every beacon keeps its index and its random streams).
std::vector<Edge> OneTurn(SceneDef s, const std::vector<int>& lit, std::vector<WindowTruth>* truths) {
  for (size_t k = 0; k < s.beacons.size(); ++k)
    if (std::find(lit.begin(), lit.end(), static_cast<int>(k)) == lit.end()) s.beacons[k].power_w = 1e-12;
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  sweep.Turn(s.robots[0].pose, &edges, truths);
  sweep.Flush(&edges);
  return edges;
}

TEST(Sweep, TwoBeaconsOnOneChannelAreOredTickByTick) {
  // two beacons 1 deg apart from the robot: their windows overlap into one run of edges,
  // high at every tick where either beacon alone is high and low where both are low.
  SceneDef s = IdealScene();
  s.beacons.resize(2);
  s.robots[0].pose = Pose2{{0.0, 0.0}, 0.0};
  s.beacons[0].pos_m = {2.0, 0.0};
  s.beacons[1].pos_m = {2.0 * std::cos(DegToRad(1.0)), 2.0 * std::sin(DegToRad(1.0))};
  std::vector<WindowTruth> truths, truths0, truths1;
  const std::vector<Edge> both = OneTurn(s, {0, 1}, &truths);
  const std::vector<Edge> first = OneTurn(s, {0}, &truths0);
  const std::vector<Edge> second = OneTurn(s, {1}, &truths1);
  ASSERT_EQ(truths.size(), 2u);
  ASSERT_EQ(truths0.size(), 1u);
  ASSERT_EQ(truths1.size(), 1u);
  const int64_t lo = std::min(truths[0].tick_r, truths[1].tick_r), hi = std::max(truths[0].tick_f, truths[1].tick_f);
  // each beacon is high somewhere the other is not: dropping either changes the OR.
  int only_first = 0, only_second = 0, mismatches = 0;
  for (int64_t t = lo - 100; t <= hi + 100; ++t) {
    const int a = LevelAt(first, t), b = LevelAt(second, t);
    only_first += a && !b;
    only_second += b && !a;
    mismatches += LevelAt(both, t) != (a | b);
  }
  EXPECT_GT(only_first, 100);
  EXPECT_GT(only_second, 100);
  EXPECT_EQ(mismatches, 0);
}

TEST(Sweep, SameSeedSameEdges) {
  const SceneDef s = DefaultScene();
  auto run = [&](uint64_t seed) {
    SceneDef c = s;
    c.seed = seed;
    Sweep sweep(c, 0);
    std::vector<Edge> edges;
    std::vector<WindowTruth> truths;
    for (int t = 0; t < 20; ++t) sweep.Turn(c.robots[0].pose, &edges, &truths);
    return edges;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

TEST(Sweep, OutOfRangeBeaconIsNotSeen) {
  SceneDef s = IdealScene();
  s.beacons[0].pos_m = {100.0, 0.0};
  s.robots[0].pose = Pose2{};
  EXPECT_FALSE(ViewBeacon(s, 0, s.robots[0].pose).in_range());
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  sweep.Turn(s.robots[0].pose, &edges, &truths);
  for (const WindowTruth& t : truths) EXPECT_NE(t.beacon, 0);
}

// a scene with one beacon at `beacon` and one robot at the origin heading +x, receiver ideal.
SceneDef OneBeacon(const Eigen::Vector2d& beacon) {
  SceneDef s = IdealScene();
  s.beacons.resize(1);
  s.beacons[0].pos_m = beacon;
  s.robots.resize(1);
  s.robots[0].pose = Pose2{};
  return s;
}

// the instants at which a robot at the origin, heading psi(t) = r t, sees a beacon at world
// angle alpha: the turret's robot-frame angle zr + omega (t - t_k) meets alpha - r t, so
// t_n = (alpha - zr + omega t_0 + 2 pi n) / (omega + r) (closed form; t_0 the first turn).
std::vector<double> ClosedFormCrossings(const SensorDef& s, double alpha, double r, double t0, double t_end) {
  const double omega = s.omega_rad_per_s();
  std::vector<double> out;
  for (int n = -10; n < 100000; ++n) {
    const double t = (alpha - s.zero_reference_rad + omega * t0 + kTwoPi * n) / (omega + r);
    if (t >= t_end) break;
    if (t >= t0) out.push_back(t);
  }
  return out;
}

TEST(SweepMotion, RotatingRobotSeesTheBeaconAtTheClosedFormInstants) {
  // turning at +-3 rad/s in place, a beacon at 2 m along 30 deg: every crossing over 60 turns
  // at the closed-form instant, the bearing there alpha - r t; counter-clockwise there are
  // more crossings than turns (a turn may hold two), clockwise fewer.
  for (double r : {3.0, -3.0, 0.7}) {
    const double alpha = DegToRad(30.0);
    SceneDef s = OneBeacon(2.0 * Eigen::Vector2d(std::cos(alpha), std::sin(alpha)));
    s.robots[0].trajectory.segments.push_back(SegmentDef{100.0, 0.0, r});
    Sweep sweep(s, 0);
    std::vector<Edge> edges;
    std::vector<WindowTruth> truths;
    const int turns = 60;
    for (int k = 0; k < turns; ++k) sweep.Turn(&edges, &truths);
    const std::vector<double> expected =
        ClosedFormCrossings(s.sensor, alpha, r, sweep.TurnStart_s(0), sweep.TurnStart_s(turns));
    ASSERT_EQ(truths.size(), expected.size()) << "r = " << r;
    const double omega = s.sensor.omega_rad_per_s();
    for (size_t i = 0; i < truths.size(); ++i) {
      EXPECT_NEAR(truths[i].time_s, expected[i], 1e-9) << "r = " << r << ", crossing " << i;
      EXPECT_NEAR(truths[i].bearing_rad, WrapTwoPi(alpha - r * expected[i]), 1e-9);
      // the window lasts 2h / (omega + r): the turret sweeps it faster or slower.
      const double seconds = static_cast<double>(truths[i].tick_f - truths[i].tick_r) / s.sensor.timer_hz;
      EXPECT_NEAR(seconds, truths[i].window_rad / (omega + r), 2.0 / s.sensor.timer_hz);
    }
    const double ratio = static_cast<double>(truths.size()) / turns;
    EXPECT_NEAR(ratio, (omega + r) / omega, 1.5 / turns) << "r = " << r;
  }
}

TEST(SweepMotion, StandingTrajectoryGivesTheStaticPoseEdges) {
  // a robot without a trajectory: Turn() and Turn(pose) are the same computation.
  const SceneDef s = DefaultScene();
  Sweep a(s, 0), b(s, 0);
  std::vector<Edge> ea, eb;
  std::vector<WindowTruth> ta, tb;
  for (int k = 0; k < 20; ++k) {
    a.Turn(&ea, &ta);
    b.Turn(s.robots[0].pose, &eb, &tb);
  }
  EXPECT_EQ(ea, eb);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].tick_r, tb[i].tick_r);
}

TEST(SweepMotion, DrivingRobotSeesTheBearingOfItsOwnInstant) {
  // driving along +x at 1 m/s past a beacon at (1, 1): every window's bearing is the one
  // from the pose at its own instant, atan2(1, 1 - t) (heading 0).
  SceneDef s = OneBeacon({1.0, 1.0});
  s.robots[0].trajectory.segments.push_back(SegmentDef{3.0, 1.0, 0.0});
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  for (int k = 0; k < 20; ++k) sweep.Turn(&edges, &truths);
  ASSERT_EQ(truths.size(), 20u);
  for (const WindowTruth& t : truths) {
    EXPECT_NEAR(t.bearing_rad, std::atan2(1.0, 1.0 - t.time_s), 1e-9);
    EXPECT_NEAR(t.distance_m, std::hypot(1.0, 1.0 - t.time_s), 1e-9);
  }
}

TEST(SweepOcclusion, AFootprintOnTheLineOfSightBlocksTheBeacon) {
  // a 3-4-5 line of sight from (0, 0) to the beacon at (4, 3); a robot of radius 0.15 at
  // (2, 1.5 + dy) is 0.8 dy from that line: blocking for dy = 0.1 (0.08 m), not for 0.2
  // (0.16 m).
  for (double dy : {0.1, 0.2}) {
    SceneDef s = OneBeacon({4.0, 3.0});
    RobotDef other;
    other.pose.pos_m = {2.0, 1.5 + dy};
    other.radius_m = 0.15;
    s.robots.push_back(other);
    Sweep sweep(s, 0);
    std::vector<Edge> edges;
    std::vector<WindowTruth> truths;
    sweep.Turn(s.robots[0].pose, &edges, &truths);
    sweep.Flush(&edges);
    ASSERT_EQ(truths.size(), 1u);
    EXPECT_EQ(truths[0].occluded, dy < 0.15) << dy;
    EXPECT_EQ(truths[0].occluder, dy < 0.15 ? 1 : -1);
    EXPECT_EQ(edges.empty(), dy < 0.15) << dy;
  }
}

TEST(SweepGhosts, AShinySegmentShowsTheMirrorImage) {
  // a mirror along y = 0: the beacon at (2, 0.5) seen from (0, 0.5) has its image at
  // (2, -0.5), at bearing atan2(-1, 2) and path length sqrt(5), with 30 % of the power.
  SceneDef s = OneBeacon({2.0, 0.5});
  s.robots[0].pose = Pose2{{0.0, 0.5}, 0.0};
  s.reflectors.push_back(ReflectorDef{"mirror", {-10.0, 0.0}, {10.0, 0.0}, 0.3});
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  sweep.Turn(s.robots[0].pose, &edges, &truths);
  ASSERT_EQ(truths.size(), 2u);
  const WindowTruth& ghost = truths[1];
  EXPECT_EQ(truths[0].kind, WindowKind::kDirect);
  EXPECT_EQ(ghost.kind, WindowKind::kGhost);
  EXPECT_EQ(ghost.beacon, 0);
  EXPECT_EQ(ghost.source, 0);
  EXPECT_NEAR(ghost.bearing_rad, WrapTwoPi(std::atan2(-1.0, 2.0)), kTolerance);
  EXPECT_NEAR(ghost.distance_m, std::sqrt(5.0), kTolerance);
  EXPECT_NEAR(ghost.window_rad, 2.0 * HalfWindow_rad(s.sensor, 0.3 * s.beacons[0].power_w, std::sqrt(5.0)), kTolerance);
  // a mirror between the robot and the beacon shows no ghost; nor does a segment the sight
  // line misses.
  for (const ReflectorDef& m : {ReflectorDef{"between", {1.0, -10.0}, {1.0, 10.0}, 0.3},
                                ReflectorDef{"short", {5.0, 0.0}, {6.0, 0.0}, 0.3}}) {
    SceneDef t = s;
    t.reflectors = {m};
    Sweep other(t, 0);
    std::vector<WindowTruth> seen;
    other.Turn(t.robots[0].pose, &edges, &seen);
    EXPECT_EQ(seen.size(), 1u) << m.name;
  }
}

// the decoded windows of one beacon and an IR source (random bursts 10..200 us at 20 kHz
// while in view) over `turns` turns: accepted near the beacon's bearing, accepted elsewhere
// (the source taken for a beacon), and the source's windows.
struct IrRun {
  int own = 0, elsewhere = 0, interference = 0;
};
IrRun RunWithIrSource(uint64_t seed, int turns, double grid_sigmas) {
  SceneDef s = DefaultScene();
  s.seed = seed;
  s.beacons.resize(1);
  s.ir_sources.push_back(IrSourceDef{"lamp", {3.1, 1.9}, 0.1, 20000.0, 10e-6, 200e-6});
  s.sensor.grid_sigmas = grid_sigmas;
  Sweep sweep(s, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  for (int k = 0; k < turns; ++k) sweep.Turn(s.robots[0].pose, &edges, &truths);
  sweep.Flush(&edges);
  IrRun run;
  for (const WindowTruth& t : truths) run.interference += t.kind == WindowKind::kInterference;
  const double bearing_rad = ViewBeacon(s, 0, s.robots[0].pose).bearing_rad;
  for (const Detection& d : DecodeAll(MakeDecoderDef(s), edges)) {
    if (d.status != DetectionStatus::kAccepted) continue;
    // the beacon's own window is within a degree of its bearing.
    if (std::abs(WrapPi(d.phi_b_rad - bearing_rad)) < DegToRad(1.0)) ++run.own;
    else ++run.elsewhere;
  }
  return run;
}

TEST(SweepInterference, TheBitGridRefusesMostIrWindowsThatFitACode) {
  // 20 seeds x 500 turns: 10000 windows of the source, the beacon's own window accepted
  // every turn with the bit grid (docs/model.md "Bit grid") as without it. The source's
  // decoder windows that fit C1 at one phase are short fragments (3 bursts: the lone 1-bit
  // burst between two truncated 9-bit ones) with two interior edges per polarity, so the
  // grid can only thin them out: over 60 seeds (30000 windows) 46 accepted without it, 11
  // with it at 5 sigma, 8 at 2.5 sigma.
  int windows = 0, own = 0, with_grid = 0, without_grid = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const IrRun run = RunWithIrSource(seed, 500, SensorDef{}.grid_sigmas);
    windows += run.interference;
    own += run.own;
    with_grid += run.elsewhere;
    const IrRun off = RunWithIrSource(seed, 500, 0.0);
    EXPECT_EQ(off.own, 500) << "seed " << seed;
    without_grid += off.elsewhere;
  }
  EXPECT_EQ(windows, 10000);
  EXPECT_EQ(own, 10000);
  EXPECT_GE(without_grid, 4) << "the source's bursts no longer fit C1 now and then: the test lost its point";
  EXPECT_LE(3 * with_grid, without_grid) << with_grid << " with the grid, " << without_grid << " without";
}

}  // namespace
}  // namespace beams
