// simulate.h end to end on the default table: sweep -> decoder -> matched observations.
// With jitter, AGC and the AND hypothesis off, every beacon is identified and
// |Phi_b - true| <= phi0 / 2 + 1 tick (section VI-A worst case), and the estimator is
// unbiased (eq. 16). Beacons within 1 deg of each other are rejected, never mis-identified.
#include "engine/onboard_defs.h"
#include "engine/simulate.h"
#include "engine/optics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams {
namespace {

SceneDef QuietScene() {
  SceneDef s = DefaultScene();
  ReceiverDef& r = s.sensor.receiver;
  r.and_hypothesis = r.natural_noise = r.edge_jitter = r.agc = false;
  return s;
}

std::vector<TurnRecord> RunTurns(const SceneDef& scene, const Pose2& pose, int turns) {
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  for (int t = 0; t < turns; ++t) run.Step(pose, &done);
  run.Finish(&done);
  return done;
}

TEST(Simulate, EveryTurnComesOutOnceAndInOrder) {
  const SceneDef s = DefaultScene();
  const std::vector<TurnRecord> done = RunTurns(s, s.robots[0].pose, 37);
  ASSERT_EQ(done.size(), 37u);
  for (int t = 0; t < 37; ++t) {
    EXPECT_EQ(done[static_cast<size_t>(t)].turn, t);
    EXPECT_EQ(done[static_cast<size_t>(t)].observations.size(), 3u);
  }
}

// RunScene against each robot's own run stepped by hand: the same records, turn by turn,
// robots in scene order; a stop after turn k keeps turns 0..k only.
TEST(Simulate, RunSceneInterleavesEveryRobotsOwnRun) {
  SceneDef s = DefaultScene();
  s.robots.push_back(s.robots[0]);
  s.robots[1].name = "R2";
  s.robots[1].pose.pos_m = {2.0, 1.4};
  std::vector<std::vector<TurnRecord>> alone(2);
  for (int r = 0; r < 2; ++r) {
    RobotRun run(s, r);
    for (int t = 0; t < 9; ++t) run.Step(s.robots[static_cast<size_t>(r)].pose, &alone[static_cast<size_t>(r)]);
    run.Finish(&alone[static_cast<size_t>(r)]);
  }
  std::vector<TurnRecord> together;
  EXPECT_EQ(RunScene(s, 9, [&](const TurnRecord& rec) { together.push_back(rec); }), 9);
  ASSERT_EQ(together.size(), 18u);
  for (size_t k = 0; k < together.size(); ++k) {
    const TurnRecord& got = together[k];
    const TurnRecord& want = alone[k % 2][k / 2];
    EXPECT_EQ(got.robot, static_cast<int>(k % 2));
    EXPECT_EQ(got.turn, want.turn);
    ASSERT_EQ(got.observations.size(), want.observations.size());
    for (size_t b = 0; b < got.observations.size(); ++b) {
      EXPECT_EQ(got.observations[b].status, want.observations[b].status);
      EXPECT_EQ(got.observations[b].detection.phi_b_rad, want.observations[b].detection.phi_b_rad);
    }
  }
  SceneRunHooks stop;
  stop.progress = [](int64_t done, int64_t total) { return done < 4 && total == 9; };
  std::vector<int> turns;
  EXPECT_EQ(RunScene(s, 9, [&](const TurnRecord& rec) { turns.push_back(rec.turn); }, stop), 4);
  EXPECT_EQ(turns, (std::vector<int>{0, 0, 1, 1, 2, 2, 3, 3}));
}

TEST(Simulate, EveryBeaconIdentifiedWithinTheWorstCaseBound) {
  const SceneDef s = QuietScene();
  const double phi0 = s.sensor.omega_rad_per_s() * s.sensor.bit_s;
  const double tick = kTwoPi / s.sensor.steps_per_turn;
  const Pose2 poses[] = {{{1.0, 0.7}, DegToRad(30.0)}, {{1.5, 1.0}, 0.0},  {{0.3, 0.3}, DegToRad(-100.0)},
                         {{2.7, 1.8}, DegToRad(200.0)}, {{2.9, 0.1}, kPi}, {{0.5, 1.9}, DegToRad(359.9)}};
  for (const Pose2& pose : poses) {
    for (const TurnRecord& rec : RunTurns(s, pose, 200)) {
      for (const Observation& o : rec.observations) {
        ASSERT_EQ(o.status, ObservationStatus::kOk)
            << "pose (" << pose.pos_m.transpose() << ") turn " << rec.turn << " beacon " << o.beacon << ": "
            << o.detection.reason;
        EXPECT_LE(std::abs(o.error_rad), phi0 / 2 + tick) << "turn " << rec.turn << " beacon " << o.beacon;
      }
    }
  }
}

TEST(Simulate, EstimatorIsUnbiased) {
  // mean error over 1000 turns <= 0.005 deg, per beacon.
  const SceneDef s = QuietScene();
  const std::vector<TurnRecord> done = RunTurns(s, s.robots[0].pose, 1000);
  for (size_t b = 0; b < 3; ++b) {
    double sum = 0.0;
    int n = 0;
    for (const TurnRecord& rec : done) {
      const Observation& o = rec.observations[b];
      if (o.status != ObservationStatus::kOk) continue;
      sum += o.error_rad;
      ++n;
    }
    ASSERT_EQ(n, 1000);
    EXPECT_LE(std::abs(RadToDeg(sum / n)), 0.005) << "beacon " << b;
  }
}

TEST(Simulate, NearlyAlignedBeaconsAreRejectedNeverMisidentified) {
  // B2 moved so that it is 0.3 .. 1 deg from B1 as seen from the robot.
  for (double sep_deg : {0.3, 0.6, 1.0}) {
    SceneDef s = DefaultScene();
    const Pose2 pose = s.robots[0].pose;
    const Eigen::Vector2d d = s.beacons[0].pos_m - pose.pos_m;
    const double a = std::atan2(d.y(), d.x()) + DegToRad(sep_deg);
    s.beacons[1].pos_m = pose.pos_m + 1.1 * d.norm() * Eigen::Vector2d(std::cos(a), std::sin(a));
    int rejected = 0;
    for (const TurnRecord& rec : RunTurns(s, pose, 300)) {
      for (int b : {0, 1}) {
        const Observation& o = rec.observations[static_cast<size_t>(b)];
        EXPECT_NE(o.status, ObservationStatus::kWrong) << sep_deg;
        EXPECT_NE(o.status, ObservationStatus::kOk) << sep_deg << " deg, turn " << rec.turn;
        rejected += o.status == ObservationStatus::kRejected;
      }
      EXPECT_EQ(rec.observations[2].status, ObservationStatus::kOk);
    }
    EXPECT_EQ(rejected, 600) << sep_deg;
  }
}

TEST(Simulate, OutOfRangeBeaconIsMissed) {
  SceneDef s = DefaultScene();
  s.beacons[2].power_w = 1e-4;  // range ~0.2 m
  for (const TurnRecord& rec : RunTurns(s, s.robots[0].pose, 10)) {
    EXPECT_EQ(rec.observations[2].status, ObservationStatus::kMissed);
    EXPECT_FALSE(rec.observations[2].in_range);
  }
}

TEST(Simulate, DefaultReceiverStillIdentifiesEveryBeacon) {
  const SceneDef s = DefaultScene();
  int ok = 0;
  for (const TurnRecord& rec : RunTurns(s, s.robots[0].pose, 500))
    for (const Observation& o : rec.observations) ok += o.status == ObservationStatus::kOk;
  EXPECT_EQ(ok, 1500);
}

TEST(Simulate, EdgesOfTheRunDecodeToTheSameDetections) {
  const SceneDef s = DefaultScene();
  RobotRun run(s, 0);
  std::vector<TurnRecord> done;
  std::vector<Edge> edges;
  for (int t = 0; t < 30; ++t) run.Step(s.robots[0].pose, &done, &edges);
  run.Finish(&done, &edges);
  const std::vector<Detection> again = DecodeAll(MakeDecoderDef(s), edges);
  ASSERT_EQ(again.size(), 90u);
  size_t k = 0;
  for (const TurnRecord& rec : done) {
    std::vector<const Observation*> by_time;
    for (const Observation& o : rec.observations) by_time.push_back(&o);
    std::sort(by_time.begin(), by_time.end(),
              [](const Observation* a, const Observation* b) { return a->detection.tick_r < b->detection.tick_r; });
    for (const Observation* o : by_time) {
      EXPECT_EQ(again[k].tick_r, o->detection.tick_r);
      EXPECT_EQ(again[k].tick_f, o->detection.tick_f);
      EXPECT_EQ(again[k].id, o->detection.id);
      ++k;
    }
  }
}

// one 100 mW beacon, the robot stepped away from it to the range limit (6.96 m with the
// defaults, docs/model.md "A physical range limit"): every bearing the decoder accepts is
// within 1 deg of the truth, beacons are still seen a few cm before the limit, and beyond
// it every turn is a miss.
TEST(SimulateRange, NearTheRangeLimitBearingsAreRightOrMissed) {
  SceneDef s = DefaultScene();
  s.beacons.resize(1);
  s.beacons[0].pos_m = {0.0, 0.0};
  s.beacons[0].power_w = 0.1;
  const double range_m = MaxRange_m(s.sensor, s.beacons[0].power_w);
  constexpr int kTurns = 300;
  constexpr double kMaxErrorDeg = 1.0;
  int accepted_at_6m = 0, accepted_near_limit = 0;
  for (int cm = 600; cm <= 698; ++cm) {
    const double d = 0.01 * cm;
    for (const TurnRecord& rec : RunTurns(s, Pose2{{d, 0.0}, DegToRad(170.0)}, kTurns)) {
      const Observation& o = rec.observations[0];
      ASSERT_NE(o.status, ObservationStatus::kWrong) << d << " m, turn " << rec.turn;
      if (d > range_m) {
        EXPECT_EQ(o.status, ObservationStatus::kMissed) << d << " m, turn " << rec.turn;
      }
      if (o.status != ObservationStatus::kOk) continue;
      ASSERT_LT(RadToDeg(std::abs(o.error_rad)), kMaxErrorDeg) << d << " m, turn " << rec.turn;
      if (cm == 600) ++accepted_at_6m;
      if (d > range_m - 0.1) ++accepted_near_limit;
    }
  }
  EXPECT_GE(accepted_at_6m, kTurns * 99 / 100);
  EXPECT_GT(accepted_near_limit, 0);
}

TEST(SimulateMotion, OccludedBeaconIsReportedMissedAndOccluded) {
  // R2 stands on the line from R1 to B3: B3 is missed every turn, its truth says why.
  SceneDef s = QuietScene();
  const Eigen::Vector2d mid = 0.5 * (s.robots[0].pose.pos_m + s.beacons[2].pos_m);
  RobotDef other;
  other.name = "R2";
  other.pose.pos_m = mid;
  s.robots.push_back(other);
  for (const TurnRecord& rec : RunTurns(s, s.robots[0].pose, 20)) {
    const Observation& o = rec.observations[2];
    EXPECT_EQ(o.status, ObservationStatus::kMissed);
    EXPECT_TRUE(o.in_range);
    EXPECT_TRUE(o.truth.occluded);
    EXPECT_EQ(o.truth.occluder, 1);
    EXPECT_EQ(rec.observations[0].status, ObservationStatus::kOk);
  }
}

TEST(SimulateMotion, TrajectoryTurnsComeOutInOrderWithTheirStartTimes) {
  SceneDef s = QuietScene();
  s.robots[0].trajectory.segments.push_back(SegmentDef{5.0, 0.2, 1.0});
  RobotRun run(s, 0);
  std::vector<TurnRecord> done;
  for (int t = 0; t < 40; ++t) run.Step(&done);
  run.Finish(&done);
  ASSERT_EQ(done.size(), 40u);
  for (size_t t = 0; t < done.size(); ++t) {
    EXPECT_EQ(done[t].turn, static_cast<int>(t));
    EXPECT_NEAR(done[t].start_s, run.sweep().TurnStart_s(static_cast<int>(t)), 1e-12);
    for (const Observation& o : done[t].observations) EXPECT_NE(o.status, ObservationStatus::kWrong);
  }
}

TEST(SimulateMotion, SecondPassAndGhostGoToTheExtraList) {
  // turning counter-clockwise at 6 rad/s, a beacon is met about 10 % more often than the
  // turret turns: the second pass of a turn is an extra observation of the same beacon. A
  // mirror along y = 0 adds each beacon's ghost, decoded as that beacon (status ok).
  SceneDef s = QuietScene();
  s.robots[0].trajectory.segments.push_back(SegmentDef{20.0, 0.0, 6.0});
  s.reflectors.push_back(ReflectorDef{"border", {0.0, 0.0}, {3.0, 0.0}, 0.3});
  RobotRun run(s, 0);
  std::vector<TurnRecord> done;
  for (int t = 0; t < 100; ++t) run.Step(&done);
  run.Finish(&done);
  int second = 0, ghosts = 0, ghosts_ok = 0;
  for (const TurnRecord& rec : done) {
    for (const Observation& o : rec.extra) {
      if (o.truth.kind == WindowKind::kDirect) ++second;
      if (o.truth.kind != WindowKind::kGhost) continue;
      ++ghosts;
      ghosts_ok += o.status == ObservationStatus::kOk;
      EXPECT_NE(o.beacon, 0);  // B1 stands behind the border line: no ghost
    }
    for (size_t i = 1; i < rec.extra.size(); ++i) EXPECT_LE(rec.extra[i - 1].truth.time_s, rec.extra[i].truth.time_s);
  }
  const double omega = s.sensor.omega_rad_per_s();
  EXPECT_NEAR(second, 3 * 100 * 6.0 / omega, 3 * 2.0);
  EXPECT_GT(ghosts, 100);
  EXPECT_GT(ghosts_ok, ghosts / 2);
}

}  // namespace
}  // namespace beams
