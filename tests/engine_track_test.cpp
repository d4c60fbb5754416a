// track.h: the three methods on tiny scenes where the answer is known (a robot standing
// still: every method within millimetres of the truth; turning in place: the raw
// triangulation's error is the rotation's, re-referencing removes it; with a mirror: raw
// keeps one window per beacon, and gives no fix where a ghost fits as well), and the issue's
// acceptance on scenes/match.json: the EKF beats the raw triangulation, the compensated
// triangulation beats it while the robot rotates, and with four beacons or more in view no
// ghost bearing enters a compensated or an EKF pose, nor a raw one unless the robot rotates.
#include "engine/track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "engine/onboard/units.h"

namespace beams {
namespace {

// the default table with a fourth beacon, one robot, odometry without noise.
SceneDef FourBeacons() {
  SceneDef s = DefaultScene();
  BeaconDef b4 = s.beacons[2];
  b4.name = "B4";
  b4.pos_m = {1.5, 2.062};
  b4.code_index = 4;
  b4.code = FamilyCode(4, s.sensor.code_family_size);
  s.beacons.push_back(b4);
  OdometryDef& o = s.robots[0].odometry;
  o.distance_sigma_m_per_sqrt_m = o.yaw_sigma_rad_per_sqrt_rad = o.yaw_sigma_rad_per_sqrt_m = 0.0;
  s.tracking.duration_s = 5.0;
  return s;
}

const MethodSummary& Of(const TrackSummary& s, TrackMethod m) { return s.methods[static_cast<size_t>(m)]; }

TEST(Track, StandingRobotEveryMethodWithinMillimetres) {
  const SceneDef s = FourBeacons();
  const TrackResult r = Track(s);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.turns_per_robot, static_cast<int>(std::floor(5.0 / s.sensor.turn_s())));
  ASSERT_EQ(r.turns.size(), static_cast<size_t>(r.turns_per_robot));
  for (TrackMethod m : {TrackMethod::kRaw, TrackMethod::kCompensated, TrackMethod::kEkf}) {
    EXPECT_EQ(Of(r.all, m).failures, 0) << ToString(m);
    EXPECT_LT(Of(r.all, m).rms_position_m, 0.005) << ToString(m);
    EXPECT_LT(Of(r.all, m).rms_heading_rad, DegToRad(0.4)) << ToString(m);
  }
  // standing still, the re-referenced bearings are the raw ones.
  EXPECT_NEAR(Of(r.all, TrackMethod::kCompensated).rms_position_m, Of(r.all, TrackMethod::kRaw).rms_position_m, 1e-9);
  for (size_t i = 0; i < r.turns.size(); ++i) {
    const TrackTurn& t = r.turns[i];
    EXPECT_EQ(t.beacons_seen, 4);
    EXPECT_EQ(t.truth.pos_m, s.robots[0].pose.pos_m);
    // one estimate per turn, each at its turn's middle instant.
    if (i > 0) {
      EXPECT_NEAR(t.time_s - r.turns[i - 1].time_s, s.sensor.turn_s(), 1e-9);
    }
    EXPECT_GE(t.time_s, 0.5 * s.sensor.turn_s());
  }
}

TEST(Track, ProgressCountsTurnsAndCanStopTheRun) {
  const SceneDef s = FourBeacons();
  int64_t last = 0, total = 0;
  const TrackResult full = Track(s, {}, [&](int64_t done, int64_t t) {
    last = done;
    total = t;
    return true;
  });
  ASSERT_TRUE(full.ok);
  EXPECT_FALSE(full.stopped);
  EXPECT_EQ(total, full.turns_per_robot);
  EXPECT_EQ(last, total);
  // stopped before turn 10: ten turns run, and the summary counts exactly those.
  const TrackResult part = Track(s, {}, [](int64_t done, int64_t) { return done < 10; });
  ASSERT_TRUE(part.ok);
  EXPECT_TRUE(part.stopped);
  EXPECT_EQ(part.all.turns, 10);
  EXPECT_EQ(part.turns.size(), 10u);
}

TEST(Track, TurningInPlaceRawErrsByTheRotationAndCompensationRemovesIt) {
  // 90 deg/s in place: over one turn (0.1 s) the heading changes by 9 deg, so the raw
  // bearings disagree by up to that much; re-referenced with exact odometry they agree.
  SceneDef s = FourBeacons();
  s.robots[0].trajectory.segments.push_back(SegmentDef{5.0, 0.0, DegToRad(90.0)});
  const TrackResult r = Track(s);
  ASSERT_TRUE(r.ok) << r.message;
  const MethodSummary& raw = Of(r.all, TrackMethod::kRaw);
  const MethodSummary& comp = Of(r.all, TrackMethod::kCompensated);
  const MethodSummary& ekf = Of(r.all, TrackMethod::kEkf);
  EXPECT_EQ(raw.rotating_estimates, raw.estimates);
  EXPECT_GT(raw.rms_position_m, 0.02);
  EXPECT_LT(comp.rms_position_m, 0.005);
  EXPECT_LT(ekf.rms_position_m, 0.005);
  EXPECT_LT(comp.rms_position_rotating_m, raw.rms_position_rotating_m / 5.0);
  // the heading at the turn's instant: raw is off by a fraction of the 9 deg, not the others.
  EXPECT_LT(comp.rms_heading_rad, DegToRad(0.4));
  EXPECT_LT(ekf.rms_heading_rad, DegToRad(0.4));
}

// FourBeacons with the bottom border shiny: the ghosts of B2, B3 and B4 carry their codes.
SceneDef FourBeaconsAndAMirror(const Pose2& robot) {
  SceneDef s = FourBeacons();
  s.reflectors.push_back(ReflectorDef{"border", {0.0, 0.0}, {3.0, 0.0}, 0.3});
  s.robots[0].pose = robot;
  return s;
}

TEST(Track, RawKeepsOneWindowPerBeaconAndLeavesTheGhostsOut) {
  // standing still with four beacons and three ghosts: of every assignment of one window per
  // beacon the real one fits by far the best, the window the odometry prior would keep.
  Pose2 p;
  p.pos_m = {1.2, 0.5};
  p.heading_rad = DegToRad(20.0);
  const TrackResult r = Track(FourBeaconsAndAMirror(p));
  ASSERT_TRUE(r.ok) << r.message;
  const MethodSummary& raw = Of(r.all, TrackMethod::kRaw);
  EXPECT_GT(r.all.ghosts_accepted, r.all.turns);
  EXPECT_EQ(raw.failures, 0);
  EXPECT_EQ(raw.ghosts_used, 0);
  EXPECT_LT(raw.rms_position_m, 0.005);
  EXPECT_NEAR(raw.rms_position_m, Of(r.all, TrackMethod::kCompensated).rms_position_m, 1e-9);
}

TEST(Track, RawOnTheCircleOfThreeBeaconsIsAmbiguousNotWrong) {
  // on the circle through B1, B2 and B4 their bearings leave the position along it to B3:
  // B3's ghost fits as well as B3, so raw gives no fix rather than one a metre off.
  Pose2 p;
  p.pos_m = {2.01, 0.76};
  p.heading_rad = DegToRad(330.0);
  const TrackResult r = Track(FourBeaconsAndAMirror(p));
  ASSERT_TRUE(r.ok) << r.message;
  int ambiguous = 0;
  for (const TrackTurn& t : r.turns) {
    const MethodEstimate& raw = t.methods[static_cast<size_t>(TrackMethod::kRaw)];
    ambiguous += raw.status == "ambiguous";
    for (const TrackBearing& b : t.bearings)
      EXPECT_FALSE(b.kind == WindowKind::kGhost && b.used[static_cast<size_t>(TrackMethod::kRaw)]) << "turn " << t.turn;
  }
  EXPECT_GT(ambiguous, 0);
  EXPECT_EQ(Of(r.all, TrackMethod::kRaw).ghosts_used, 0);
}

TEST(Track, SameSceneSameNumbers) {
  SceneDef s = FourBeacons();
  s.robots[0].trajectory.segments.push_back(SegmentDef{5.0, 0.2, 0.5});
  s.robots[0].odometry = OdometryDef{};
  const TrackResult a = Track(s), b = Track(s);
  ASSERT_EQ(a.turns.size(), b.turns.size());
  for (size_t i = 0; i < a.turns.size(); ++i)
    for (int m = 0; m < kTrackMethods; ++m)
      EXPECT_EQ(a.turns[i].methods[static_cast<size_t>(m)].pose.pos_m, b.turns[i].methods[static_cast<size_t>(m)].pose.pos_m);
}

// three robots driving (with odometry noise) around the four beacons, and each other.
SceneDef ThreeRobots() {
  SceneDef s = FourBeacons();
  s.robots[0].odometry = OdometryDef{};
  s.robots[0].trajectory.segments.push_back(SegmentDef{5.0, 0.2, 0.5});
  for (const auto& [name, x_m, yaw] : {std::tuple{"second", 2.2, -0.7}, std::tuple{"third", 1.0, 1.2}}) {
    RobotDef r = s.robots[0];
    r.name = name;
    r.pose.pos_m = {x_m, 1.2};
    r.trajectory.segments = {SegmentDef{5.0, 0.15, yaw}};
    s.robots.push_back(r);
  }
  return s;
}

TEST(Track, RobotsOnThreadsGiveTheNumbersOfOneThread) {
  const SceneDef s = ThreeRobots();
  TrackOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const TrackResult a = Track(s, one), b = Track(s, three);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_EQ(a.turns.size(), 3u * static_cast<size_t>(a.turns_per_robot));
  ASSERT_EQ(b.turns.size(), a.turns.size());
  for (size_t i = 0; i < a.turns.size(); ++i) {
    // robot-major, then turn order, whichever thread ran the robot.
    EXPECT_EQ(b.turns[i].robot, static_cast<int>(i) / a.turns_per_robot);
    EXPECT_EQ(b.turns[i].turn, a.turns[i].turn);
    ASSERT_EQ(b.turns[i].bearings.size(), a.turns[i].bearings.size());
    for (size_t k = 0; k < a.turns[i].bearings.size(); ++k)
      EXPECT_EQ(b.turns[i].bearings[k].bearing_rad, a.turns[i].bearings[k].bearing_rad);
    for (size_t m = 0; m < kTrackMethods; ++m) {
      EXPECT_EQ(b.turns[i].methods[m].pose.pos_m, a.turns[i].methods[m].pose.pos_m);
      EXPECT_EQ(b.turns[i].methods[m].pose.heading_rad, a.turns[i].methods[m].pose.heading_rad);
    }
  }
  ASSERT_EQ(b.robots.size(), 3u);
  for (size_t m = 0; m < kTrackMethods; ++m) {
    EXPECT_EQ(b.all.methods[m].rms_position_m, a.all.methods[m].rms_position_m);
    EXPECT_EQ(b.all.methods[m].estimates, a.all.methods[m].estimates);
    for (size_t r = 0; r < 3; ++r) EXPECT_EQ(b.robots[r].methods[m].rms_heading_rad, a.robots[r].methods[m].rms_heading_rad);
  }
  // a stop on several threads: the robot-turns begun before it are run, no more.
  const TrackResult part = Track(s, three, [](int64_t done, int64_t) { return done < 10; });
  ASSERT_TRUE(part.ok);
  EXPECT_TRUE(part.stopped);
  EXPECT_EQ(part.all.turns, 10);
  EXPECT_EQ(part.turns.size(), 10u);
  int turns = 0;
  for (const TrackSummary& r : part.robots) turns += r.turns;
  EXPECT_EQ(turns, 10);
}

TEST(Track, BadRequestsAreRefusedWithAMessage) {
  SceneDef s = FourBeacons();
  TrackOptions o;
  o.robot = 3;
  EXPECT_FALSE(Track(s, o).ok);
  EXPECT_NE(Track(s, o).message.find("robot"), std::string::npos);
  o = TrackOptions{};
  o.duration_s = -1.0;
  EXPECT_FALSE(Track(s, o).ok);
  s.robots.clear();
  EXPECT_FALSE(Track(s).ok);
}

TEST(Track, AbsurdRunsAreRefusedBeforeAnyWork) {
  SceneDef s = FourBeacons();
  TrackOptions o;
  // 1e5 s of one robot's odometry at 100 Hz: 1e7 readings is the most; 1e5 s + 1 s is over.
  o.duration_s = 1e5 + 1.0;
  o.keep_turns = false;
  TrackResult r = Track(s, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("1e+07 readings; at most 1e+07"), std::string::npos) << r.message;
  EXPECT_TRUE(r.turns.empty());
  // 2e5 kept robot-turns: 1e4 s of one robot is 1e5 turns (kept), 3e4 s is 3e5 (refused) but
  // runs with keep_turns off (summaries only, constant memory).
  o.duration_s = 3e4;
  o.keep_turns = true;
  r = Track(s, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("robot-turns to keep; at most 2e+05"), std::string::npos) << r.message;
}

class MatchScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const SceneLoadResult l = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/match.json");
    ASSERT_TRUE(l.ok) << l.message;
    scene_ = new SceneDef(l.scene);
    result_ = new TrackResult(Track(*scene_));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete scene_;
  }
  static SceneDef* scene_;
  static TrackResult* result_;
};
SceneDef* MatchScene::scene_ = nullptr;
TrackResult* MatchScene::result_ = nullptr;

TEST_F(MatchScene, IsAFullMatchOfFourRobots) {
  ASSERT_TRUE(result_->ok) << result_->message;
  EXPECT_EQ(scene_->robots.size(), 4u);
  EXPECT_EQ(scene_->reflectors.size(), 1u);
  EXPECT_EQ(scene_->ir_sources.size(), 1u);
  EXPECT_NEAR(result_->duration_s, 90.0, 1e-9);
  EXPECT_EQ(result_->turns_per_robot, 901);
  EXPECT_EQ(result_->all.turns, 4 * 901);
  // the nuisances are there: robots hide beacons, the border shows ghosts, the IR source bursts.
  EXPECT_GT(result_->all.occluded, 100);
  EXPECT_GT(result_->all.ghosts_accepted, 1000);
  EXPECT_GT(result_->all.interference_windows, 1000);
}

// the measured effects on scenes/match.json (seed 7): the EKF's rms position error is
// 0.0052 of the raw fix's over the match (2.4 mm against 469 mm) and 0.0024-0.0115 per
// robot; compensation while rotating gives 0.024 of raw in position (13.0 mm against 551 mm)
// and 0.023 in heading. A few sigma above them: the ratio of two rms over N turns has a
// relative spread of about 1/sqrt(N) for each (N = 901 turns per robot, 676 rotating),
// and the per-robot error of the EKF is dominated by few turns; so 2x is allowed.
constexpr double kEkfOverRaw = 2 * 0.0052;
constexpr double kEkfOverRawPerRobot = 2 * 0.0115;
constexpr double kCompensatedOverRawRotating = 2 * 0.024;
constexpr double kCompensatedOverRawHeadingRotating = 2 * 0.023;

TEST_F(MatchScene, EkfIsTwoHundredTimesBetterThanRawTriangulation) {
  const TrackSummary& a = result_->all;
  EXPECT_LT(Of(a, TrackMethod::kEkf).rms_position_m, kEkfOverRaw * Of(a, TrackMethod::kRaw).rms_position_m);
  for (const TrackSummary& r : result_->robots)
    EXPECT_LT(Of(r, TrackMethod::kEkf).rms_position_m, kEkfOverRawPerRobot * Of(r, TrackMethod::kRaw).rms_position_m)
        << r.robot;
  EXPECT_EQ(Of(a, TrackMethod::kEkf).failures, 0);
}

TEST_F(MatchScene, CompensationIsFortyTimesBetterThanRawWhileRotating) {
  const TrackSummary& a = result_->all;
  ASSERT_GT(Of(a, TrackMethod::kRaw).rotating_estimates, 600);
  EXPECT_LT(Of(a, TrackMethod::kCompensated).rms_position_rotating_m,
            kCompensatedOverRawRotating * Of(a, TrackMethod::kRaw).rms_position_rotating_m);
  EXPECT_LT(Of(a, TrackMethod::kCompensated).rms_heading_rotating_rad,
            kCompensatedOverRawHeadingRotating * Of(a, TrackMethod::kRaw).rms_heading_rotating_rad);
}

TEST_F(MatchScene, NoGhostInAPoseWithFourBeaconsInView) {
  // checked turn by turn, bearing by bearing, against the truth of each window. Raw has no
  // motion model: while the robot rotates its real bearings disagree by the turn's rotation
  // and a ghost assignment can fit them better (docs/motion.md: one bearing, yellow1 turn
  // 506 at 95 deg/s), so raw is held to none while not rotating and to that bound otherwise.
  int four_visible = 0, raw_rotating = 0;
  for (const TrackTurn& t : result_->turns) {
    if (t.beacons_seen < 4) continue;
    ++four_visible;
    const bool rotating = std::abs(t.yaw_rate_rad_per_s) >= scene_->tracking.rotating_rad_per_s;
    for (const TrackBearing& b : t.bearings) {
      if (b.kind != WindowKind::kGhost) continue;
      EXPECT_FALSE(b.used[static_cast<size_t>(TrackMethod::kCompensated)]) << "turn " << t.turn << " robot " << t.robot;
      EXPECT_FALSE(b.used[static_cast<size_t>(TrackMethod::kEkf)]) << "turn " << t.turn << " robot " << t.robot;
      const bool raw = b.used[static_cast<size_t>(TrackMethod::kRaw)];
      EXPECT_FALSE(raw && !rotating) << "turn " << t.turn << " robot " << t.robot;
      raw_rotating += raw && rotating;
    }
  }
  EXPECT_GT(four_visible, 1000);
  EXPECT_LE(raw_rotating, 1);
  EXPECT_EQ(Of(result_->all, TrackMethod::kRaw).ghosts_used_four_visible, raw_rotating);
  EXPECT_EQ(Of(result_->all, TrackMethod::kCompensated).ghosts_used_four_visible, 0);
  EXPECT_EQ(Of(result_->all, TrackMethod::kEkf).ghosts_used_four_visible, 0);
}

TEST_F(MatchScene, RawGivesNoFixRatherThanAnAmbiguousOne) {
  // a turn whose two best assignments fit alike gets no raw fix; with four beacons in view
  // that happens near a circle through three of them (or while moving), rarely.
  int ambiguous = 0, four_ambiguous = 0, four_visible = 0;
  for (const TrackTurn& t : result_->turns) {
    const bool a = t.methods[static_cast<size_t>(TrackMethod::kRaw)].status == "ambiguous";
    ambiguous += a;
    if (t.beacons_seen < 4) continue;
    ++four_visible;
    four_ambiguous += a;
  }
  EXPECT_GT(ambiguous, 0);
  EXPECT_LT(four_ambiguous, four_visible / 10);
  EXPECT_LE(Of(result_->all, TrackMethod::kRaw).failures, result_->all.turns / 5);
}

}  // namespace
}  // namespace beams
