// Placement (engine/placement.h): polygon geometry by hand, constraints on hand-made
// placements, the optimiser's guarantees (never worse than its start, every constraint
// met, deterministic), and the strict parsing of the scene's "placement" and
// "positioning" sections (engine/scene.cpp).
#include "engine/placement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/optics.h"
#include "engine/sweep.h"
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

// brute force over every n-subset of the candidates, scored on `grid_m` with the default
// collision margin (the optimiser's default too): the lowest feasible objective and its
// placement.
struct BruteForce {
  double objective_mm = INFINITY;
  std::vector<std::vector<Eigen::Vector2d>> best_m;  // every placement that reaches it
  int feasible = 0;
};
BruteForce BruteForceCandidates(const SceneDef& s, int n, PlacementObjective objective, double grid_m) {
  BruteForce b;
  const std::vector<Eigen::Vector2d>& c = s.placement.candidates_m;
  std::vector<bool> pick(c.size(), false);
  std::fill(pick.begin(), pick.begin() + n, true);
  std::vector<std::pair<double, std::vector<Eigen::Vector2d>>> scored;
  do {
    std::vector<Eigen::Vector2d> x;
    for (size_t i = 0; i < c.size(); ++i)
      if (pick[i]) x.push_back(c[i]);
    const PlacementScore score = ScorePlacement(WithBeacons(s, x), x, objective, grid_m);
    if (!score.feasible) continue;
    ++b.feasible;
    b.objective_mm = std::min(b.objective_mm, score.objective_mm);
    scored.emplace_back(score.objective_mm, x);
  } while (std::prev_permutation(pick.begin(), pick.end()));
  // mirror-image placements tie up to rounding.
  for (const auto& [mm, x] : scored)
    if (mm <= b.objective_mm + 1e-9) b.best_m.push_back(x);
  return b;
}

// the same placement, in any order.
bool SamePlacement(std::vector<Eigen::Vector2d> a, std::vector<Eigen::Vector2d> b) {
  const auto less = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  return a == b;
}

// one of the placements, in any order.
bool OneOf(const std::vector<Eigen::Vector2d>& a, const std::vector<std::vector<Eigen::Vector2d>>& list) {
  for (const auto& b : list)
    if (SamePlacement(a, b)) return true;
  return false;
}

TEST(Placement, OptimiserFindsTheBruteForceOptimumOfEightCandidates) {
  const SceneDef s = CandidateScene();
  PlacementOptions o;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  for (PlacementObjective obj : {PlacementObjective::kMax, PlacementObjective::kP95, PlacementObjective::kMean}) {
    o.objective = obj;
    const PlacementResult r = OptimizePlacement(s, o);
    ASSERT_EQ(r.status, PlacementStatus::kOk) << r.message;
    const BruteForce brute = BruteForceCandidates(s, 3, obj, o.final_grid_m);
    ASSERT_GT(brute.feasible, 0);
    EXPECT_TRUE(r.best.feasible);
    EXPECT_TRUE(OneOf(r.best_m, brute.best_m)) << ToString(obj);
    EXPECT_NEAR(r.best.objective_mm, brute.objective_mm, 1e-9) << ToString(obj);
    EXPECT_GE(r.best.min_visible, 3);
    EXPECT_GE(r.best.min_separation_margin_rad, o.collision_margin_rad);
    for (const Eigen::Vector2d& p : r.best_m) EXPECT_TRUE(InRegion(s, s.placement, p));
    // the optimum's own score, recomputed.
    EXPECT_DOUBLE_EQ(ScorePlacement(s, r.best_m, obj, 0.05).objective_mm, r.best.objective_mm);
  }
}

TEST(Placement, OptimiserLeavesTheSingularStartOfTheDefaultScene) {
  // the default beacons' circle crosses the table: their worst case is the singular cap,
  // 1000 mm; the brute-force optimum of the eight candidates is an order of magnitude better.
  const SceneDef s = CandidateScene();
  PlacementOptions o;
  o.objective = PlacementObjective::kMax;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  const PlacementResult r = OptimizePlacement(s, o);
  ASSERT_EQ(r.status, PlacementStatus::kOk) << r.message;
  EXPECT_DOUBLE_EQ(r.start.objective_mm, 1e3 * s.positioning.singular_sigma_m);
  EXPECT_FALSE(SamePlacement(r.best_m, r.start_m));
  EXPECT_LT(r.best.objective_mm, 0.2 * r.start.objective_mm);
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
  // (no order holds between part.best and full.best: both are chosen on the search grid and
  // reported on the finer final grid.)
  const PlacementResult part = OptimizePlacement(s, o, [](int64_t done, int64_t) { return done < 1; });
  ASSERT_EQ(part.status, PlacementStatus::kOk) << part.message;
  EXPECT_TRUE(part.stopped);
  EXPECT_LT(part.evaluations, full.evaluations);
  EXPECT_LE(part.best.objective_mm, part.start.objective_mm);
}

TEST(Placement, CollisionMarginKeepsPairsApart) {
  // on the EUROBOT band the p95 optimum hugs the collision limit (docs/positioning.md: 0.003
  // deg of margin); with a 1 deg margin asked for, every pair keeps at least 1 deg anywhere.
  SceneDef s = DefaultScene();
  PlacementOptions o;
  o.objective = PlacementObjective::kP95;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  o.collision_margin_rad = 0.0;
  const PlacementResult free = OptimizePlacement(s, o);
  ASSERT_EQ(free.status, PlacementStatus::kOk) << free.message;
  o.collision_margin_rad = DegToRad(1.0);
  const PlacementResult kept = OptimizePlacement(s, o);
  ASSERT_EQ(kept.status, PlacementStatus::kOk) << kept.message;
  EXPECT_TRUE(kept.best.feasible) << kept.best.violation;
  EXPECT_GE(kept.best.min_separation_margin_rad, DegToRad(1.0));
  // the default placement's p95 is 27.7 mm; the optimum with the margin 8.5 mm (8.2 without).
  EXPECT_LT(kept.best.objective_mm, 0.5 * kept.start.objective_mm);
  // a placement under the margin is reported as such.
  const PlacementScore tight = ScorePlacement(s, free.best_m, o.objective, 0.05, DegToRad(30.0));
  EXPECT_FALSE(tight.feasible);
  EXPECT_NE(tight.violation.find("collision margin"), std::string::npos) << tight.violation;
}

// the smallest (gap - half window a - half window b - separation timeout) of any beacon pair
// in range over `points`, computed here from the geometry alone: the angle between the two
// directions by acos, the half windows of engine/optics.h at each distance.
double SmallestPairMargin_rad(const SceneDef& s, const std::vector<Eigen::Vector2d>& beacons_m,
                              const std::vector<Eigen::Vector2d>& points) {
  const double separation_rad = SeparationAngle_rad(s.sensor);
  const double power_w = s.beacons.front().power_w;
  double smallest = INFINITY;
  for (const Eigen::Vector2d& p : points) {
    for (size_t a = 0; a < beacons_m.size(); ++a) {
      for (size_t b = a + 1; b < beacons_m.size(); ++b) {
        const Eigen::Vector2d u = beacons_m[a] - p, v = beacons_m[b] - p;
        const double ha = HalfWindow_rad(s.sensor, power_w, u.norm()), hb = HalfWindow_rad(s.sensor, power_w, v.norm());
        if (!(ha > 0.0 && hb > 0.0)) continue;
        const double gap = std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0));
        smallest = std::min(smallest, gap - ha - hb - separation_rad);
      }
    }
  }
  return smallest;
}

// `beams optimize`'s default keeps 1 deg between every pair's windows: the p95 optimum of
// the EUROBOT band (0.003 deg from the limit without a margin, docs/positioning.md), checked
// by brute force on the points the optimiser's final check uses (cell centres of the final
// grid, the border every mm) and on a grid of 10 mm shifted off them. Off the checked
// points the margin may dip by what the geometry changes over half a cell: 0.05 deg here.
TEST(Placement, DefaultCollisionMarginHoldsEverywhereByBruteForce) {
  constexpr double kOffGridDip_rad = DegToRad(0.05);
  const SceneDef s = DefaultScene();
  PlacementOptions o;
  o.objective = PlacementObjective::kP95;
  o.search_grid_m = 0.1;
  o.final_grid_m = 0.05;
  EXPECT_DOUBLE_EQ(o.collision_margin_rad, DegToRad(1.0));
  EXPECT_DOUBLE_EQ(s.placement.collision_margin_rad, DegToRad(1.0));
  const PlacementResult r = OptimizePlacement(s, o);
  ASSERT_EQ(r.status, PlacementStatus::kOk) << r.message;
  ASSERT_TRUE(r.best.feasible) << r.best.violation;
  const double w = s.table.width_m, h = s.table.height_m;
  std::vector<Eigen::Vector2d> checked, shifted;
  for (double y = 0.5 * o.final_grid_m; y < h; y += o.final_grid_m)
    for (double x = 0.5 * o.final_grid_m; x < w; x += o.final_grid_m) checked.emplace_back(x, y);
  for (int k = 0; k <= 3000; ++k) {
    checked.emplace_back(w * k / 3000.0, 0.0);
    checked.emplace_back(w * k / 3000.0, h);
  }
  for (int k = 0; k <= 2000; ++k) {
    checked.emplace_back(0.0, h * k / 2000.0);
    checked.emplace_back(w, h * k / 2000.0);
  }
  for (double y = 0.0033; y < h; y += 0.01)
    for (double x = 0.0033; x < w; x += 0.01) shifted.emplace_back(x, y);
  const double on_checked = SmallestPairMargin_rad(s, r.best_m, checked);
  EXPECT_GE(on_checked, DegToRad(1.0));
  EXPECT_NEAR(on_checked, r.best.min_separation_margin_rad, 1e-9);  // the margin the command prints
  EXPECT_GE(SmallestPairMargin_rad(s, r.best_m, shifted), DegToRad(1.0) - kOffGridDip_rad);
  // the scene's own placement is feasible with the margin (29.8 deg of room).
  EXPECT_TRUE(r.original.feasible) << r.original.violation;
  EXPECT_GT(SmallestPairMargin_rad(s, {s.beacons[0].pos_m, s.beacons[1].pos_m, s.beacons[2].pos_m}, checked),
            DegToRad(29.0));
}

// the optimiser scores placements on the map's error, the systematic term of an uncorrected
// bias included: its summary is the map's, and keeping the bias ("none") costs p95.
TEST(Placement, ScoresOnTheMapsErrorWithTheRemainingBias) {
  SceneDef kept = DefaultScene();
  kept.positioning.bias_correction = BiasCorrection::kNone;
  const std::vector<Eigen::Vector2d> at = {kept.beacons[0].pos_m, kept.beacons[1].pos_m, kept.beacons[2].pos_m};
  PrecisionMapOptions mo = PrecisionMapOptionsFrom(kept);
  mo.cell_m = 0.05;
  const PlacementScore with_bias = ScorePlacement(kept, at, PlacementObjective::kP95, 0.05);
  const PrecisionMap map = ComputePrecisionMap(kept, mo);
  EXPECT_DOUBLE_EQ(with_bias.summary.p95_mm, map.summary.p95_mm);
  EXPECT_DOUBLE_EQ(with_bias.summary.mean_mm, map.summary.mean_mm);
  const PlacementScore corrected = ScorePlacement(DefaultScene(), at, PlacementObjective::kP95, 0.05);
  EXPECT_GT(with_bias.summary.mean_mm, corrected.summary.mean_mm);
}

TEST(Placement, OptimiserIsDeterministicAndAddsTheBruteForceFourthBeacon) {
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
  // every 4 of the 8 candidates, brute force.
  const BruteForce brute = BruteForceCandidates(s, 4, o.objective, o.final_grid_m);
  EXPECT_TRUE(OneOf(a.best_m, brute.best_m));
  EXPECT_NEAR(a.best.objective_mm, brute.objective_mm, 1e-9);
  EXPECT_LT(a.best.objective_mm, a.start.objective_mm);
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
