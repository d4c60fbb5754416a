// Placement (engine/placement.h): polygon geometry by hand, constraints on hand-made
// placements, the optimiser's guarantees (never worse than its start, every constraint
// met, deterministic), and the strict parsing of the scene's "placement" and
// "positioning" sections (engine/scene.cpp).
#include "engine/placement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/onboard/units.h"

namespace beams {
namespace {

TEST(Placement, ValidateRegion) {
  PlacementDef d;
  std::string why;
  EXPECT_TRUE(ValidateRegion(d, &why));
  d.region = PlacementRegion::kPolygon;
  EXPECT_FALSE(ValidateRegion(d, &why));  // empty
  d.polygon_m = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  EXPECT_FALSE(ValidateRegion(d, &why));
  EXPECT_NE(why.find("simple"), std::string::npos);
  d.region = PlacementRegion::kCandidates;
  EXPECT_FALSE(ValidateRegion(d, &why));
}

TEST(Placement, BandOfTheDefaultScene) {
  const SceneDef s = DefaultScene();
  for (const BeaconDef& b : s.beacons) EXPECT_TRUE(InRegion(s, s.placement, b.pos_m));
  EXPECT_FALSE(InRegion(s, s.placement, {1.0, 1.0}));     // on the table
  EXPECT_FALSE(InRegion(s, s.placement, {-0.5, 1.0}));    // too far out
  EXPECT_TRUE(InRegion(s, s.placement, {1.0, 2.05}));
}

TEST(Placement, EurobotDefaultHasItsCircleOnTheTable) {
  // circle through (-0.062, -0.062), (-0.062, 2.062), (3.062, 1): centre (1.3195, 1),
  // radius 1.7425, which crosses the table near x = 3; three band corners enclose it.
  const SceneDef s = DefaultScene();
  const PlacementScore def = ScorePlacement(s, {s.beacons[0].pos_m, s.beacons[1].pos_m, s.beacons[2].pos_m},
                                            PlacementObjective::kMax, 0.05);
  EXPECT_TRUE(def.feasible) << def.violation;
  EXPECT_TRUE(def.circle_crosses_table);
  EXPECT_DOUBLE_EQ(def.objective_mm, 1e3 * s.positioning.singular_sigma_m);
  const PlacementScore corners = ScorePlacement(s, {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 2.062}},
                                                PlacementObjective::kMax, 0.05);
  EXPECT_TRUE(corners.feasible);
  EXPECT_FALSE(corners.circle_crosses_table);
  EXPECT_LT(corners.objective_mm, def.objective_mm);
}

TEST(Placement, ConstraintsAreChecked) {
  SceneDef s = DefaultScene();
  // two beacons on the bottom side: their windows merge near the border beyond them.
  const PlacementScore collide = ScorePlacement(s, {{2.6, -0.062}, {2.8, -0.062}, {1.5, 2.062}},
                                                PlacementObjective::kP95, 0.05);
  EXPECT_FALSE(collide.feasible);
  EXPECT_LT(collide.min_separation_margin_rad, 0.0);
  // a weak beacon: not in range everywhere.
  s.beacons[2].power_w = 0.01;
  const PlacementScore weak = ScorePlacement(s, {s.beacons[0].pos_m, s.beacons[1].pos_m, s.beacons[2].pos_m},
                                             PlacementObjective::kP95, 0.05);
  EXPECT_FALSE(weak.feasible);
  EXPECT_LT(weak.min_visible, 3);
}

SceneDef CandidateScene() {
  SceneDef s = DefaultScene();
  s.placement.region = PlacementRegion::kCandidates;
  s.placement.candidates_m = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 1.0},  {3.062, 2.062},
                              {3.062, -0.062},  {1.5, 2.062},    {1.5, -0.062}, {-0.062, 1.0}};
  return s;
}

TEST(Placement, OptimiserNeverWorseAndFeasible) {
  const SceneDef s = CandidateScene();
  PlacementOptions o;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  for (PlacementObjective obj : {PlacementObjective::kMax, PlacementObjective::kP95, PlacementObjective::kMean}) {
    o.objective = obj;
    const PlacementResult r = OptimizePlacement(s, o);
    ASSERT_EQ(r.status, PlacementStatus::kOk) << r.message;
    EXPECT_TRUE(r.best.feasible);
    EXPECT_LE(r.best.objective_mm, r.start.objective_mm);
    EXPECT_GE(r.best.min_visible, 3);
    EXPECT_GE(r.best.min_separation_margin_rad, 0.0);
    ASSERT_EQ(r.best_m.size(), 3u);
    for (const Eigen::Vector2d& p : r.best_m) EXPECT_TRUE(InRegion(s, s.placement, p));
    // the optimum's own score, recomputed.
    EXPECT_DOUBLE_EQ(ScorePlacement(s, r.best_m, obj, 0.05).objective_mm, r.best.objective_mm);
  }
}

TEST(Placement, ProgressCountsStartsAndCanStopTheSearch) {
  SceneDef s = DefaultScene();
  PlacementOptions o;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  int64_t last_done = -1, last_total = -1;
  const PlacementResult full = OptimizePlacement(s, o, [&](int64_t done, int64_t total) {
    EXPECT_GE(done, last_done);
    last_done = done;
    last_total = total;
    return true;
  });
  ASSERT_EQ(full.status, PlacementStatus::kOk) << full.message;
  EXPECT_FALSE(full.stopped);
  // the scene's own placement plus o.starts spreads, all searched.
  EXPECT_EQ(last_total, o.starts + 1);
  EXPECT_EQ(last_done, last_total);
  // stopped during the second start: fewer maps, the best so far, never worse than the start.
  const PlacementResult part = OptimizePlacement(s, o, [](int64_t done, int64_t) { return done < 1; });
  ASSERT_EQ(part.status, PlacementStatus::kOk) << part.message;
  EXPECT_TRUE(part.stopped);
  EXPECT_LT(part.evaluations, full.evaluations);
  EXPECT_LE(part.best.objective_mm, part.start.objective_mm);
  EXPECT_GE(part.best.objective_mm, full.best.objective_mm);
}

TEST(Placement, CollisionMarginKeepsPairsApart) {
  // on the EUROBOT band the p95 optimum hugs the collision limit (docs/positioning.md: 0.003
  // deg of margin); with a 1 deg margin asked for, every pair keeps at least 1 deg anywhere.
  SceneDef s = DefaultScene();
  PlacementOptions o;
  o.objective = PlacementObjective::kP95;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  const PlacementResult free = OptimizePlacement(s, o);
  ASSERT_EQ(free.status, PlacementStatus::kOk) << free.message;
  o.collision_margin_rad = DegToRad(1.0);
  const PlacementResult kept = OptimizePlacement(s, o);
  ASSERT_EQ(kept.status, PlacementStatus::kOk) << kept.message;
  EXPECT_TRUE(kept.best.feasible) << kept.best.violation;
  EXPECT_GE(kept.best.min_separation_margin_rad, DegToRad(1.0));
  EXPECT_LE(kept.best.objective_mm, kept.start.objective_mm);
  // a placement under the margin is reported as such.
  const PlacementScore tight = ScorePlacement(s, free.best_m, o.objective, 0.05, DegToRad(30.0));
  EXPECT_FALSE(tight.feasible);
  EXPECT_NE(tight.violation.find("collision margin"), std::string::npos) << tight.violation;
}

TEST(Placement, OptimiserIsDeterministicAndAddsBeacons) {
  const SceneDef s = CandidateScene();
  PlacementOptions o;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  o.beacons = 4;
  const PlacementResult a = OptimizePlacement(s, o), b = OptimizePlacement(s, o);
  ASSERT_EQ(a.status, PlacementStatus::kOk) << a.message;
  EXPECT_EQ(a.best_m, b.best_m);
  EXPECT_EQ(a.best.objective_mm, b.best.objective_mm);
  EXPECT_EQ(a.best_m.size(), 4u);
  const SceneDef placed = WithBeacons(s, a.best_m);
  ASSERT_EQ(placed.beacons.size(), 4u);
  EXPECT_EQ(placed.beacons[3].code_index, 4);
}

TEST(Placement, OptimiserRejectsBadRegionsAndOptions) {
  SceneDef s = DefaultScene();
  s.placement.region = PlacementRegion::kPolygon;
  s.placement.polygon_m = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  EXPECT_EQ(OptimizePlacement(s, PlacementOptions{}).status, PlacementStatus::kInvalidRegion);
  PlacementOptions o;
  o.beacons = 2;
  EXPECT_EQ(OptimizePlacement(DefaultScene(), o).status, PlacementStatus::kInvalidOptions);
  o.beacons = 7;  // the family has 5 codes
  EXPECT_EQ(OptimizePlacement(DefaultScene(), o).status, PlacementStatus::kInvalidOptions);
}

// scene.cpp's "placement" and "positioning" sections.
std::string WithSection(const std::string& section) {
  return R"({"beacons": [{"x_m": -0.062, "y_m": -0.062}, {"x_m": -0.062, "y_m": 2.062}, {"x_m": 3.062, "y_m": 1}], )" +
         section + "}";
}

TEST(Placement, SceneSectionsParseStrictly) {
  const SceneLoadResult ok = ParseScene(
      WithSection(R"("positioning": {"bearing_sigma_deg": 0.05, "grid_mm": 20}, )"
                  R"("placement": {"region": "polygon", "polygon": [{"x_m": 3.1, "y_m": 0}, {"x_m": 3.3, "y_m": 0},)"
                  R"( {"x_m": 3.3, "y_m": 2}], "objective": "max", "beacons": 4})"),
      "t.json");
  ASSERT_TRUE(ok.ok) << ok.message;
  EXPECT_NEAR(ok.scene.positioning.bearing_sigma_rad, DegToRad(0.05), 1e-15);
  EXPECT_NEAR(ok.scene.positioning.grid_m, 0.02, 1e-15);
  EXPECT_EQ(ok.scene.placement.region, PlacementRegion::kPolygon);
  EXPECT_EQ(ok.scene.placement.polygon_m.size(), 3u);
  EXPECT_EQ(ok.scene.placement.objective, PlacementObjective::kMax);
  // a round trip keeps them.
  const SceneLoadResult again = ParseScene(SceneToJson(ok.scene), "t2.json");
  ASSERT_TRUE(again.ok) << again.message;
  EXPECT_EQ(again.scene.placement.polygon_m, ok.scene.placement.polygon_m);
  EXPECT_EQ(again.scene.placement.beacons, 4);

  const auto message = [](const std::string& section) { return ParseScene(WithSection(section), "bad.json").message; };
  EXPECT_NE(message(R"("placement": {"regoin": "band"})").find("placement.regoin"), std::string::npos);
  EXPECT_NE(message(R"("placement": {"region": "bnad"})").find("did you mean \"band\""), std::string::npos);
  EXPECT_NE(message(R"("placement": {"region": "polygon", "polygon": [{"x_m": 0, "y_m": 0}, {"x_m": 2, "y_m": 2},)"
                    R"( {"x_m": 2, "y_m": 0}, {"x_m": 0, "y_m": 2}]})")
                .find("placement.polygon: expected a simple polygon"),
            std::string::npos);
  EXPECT_NE(message(R"("placement": {"region": "polygon"})").find("placement.polygon"), std::string::npos);
  EXPECT_NE(message(R"("placement": {"objective": "worst"})").find("placement.objective"), std::string::npos);
  EXPECT_NE(message(R"("positioning": {"grid_mm": -1})").find("positioning.grid_mm"), std::string::npos);
}

}  // namespace
}  // namespace beams
