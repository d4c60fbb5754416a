// workbench/tune/session.cpp: the interaction model of `beams tune` (constraints, undo,
// redo, dirty flag, save, recovery copy).
#include "workbench/tune/session.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/onboard/units.h"
#include "tests/cli_runner.h"

namespace beams::tune {
namespace {

using Eigen::Vector2d;

constexpr double kTolerance = 1e-12;

void ExpectNear(const Vector2d& a, const Vector2d& b, double tol = kTolerance) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
}

// the EUROBOT table (3 m x 2 m) with the supports' band 22..102 mm outside it.
SceneDef Band() { return DefaultScene(); }

TEST(TuneSession, BandKeepsPointsInsideItself) {
  const SceneDef s = Band();
  ExpectNear(NearestAllowed(s, {-0.05, 1.0}), {-0.05, 1.0});
  ExpectNear(NearestAllowed(s, {3.06, 2.06}), {3.06, 2.06});
}

TEST(TuneSession, BandMovesPointsOnTheTableToTheNearestInnerSide) {
  const SceneDef s = Band();
  // 0.5 m from the bottom side, 1.5 m from the left: down to y = -22 mm.
  ExpectNear(NearestAllowed(s, {1.5, 0.5}), {1.5, -0.022});
  // near the corner: 0.1 + 0.022 to the left side, 0.05 + 0.022 to the bottom.
  ExpectNear(NearestAllowed(s, {0.1, 0.05}), {0.1, -0.022});
  // on the right half, nearer the right side: x = 3 + 0.022.
  ExpectNear(NearestAllowed(s, {2.9, 1.0}), {3.022, 1.0});
  // between the table and the band (10 mm out): out to the band's inner edge.
  ExpectNear(NearestAllowed(s, {1.0, 2.01}), {1.0, 2.022});
}

TEST(TuneSession, BandPullsFarPointsToItsOuterEdge) {
  const SceneDef s = Band();
  ExpectNear(NearestAllowed(s, {1.5, -0.5}), {1.5, -0.102});
  ExpectNear(NearestAllowed(s, {-1.0, -1.0}), {-0.102, -0.102});
  ExpectNear(NearestAllowed(s, {4.0, 1.0}), {3.102, 1.0});
}

TEST(TuneSession, PolygonAndCandidates) {
  SceneDef s = Band();
  s.placement.region = PlacementRegion::kPolygon;
  s.placement.polygon_m = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  ExpectNear(NearestAllowed(s, {0.5, 0.5}), {0.5, 0.5});
  ExpectNear(NearestAllowed(s, {2.0, 0.5}), {1.0, 0.5});
  ExpectNear(NearestAllowed(s, {-3.0, 4.0}), {0.0, 1.0});
  s.placement.region = PlacementRegion::kCandidates;
  s.placement.candidates_m = {{0, 0}, {3, 0}, {0, 4}};
  ExpectNear(NearestAllowed(s, {2.0, 0.5}), {3.0, 0.0});
}

TEST(TuneSession, RobotStaysOnTheTable) {
  const SceneDef s = Band();  // robot radius 0.15 m
  ExpectNear(NearestOnTable(s, 0, {0.0, 0.0}), {0.15, 0.15});
  ExpectNear(NearestOnTable(s, 0, {5.0, 1.0}), {2.85, 1.0});
  ExpectNear(NearestOnTable(s, 0, {1.0, 1.0}), {1.0, 1.0});
}

class TuneSessionFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir("tune-session");
    path_ = dir_ + "/tune.json";
    std::filesystem::copy_file(testing::SourcePath("scenes/eurobot.json"), path_);
    testing::CopyShippedCalibration(dir_);
    std::string why;
    ASSERT_TRUE(session_.Load(path_, &why)) << why;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_, path_;
  Session session_;
};

TEST_F(TuneSessionFile, MovesAreKeptInTheRegionAndRounded) {
  const Vector2d q = session_.MoveBeacon(1, {1.23456, 2.0812345});
  ExpectNear(q, {1.2346, 2.0812}, 1e-12);
  ExpectNear(session_.MoveBeacon(0, {1.5, 0.5}), {1.5, -0.022});
  EXPECT_TRUE(session_.dirty());
  EXPECT_EQ(session_.TakeTouched(), static_cast<unsigned>(kTouchedAll));  // the first look sees everything
  session_.TurnRobot(0, DegToRad(45.04));
  EXPECT_EQ(session_.TakeTouched(), static_cast<unsigned>(kTouchedRobots));
  EXPECT_NEAR(RadToDeg(session_.scene().robots[0].pose.heading_rad), 45.0, 1e-9);
  EXPECT_EQ(session_.TakeTouched(), static_cast<unsigned>(kTouchedNone));
}

TEST_F(TuneSessionFile, UndoRedoRestoreExactly) {
  const SceneDef start = session_.scene();
  session_.MoveBeacon(1, {1.5, 2.08});
  session_.SetPower(0, 0.08);
  EXPECT_EQ(session_.undo_label(), "power of B1");
  ASSERT_TRUE(session_.Undo());
  EXPECT_DOUBLE_EQ(session_.scene().beacons[0].power_w, 0.1);
  ExpectNear(session_.scene().beacons[1].pos_m, {1.5, 2.08});
  ASSERT_TRUE(session_.Undo());
  EXPECT_EQ(session_.scene().beacons[1].pos_m, start.beacons[1].pos_m);
  EXPECT_FALSE(session_.dirty());
  EXPECT_FALSE(session_.Undo());
  ASSERT_TRUE(session_.Redo());
  ExpectNear(session_.scene().beacons[1].pos_m, {1.5, 2.08});
  ASSERT_TRUE(session_.Redo());
  EXPECT_DOUBLE_EQ(session_.scene().beacons[0].power_w, 0.08);
  EXPECT_FALSE(session_.Redo());
  // a new edit drops the redo steps.
  session_.Undo();
  session_.SetLens(150e-6);
  EXPECT_FALSE(session_.can_redo());
}

TEST_F(TuneSessionFile, AGroupIsOneStepAndAnEmptyGroupNone) {
  session_.Begin("move B2");
  for (int k = 0; k < 10; ++k) session_.MoveBeacon(1, {0.1 * k, 2.05});
  session_.End();
  session_.Begin("nothing");
  session_.End();
  EXPECT_EQ(session_.undo_label(), "move B2");
  ASSERT_TRUE(session_.Undo());
  EXPECT_FALSE(session_.can_undo());
  EXPECT_FALSE(session_.dirty());
}

TEST_F(TuneSessionFile, ResetIsAnUndoableStep) {
  session_.MoveBeacon(2, {3.05, 0.5});
  session_.SetCode(2, 5);
  session_.Reset();
  EXPECT_FALSE(session_.dirty());
  EXPECT_EQ(session_.scene().beacons[2].code_index, 3);
  ASSERT_TRUE(session_.Undo());
  EXPECT_EQ(session_.scene().beacons[2].code_index, 5);
  EXPECT_EQ(session_.scene().beacons[2].code.bits, FamilyCode(5, 5).bits);
}

TEST_F(TuneSessionFile, ACodeAnotherBeaconEmitsIsRefused) {
  // eurobot: B1 C1, B2 C2, B3 C3.
  EXPECT_EQ(session_.CodeOwner(0, 3), 2);
  EXPECT_EQ(session_.CodeOwner(2, 3), -1);
  EXPECT_EQ(session_.SetCode(0, 3), 1);
  EXPECT_FALSE(session_.dirty());
  EXPECT_EQ(session_.SetCode(0, 4), 4);
}

TEST_F(TuneSessionFile, ValuesAreClamped) {
  EXPECT_DOUBLE_EQ(session_.SetPower(0, 5.0), kMaxPowerW);
  EXPECT_DOUBLE_EQ(session_.SetPower(0, -1.0), kMinPowerW);
  EXPECT_EQ(session_.SetCode(0, 9), 5);
  EXPECT_EQ(session_.SetCode(0, 0), 1);
  EXPECT_EQ(session_.SetCode(0, -3), 1);
  EXPECT_DOUBLE_EQ(session_.SetLens(1.0), kMaxLensM2);
}

TEST_F(TuneSessionFile, SaveWritesALoadableSceneAndClearsDirty) {
  session_.MoveBeacon(1, {1.5, 2.08});
  session_.SetPower(0, 0.08);
  std::string message;
  ASSERT_TRUE(session_.Save(&message)) << message;
  EXPECT_EQ(message, "saved tune.json");
  EXPECT_FALSE(session_.dirty());
  const SceneLoadResult r = LoadScene(path_);
  ASSERT_TRUE(r.ok) << r.message;
  ExpectNear(r.scene.beacons[1].pos_m, {1.5, 2.08});
  EXPECT_DOUBLE_EQ(r.scene.beacons[0].power_w, 0.08);
  // no temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST_F(TuneSessionFile, RecoveryCopyHoldsTheUnsavedScene) {
  session_.MoveBeacon(2, {3.05, 0.25});
  EXPECT_EQ(session_.RecoveryPath(), dir_ + "/tune.recovery.json");
  std::string message;
  ASSERT_TRUE(session_.WriteRecovery(&message)) << message;
  EXPECT_NE(message.find(dir_ + "/tune.recovery.json"), std::string::npos) << message;
  const SceneLoadResult r = LoadScene(session_.RecoveryPath());
  ASSERT_TRUE(r.ok) << r.message;
  ExpectNear(r.scene.beacons[2].pos_m, {3.05, 0.25});
  // the scene file itself is untouched.
  EXPECT_EQ(testing::ReadText(path_), testing::ReadText(testing::SourcePath("scenes/eurobot.json")));
  EXPECT_TRUE(session_.dirty());
}

}  // namespace
}  // namespace beams::tune
