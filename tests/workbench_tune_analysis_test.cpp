// workbench/tune/analysis.h: the HUD of `beams tune` against what is computed without it
// (the summary of `beams map` on the same scene, beacons in range and merging windows by
// hand geometry, cell counts of the grid), the coarse map and the fewer turns of a drag,
// and the incremental updates: what is simulated and mapped again for each kind of edit.
#include "workbench/tune/analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/onboard/units.h"
#include "engine/sweep.h"
#include "tests/cli_runner.h"
#include "workbench/tune/session.h"

namespace beams::tune {
namespace {

using beams::testing::CliResult;
using beams::testing::RunBeams;
using beams::testing::SourcePath;

// the EUROBOT scene on a 20 mm grid (150 x 100 cells), so that a map takes a moment.
SceneDef Eurobot() {
  SceneLoadResult r = LoadScene(SourcePath("scenes/eurobot.json"));
  EXPECT_TRUE(r.ok) << r.message;
  r.scene.positioning.grid_m = 1e-3 * 20.0;  // as `beams map --grid-mm 20` sets it
  return r.scene;
}

TEST(FrameCache, TheHudSummarisesTheMapOfBeamsMap) {
  const SceneDef scene = Eurobot();
  FrameCache cache;
  cache.Update(scene, kTouchedAll, false);
  const Hud& hud = cache.hud();
  ASSERT_TRUE(hud.has_map);
  EXPECT_FALSE(hud.coarse);
  EXPECT_DOUBLE_EQ(hud.cell_mm, 20.0);
  EXPECT_EQ(hud.summary.cells, 150 * 100);
  // `beams map` on the same file and grid, run as the built program.
  const CliResult map = RunBeams({"map", SourcePath("scenes/eurobot.json"), "--grid-mm", "20", "--format", "json"});
  ASSERT_EQ(map.exit_code, 0) << map.err;
  const nlohmann::json s = nlohmann::json::parse(map.out)["summary"];
  EXPECT_EQ(hud.summary.cells, s["cells"].get<int>());
  EXPECT_EQ(hud.summary.valid_cells, s["valid_cells"].get<int>());
  // JSON keeps full precision (the shortest text that reads back as the same double).
  EXPECT_EQ(hud.summary.max_mm, s["max_mm"].get<double>());
  EXPECT_EQ(hud.summary.p95_mm, s["p95_mm"].get<double>());
  EXPECT_EQ(hud.summary.mean_mm, s["mean_mm"].get<double>());
  EXPECT_EQ(hud.no_fix_cells, s["too_few_cells"].get<int>() + s["singular_cells"].get<int>());
}

TEST(FrameCache, ADragShowsTheCoarseMapAndFewerTurnsUntilItEnds) {
  const SceneDef scene = Eurobot();
  AnalysisOptions options;
  options.coarse_cell_m = 0.04;
  options.drag_turns = 3;
  FrameCache cache(options);
  cache.Update(scene, kTouchedAll, false);
  ASSERT_EQ(cache.frame().robots.size(), 1u);
  EXPECT_EQ(cache.frame().robots[0].turns.size(), 20u) << "the scene's render.turns";
  const double fine_max_mm = cache.hud().summary.max_mm;

  cache.Update(scene, kTouchedBeacons, true);
  EXPECT_TRUE(cache.last_simulated());
  EXPECT_TRUE(cache.last_mapped());
  EXPECT_TRUE(cache.hud().coarse);
  EXPECT_DOUBLE_EQ(cache.hud().cell_mm, 40.0);
  EXPECT_EQ(cache.hud().summary.cells, 75 * 50);
  EXPECT_EQ(cache.frame().robots[0].turns.size(), 3u);
  // the coarse map is the engine's map on 40 mm cells.
  PrecisionMapOptions coarse = PrecisionMapOptionsFrom(scene);
  coarse.cell_m = 0.04;
  EXPECT_EQ(cache.hud().summary.max_mm, ComputePrecisionMap(scene, coarse).summary.max_mm);

  // the drag ends without another edit: the fine map and every turn come back.
  cache.Update(scene, kTouchedNone, false);
  EXPECT_TRUE(cache.last_simulated());
  EXPECT_TRUE(cache.last_mapped());
  EXPECT_FALSE(cache.hud().coarse);
  EXPECT_DOUBLE_EQ(cache.hud().cell_mm, 20.0);
  EXPECT_EQ(cache.hud().summary.max_mm, fine_max_mm);
  EXPECT_EQ(cache.frame().robots[0].turns.size(), 20u);
}

TEST(FrameCache, OnlyWhatAnEditTouchesIsComputedAgain) {
  SceneDef scene = Eurobot();
  FrameCache cache;
  cache.Update(scene, kTouchedAll, false);
  EXPECT_TRUE(cache.last_simulated());
  EXPECT_TRUE(cache.last_mapped());
  cache.Update(scene, kTouchedNone, false);
  EXPECT_FALSE(cache.last_simulated());
  EXPECT_FALSE(cache.last_mapped());
  // a robot moved: its turns again, the map (of the table, not of the robot) kept.
  scene.robots[0].pose.pos_m = {2.0, 0.5};
  cache.Update(scene, kTouchedRobots, false);
  EXPECT_TRUE(cache.last_simulated());
  EXPECT_FALSE(cache.last_mapped());
  EXPECT_EQ(cache.frame().scene.robots[0].pose.pos_m, Eigen::Vector2d(2.0, 0.5));
  for (const TurnRecord& rec : cache.frame().robots[0].turns)
    for (const Observation& o : rec.observations) {
      if (!o.in_range) continue;
      EXPECT_NEAR(o.truth.distance_m, (scene.beacons[static_cast<size_t>(o.beacon)].pos_m - Eigen::Vector2d(2.0, 0.5)).norm(),
                  1e-9);
    }
  // a beacon or the optics: both.
  for (const unsigned touched : {unsigned{kTouchedBeacons}, unsigned{kTouchedOptics}}) {
    cache.Update(scene, touched, false);
    EXPECT_TRUE(cache.last_simulated()) << touched;
    EXPECT_TRUE(cache.last_mapped()) << touched;
  }
}

TEST(FrameCache, TheRobotLineCountsBeaconsInRangeAndNamesMergingPairs) {
  SceneDef scene = Eurobot();
  const Eigen::Vector2d robot_m = scene.robots[0].pose.pos_m;
  // B4 0.1 deg from B1 as the robot sees it, a little farther: their windows (several
  // degrees wide) merge. B5 20 m away, far beyond the range of a 100 mW LED (6.9 m).
  const Eigen::Vector2d to_b1 = scene.beacons[0].pos_m - robot_m;
  const double a = std::atan2(to_b1.y(), to_b1.x()) + DegToRad(0.1);
  BeaconDef b4 = scene.beacons[0];
  b4.name = "B4";
  b4.code = FamilyCode(4, 5);
  b4.pos_m = robot_m + (to_b1.norm() + 0.3) * Eigen::Vector2d(std::cos(a), std::sin(a));
  BeaconDef b5 = scene.beacons[0];
  b5.name = "B5";
  b5.code = FamilyCode(5, 5);
  b5.pos_m = robot_m + Eigen::Vector2d(20.0, 0.0);
  scene.beacons.push_back(b4);
  scene.beacons.push_back(b5);
  FrameCache cache;
  cache.Update(scene, kTouchedAll, false);
  const Hud& hud = cache.hud();
  ASSERT_EQ(hud.robots.size(), 1u);
  EXPECT_EQ(hud.robots[0].beacons, 5);
  EXPECT_EQ(hud.robots[0].visible, 4);
  ASSERT_EQ(hud.robots[0].collisions.size(), 1u);
  EXPECT_EQ(hud.robots[0].collisions[0], std::make_pair(0, 3));
  EXPECT_EQ(hud.RobotLine(cache.frame().scene, 0), scene.robots[0].name + " sees 4/5 beacons, collision B1/B4");
  // the shipped scene: every beacon, no collision.
  cache.Update(Eurobot(), kTouchedAll, false);
  EXPECT_EQ(cache.hud().RobotLine(cache.frame().scene, 0), scene.robots[0].name + " sees 3/3 beacons, no collision");
}

TEST(HudLine, NumbersWithTwoDecimalsAndADashForNone) {
  Hud hud;
  EXPECT_EQ(hud.ErrorLine(), "no precision map");
  hud.has_map = true;
  hud.summary.max_mm = 12.3;
  hud.summary.p95_mm = 5.126;
  hud.summary.mean_mm = NAN;
  EXPECT_EQ(hud.ErrorLine(), "worst 12.30 mm   95 % 5.13 mm   mean - mm");
}

}  // namespace
}  // namespace beams::tune
