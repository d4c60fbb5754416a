#include "engine/placement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>

#include "engine/onboard/code.h"
#include "engine/optics.h"
#include "engine/pose.h"
#include "engine/sweep.h"
#include "engine/thread_pool.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

constexpr double kRegionTolerance_m = kPolygonTolerance_m;
// score of an infeasible placement: above any objective, growing with the violations.
constexpr double kInfeasible = 1e12;
// a candidate list with at most this many combinations is searched exhaustively.
constexpr double kExhaustiveCombinations = 5000.0;
// the finest step of the pattern search.
constexpr double kFinestStep_m = 0.001;
// table border samples per metre for the collision check, final and while searching.
constexpr double kBorderSamplesPerM = 1000.0;
constexpr double kSearchBorderSamplesPerM = 100.0;

// Chebyshev distance from p to the table rectangle (0 inside).
double TableDistance(const SceneDef& scene, const Eigen::Vector2d& p) {
  const double dx = std::max({0.0, -p.x(), p.x() - scene.table.width_m});
  const double dy = std::max({0.0, -p.y(), p.y() - scene.table.height_m});
  return std::max(dx, dy);
}

// a point of the band: fraction u of the perimeter (from the corner (-o, -o), counter-
// clockwise) of the table grown by o.
Eigen::Vector2d BandPoint(const SceneDef& scene, double u, double o) {
  const double w = scene.table.width_m + 2.0 * o, h = scene.table.height_m + 2.0 * o;
  double t = (u - std::floor(u)) * 2.0 * (w + h);
  if (t < w) return {-o + t, -o};
  t -= w;
  if (t < h) return {w - o, -o + t};
  t -= h;
  if (t < w) return {w - o - t, h - o};
  t -= w;
  return {-o, h - o - t};
}

// the (u, o) of a band point (inverse of BandPoint for points of the band).
Eigen::Vector2d BandCoordinates(const SceneDef& scene, const Eigen::Vector2d& p) {
  const double o = TableDistance(scene, p);
  const double w = scene.table.width_m + 2.0 * o, h = scene.table.height_m + 2.0 * o;
  const double x = p.x() + o, y = p.y() + o;  // in the grown rectangle [0, w] x [0, h]
  double t;
  if (std::abs(y) <= 1e-12 && x < w) t = x;
  else if (std::abs(x - w) <= 1e-12 && y < h) t = w + y;
  else if (std::abs(y - h) <= 1e-12) t = w + h + (w - x);
  else t = 2.0 * w + h + (h - y);
  return {t / (2.0 * (w + h)), o};
}

// does the ray from a away from b cross the table? Then the two are seen in one direction
// (gap 0) somewhere on the table: their codes collide.
bool RayCrossesTable(const SceneDef& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = a - b;
  double t0 = 0.0, t1 = INFINITY;
  const double lo[2] = {0.0, 0.0}, hi[2] = {scene.table.width_m, scene.table.height_m};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

// with exactly 3 beacons, does the circle (or line) through them cross the table? There
// the position is not observable (engine/total.h).
bool CircleCrossesTable(const SceneDef& scene, const std::vector<Eigen::Vector2d>& b) {
  if (b.size() != 3) return false;
  const Eigen::Vector2d u = b[1] - b[0], v = b[2] - b[0];
  const double d = 2.0 * Cross(u, v);
  const double w = scene.table.width_m, h = scene.table.height_m;
  const Eigen::Vector2d corners[4] = {{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}};
  if (std::abs(d) < 1e-15) {
    // a line: it crosses when the corners are not all on one side.
    int pos = 0, neg = 0;
    for (const Eigen::Vector2d& c : corners) (Cross(u, c - b[0]) >= 0.0 ? pos : neg)++;
    return pos > 0 && neg > 0;
  }
  const Eigen::Vector2d centre =
      b[0] + Eigen::Vector2d(v.y() * u.squaredNorm() - u.y() * v.squaredNorm(), u.x() * v.squaredNorm() - v.x() * u.squaredNorm()) / d;
  const double radius = (b[0] - centre).norm();
  const Eigen::Vector2d nearest(std::clamp(centre.x(), 0.0, w), std::clamp(centre.y(), 0.0, h));
  double farthest = 0.0;
  for (const Eigen::Vector2d& c : corners) farthest = std::max(farthest, (c - centre).norm());
  return (nearest - centre).norm() <= radius && radius <= farthest;
}

// points along the table border, corners included.
std::vector<Eigen::Vector2d> BorderPoints(const SceneDef& scene, double per_m) {
  std::vector<Eigen::Vector2d> points;
  const double w = scene.table.width_m, h = scene.table.height_m;
  const int nw = static_cast<int>(std::ceil(w * per_m)), nh = static_cast<int>(std::ceil(h * per_m));
  for (int k = 0; k <= nw; ++k) {
    points.emplace_back(w * k / nw, 0.0);
    points.emplace_back(w * k / nw, h);
  }
  for (int k = 1; k < nh; ++k) {
    points.emplace_back(0.0, h * k / nh);
    points.emplace_back(w, h * k / nh);
  }
  return points;
}

// the candidate spots of a region.
std::vector<Eigen::Vector2d> Candidates(const SceneDef& scene, const PlacementDef& def, double step_m) {
  std::vector<Eigen::Vector2d> out;
  if (def.region == PlacementRegion::kCandidates) return def.candidates_m;
  if (def.region == PlacementRegion::kBand) {
    // the middle line of the band, corners included.
    const double o = 0.5 * (def.band_inner_m + def.band_outer_m);
    const double w = scene.table.width_m + 2.0 * o, h = scene.table.height_m + 2.0 * o;
    const double sides[4] = {w, h, w, h};
    double start = 0.0;
    const double perimeter = 2.0 * (w + h);
    for (double side : sides) {
      const int n = std::max(1, static_cast<int>(std::ceil(side / step_m - 1e-9)));
      for (int k = 0; k < n; ++k) out.push_back(BandPoint(scene, (start + side * k / n) / perimeter, o));
      start += side;
    }
    return out;
  }
  // polygon: its vertices and a grid inside it.
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Eigen::Vector2d& v : def.polygon_m) {
    x0 = std::min(x0, v.x());
    y0 = std::min(y0, v.y());
    x1 = std::max(x1, v.x());
    y1 = std::max(y1, v.y());
    out.push_back(v);
  }
  double step = step_m;
  while ((x1 - x0) * (y1 - y0) / (step * step) > 400.0) step *= 1.25;
  for (double y = y0 + 0.5 * step; y < y1; y += step)
    for (double x = x0 + 0.5 * step; x < x1; x += step)
      if (PointInPolygon(def.polygon_m, {x, y})) out.emplace_back(x, y);
  return out;
}

double Objective(PlacementObjective objective, const PrecisionMap& map, double cap_mm, std::vector<double>* scratch) {
  scratch->clear();
  for (size_t k = 0; k < map.values_mm.size(); ++k)
    scratch->push_back(map.flags[k] & kCellSingular ? cap_mm : std::min(map.values_mm[k], cap_mm));
  if (scratch->empty()) return kInfeasible;
  if (objective == PlacementObjective::kMax) return *std::max_element(scratch->begin(), scratch->end());
  if (objective == PlacementObjective::kMean) {
    double s = 0.0;
    for (double v : *scratch) s += v;
    return s / static_cast<double>(scratch->size());
  }
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(scratch->size()))) - 1;
  std::nth_element(scratch->begin(), scratch->begin() + static_cast<std::ptrdiff_t>(rank), scratch->end());
  return (*scratch)[rank];
}

// the search's view of one placement: its score (kInfeasible + violations when infeasible).
class Scorer {
 public:
  Scorer(const SceneDef& scene, PlacementObjective objective, double grid_m, double collision_margin_rad,
         ThreadPool* pool)
      : scene_(scene), objective_(objective), eval_(scene_, MapOptions(scene_, grid_m, collision_margin_rad), pool) {
    border_ = BorderPoints(scene, kSearchBorderSamplesPerM);
  }

  double Score(const std::vector<Eigen::Vector2d>& beacons) {
    int violations = 0;
    for (size_t a = 0; a < beacons.size(); ++a)
      for (size_t b = 0; b < beacons.size(); ++b)
        if (a != b && RayCrossesTable(scene_, beacons[a], beacons[b])) violations += 1000;
    eval_.Compute(beacons.data(), &map_);
    for (uint8_t f : map_.flags) violations += (f & (kCellTooFewBeacons | kCellCollision)) ? 1 : 0;
    // collisions hug the border (beacons along one side): check it more finely.
    for (const Eigen::Vector2d& p : border_) {
      double semi, heading;
      violations += (eval_.Cell(p, beacons.data(), &semi, &heading) & (kCellTooFewBeacons | kCellCollision)) ? 1 : 0;
    }
    if (violations > 0) return kInfeasible + violations;
    const double cap_mm = 1e3 * eval_.options().singular_sigma_m;
    if (objective_ != PlacementObjective::kMax) return Objective(objective_, map_, cap_mm, &scratch_);
    // the worst case, with the 95th percentile as a faint tie-break where it saturates; a
    // grid can miss the thin singular zone of 3 beacons: their circle is tested exactly.
    const double worst = CircleCrossesTable(scene_, beacons) ? cap_mm : Objective(objective_, map_, cap_mm, &scratch_);
    return worst + 1e-6 * Objective(PlacementObjective::kP95, map_, cap_mm, &scratch_);
  }

  static PrecisionMapOptions MapOptions(const SceneDef& scene, double grid_m, double collision_margin_rad) {
    PrecisionMapOptions o = PrecisionMapOptionsFrom(scene);
    o.cell_m = grid_m;
    o.collision_margin_rad = collision_margin_rad;
    return o;
  }

 private:
  const SceneDef& scene_;
  PlacementObjective objective_;
  PrecisionEvaluator eval_;
  PrecisionMap map_;
  std::vector<Eigen::Vector2d> border_;
  std::vector<double> scratch_;
};

// the search, its placements scored on the pool's threads (one scorer each); every
// decision is taken in the order of the sequential search, so the result and the number of
// evaluations do not depend on the number of threads.
struct Search {
  const SceneDef& scene;
  const PlacementDef& def;
  const std::vector<Eigen::Vector2d>& candidates;
  std::vector<std::unique_ptr<Scorer>>& scorers;  // one per thread of the pool
  ThreadPool& pool;
  std::function<bool()> keep_going;  // false: stop where the search is (x and score agree)
  int evaluations = 0;
  std::vector<std::vector<Eigen::Vector2d>> trials{};  // per thread
  std::vector<double> scores{};

  // the scores of the placements x with beacon beacons[k] at spots[k] (NaN where skip[k]).
  void ScoreAll(const std::vector<Eigen::Vector2d>& x, const std::vector<size_t>& beacons,
                const std::vector<Eigen::Vector2d>& spots, const std::vector<bool>& skip) {
    trials.resize(scorers.size());
    scores.assign(spots.size(), NAN);
    pool.For(spots.size(), [&](size_t k, int w) {
      if (skip[k]) return;
      std::vector<Eigen::Vector2d>& y = trials[static_cast<size_t>(w)];
      y = x;
      y[beacons[k]] = spots[k];
      scores[k] = scorers[static_cast<size_t>(w)]->Score(y);
    });
  }

  // coordinate descent over the candidates, from `x` (score `*score`).
  void Descend(std::vector<Eigen::Vector2d>* x, double* score, int max_sweeps) {
    std::vector<bool> skip(candidates.size());
    std::vector<size_t> beacon(candidates.size());
    for (int sweep = 0; sweep < max_sweeps; ++sweep) {
      bool improved = false;
      for (size_t b = 0; b < x->size(); ++b) {
        for (size_t k = 0; k < candidates.size(); ++k) skip[k] = Occupied(*x, candidates[k], b);
        beacon.assign(candidates.size(), b);
        ScoreAll(*x, beacon, candidates, skip);
        Eigen::Vector2d best = (*x)[b];
        for (size_t k = 0; k < candidates.size(); ++k) {
          if (!keep_going()) {
            (*x)[b] = best;
            return;
          }
          if (skip[k]) continue;
          ++evaluations;
          if (scores[k] < *score * (1.0 - 1e-12)) {
            *score = scores[k];
            best = candidates[k];
            improved = true;
          }
        }
        (*x)[b] = best;
      }
      if (!improved) break;
    }
  }

  // shrinking pattern search in the region's own coordinates: each beacon's four moves in
  // turn, the first that improves taken; the pass repeats while one was, then the step
  // halves. The next tries in that order (across beacons, passes and steps), as many as
  // threads, are scored at once from the same placement; those after a taken move are
  // scored again from the new one, so every decision is the sequential search's.
  void Polish(std::vector<Eigen::Vector2d>* x, double* score, double step_m) {
    if (def.region == PlacementRegion::kCandidates) return;
    struct Try {
      double step_m;
      size_t index;   // beacon index / 4, direction index % 4
      bool improved;  // a move of this pass was taken before this try
    };
    const size_t per_pass = 4 * x->size();
    auto after = [&](Try t) {
      if (++t.index < per_pass) return t;
      if (!t.improved) t.step_m *= 0.5;
      return Try{t.step_m, 0, false};
    };
    auto finished = [](const Try& t) { return t.step_m < kFinestStep_m * (1.0 - 1e-9); };
    const size_t batch = static_cast<size_t>(pool.threads());
    std::vector<Try> tries;
    std::vector<size_t> beacons;
    std::vector<Eigen::Vector2d> moves;
    Try next{step_m, 0, false};
    while (!finished(next)) {
      // the next tries that stay in the region and off the other beacons.
      tries.clear();
      beacons.clear();
      moves.clear();
      for (; !finished(next) && tries.size() < batch; next = after(next)) {
        const size_t b = next.index / 4;
        Eigen::Vector2d m;
        if (!Move((*x)[b], static_cast<int>(next.index % 4), next.step_m, &m) || Occupied(*x, m, b)) continue;
        tries.push_back(next);
        beacons.push_back(b);
        moves.push_back(m);
      }
      ScoreAll(*x, beacons, moves, std::vector<bool>(moves.size(), false));
      for (size_t k = 0; k < moves.size(); ++k) {
        if (!keep_going()) return;
        ++evaluations;
        if (scores[k] < *score * (1.0 - 1e-12)) {
          *score = scores[k];
          (*x)[beacons[k]] = moves[k];
          next = after(Try{tries[k].step_m, tries[k].index, true});
          break;
        }
      }
    }
  }

  static bool Occupied(const std::vector<Eigen::Vector2d>& x, const Eigen::Vector2d& c, size_t self) {
    for (size_t k = 0; k < x.size(); ++k)
      if (k != self && (x[k] - c).norm() < 1e-6) return true;
    return false;
  }

  // one step in direction dir (0..3) in the region's coordinates; false when it leaves it.
  bool Move(const Eigen::Vector2d& p, int dir, double step, Eigen::Vector2d* out) const {
    if (def.region == PlacementRegion::kBand) {
      Eigen::Vector2d uo = BandCoordinates(scene, p);
      const double perimeter = 2.0 * (scene.table.width_m + scene.table.height_m + 4.0 * uo.y());
      if (dir == 0) uo.x() += step / perimeter;
      if (dir == 1) uo.x() -= step / perimeter;
      if (dir == 2) uo.y() += step;
      if (dir == 3) uo.y() -= step;
      if (uo.y() < def.band_inner_m - kRegionTolerance_m || uo.y() > def.band_outer_m + kRegionTolerance_m) return false;
      *out = BandPoint(scene, uo.x(), uo.y());
      return true;
    }
    const Eigen::Vector2d d[4] = {{step, 0.0}, {-step, 0.0}, {0.0, step}, {0.0, -step}};
    *out = p + d[dir];
    return PointInPolygon(def.polygon_m, *out);
  }
};

// the next code index of the family that no beacon uses, or 0.
int FreeCode(const SceneDef& scene) {
  for (int i = 1; i <= scene.sensor.code_family_size; ++i) {
    bool used = false;
    for (const BeaconDef& b : scene.beacons) used = used || SameInLoop(b.code, FamilyCode(i, scene.sensor.code_family_size));
    if (!used) return i;
  }
  return 0;
}

}  // namespace

const char* ToString(PlacementStatus status) {
  switch (status) {
    case PlacementStatus::kOk: return "ok";
    case PlacementStatus::kInvalidRegion: return "invalid_region";
    case PlacementStatus::kInvalidOptions: return "invalid_options";
    case PlacementStatus::kNoFeasible: return "no_feasible";
  }
  return "invalid_options";
}

bool ValidateRegion(const PlacementDef& def, std::string* why) {
  auto fail = [&](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  switch (def.region) {
    case PlacementRegion::kBand:
      if (!(def.band_inner_m >= 0.0 && def.band_outer_m > def.band_inner_m))
        return fail("a band with 0 <= inner < outer");
      return true;
    case PlacementRegion::kPolygon:
      if (def.polygon_m.size() < 3) return fail("a polygon of at least 3 vertices");
      if (!PolygonIsSimple(def.polygon_m)) return fail("a simple polygon (its edges cross or touch)");
      if (!(std::abs(PolygonArea(def.polygon_m)) > 1e-12)) return fail("a polygon with an area > 0");
      return true;
    case PlacementRegion::kCandidates:
      if (def.candidates_m.empty()) return fail("at least one candidate spot");
      return true;
  }
  return fail("a known region");
}

bool InRegion(const SceneDef& scene, const PlacementDef& def, const Eigen::Vector2d& p) {
  switch (def.region) {
    case PlacementRegion::kBand: {
      const double d = TableDistance(scene, p);
      return d >= def.band_inner_m - kRegionTolerance_m && d <= def.band_outer_m + kRegionTolerance_m;
    }
    case PlacementRegion::kPolygon: return PointInPolygon(def.polygon_m, p);
    case PlacementRegion::kCandidates:
      for (const Eigen::Vector2d& c : def.candidates_m)
        if ((c - p).norm() <= kRegionTolerance_m) return true;
      return false;
  }
  return false;
}

bool PlacementOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (beacons != 0 && (beacons < 3 || beacons > 16)) return fail("beacons: expected 3 to 16 (or 0: the scene's)");
  if (!(search_grid_m >= 0.005 && search_grid_m <= 1.0)) return fail("search grid: expected 5 mm to 1 m");
  if (!(final_grid_m >= 0.001 && final_grid_m <= 1.0)) return fail("final grid: expected 1 mm to 1 m");
  if (!(candidate_step_m >= 0.005 && candidate_step_m <= 1.0)) return fail("candidate step: expected 5 mm to 1 m");
  if (max_sweeps < 1 || starts < 0) return fail("sweeps >= 1 and starts >= 0");
  if (threads < 0) return fail("threads: expected >= 0 (0: every hardware thread)");
  if (!(collision_margin_rad >= 0.0 && collision_margin_rad <= DegToRad(10.0))) return fail("collision margin: expected 0 to 10 deg");
  return true;
}

PlacementOptions PlacementOptionsFrom(const SceneDef& scene) {
  PlacementOptions o;
  o.objective = scene.placement.objective;
  o.beacons = scene.placement.beacons;
  o.search_grid_m = scene.placement.search_grid_m;
  o.collision_margin_rad = scene.placement.collision_margin_rad;
  o.final_grid_m = scene.positioning.grid_m;
  return o;
}

SceneDef WithBeacons(const SceneDef& scene, const std::vector<Eigen::Vector2d>& beacons_m) {
  SceneDef s = scene;
  s.beacons.resize(std::min(s.beacons.size(), beacons_m.size()));
  for (size_t k = 0; k < beacons_m.size(); ++k) {
    if (k < s.beacons.size()) {
      s.beacons[k].pos_m = beacons_m[k];
      continue;
    }
    BeaconDef b;
    b.name = std::string("B").append(std::to_string(k + 1));
    b.pos_m = beacons_m[k];
    b.code_index = FreeCode(s);
    b.code = FamilyCode(std::max(1, b.code_index), s.sensor.code_family_size);
    if (!s.beacons.empty()) b.power_w = s.beacons.front().power_w;
    s.beacons.push_back(b);
  }
  return s;
}

namespace {

// ScorePlacement with the map and the points spread over `pool`.
PlacementScore ScoreOn(const SceneDef& scene, const std::vector<Eigen::Vector2d>& beacons_m,
                       PlacementObjective objective, double grid_m, double collision_margin_rad, ThreadPool* pool) {
  const SceneDef s = WithBeacons(scene, beacons_m);
  PlacementScore score;
  const PrecisionEvaluator eval(s, Scorer::MapOptions(s, grid_m, collision_margin_rad), pool);
  PrecisionMap map;
  eval.Compute(beacons_m.data(), &map, pool);
  score.summary = map.summary;
  std::vector<double> scratch;
  const double cap_mm = 1e3 * eval.options().singular_sigma_m;
  score.objective_mm = Objective(objective, map, cap_mm, &scratch);
  score.circle_crosses_table = CircleCrossesTable(s, beacons_m);
  if (objective == PlacementObjective::kMax && score.circle_crosses_table) score.objective_mm = cap_mm;

  // the points checked: every cell centre and the table border, finely.
  std::vector<Eigen::Vector2d> points;
  for (int j = 0; j < map.ny; ++j)
    for (int i = 0; i < map.nx; ++i) points.push_back(map.CellCentre(i, j));
  const std::vector<Eigen::Vector2d> border = BorderPoints(s, kBorderSamplesPerM);
  points.insert(points.end(), border.begin(), border.end());
  const double sep = SeparationAngle_rad(s.sensor);
  // the fewest beacons in view and the smallest margin, per block of points (minima: the
  // same whatever the blocks' order).
  constexpr size_t kBlock = 1024;
  const size_t blocks = (points.size() + kBlock - 1) / kBlock;
  std::vector<int> block_visible(blocks, static_cast<int>(s.beacons.size()));
  std::vector<double> block_margin(blocks, INFINITY);
  pool->For(blocks, [&](size_t k, int) {
    for (size_t i = k * kBlock; i < std::min(points.size(), (k + 1) * kBlock); ++i) {
      Pose2 pose;
      pose.pos_m = points[i];
      const std::vector<BeaconView> views = ViewBeacons(s, pose);
      int visible = 0;
      for (const BeaconView& v : views) visible += v.in_range() ? 1 : 0;
      for (const ViewPair& pair : PairsInRange(views, sep)) block_margin[k] = std::min(block_margin[k], pair.margin_rad);
      block_visible[k] = std::min(block_visible[k], visible);
    }
  });
  score.min_visible = static_cast<int>(s.beacons.size());
  score.min_separation_margin_rad = INFINITY;
  for (size_t k = 0; k < blocks; ++k) {
    score.min_visible = std::min(score.min_visible, block_visible[k]);
    score.min_separation_margin_rad = std::min(score.min_separation_margin_rad, block_margin[k]);
  }
  bool ray = false;
  for (size_t a = 0; a < beacons_m.size(); ++a)
    for (size_t b = 0; b < beacons_m.size(); ++b) ray = ray || (a != b && RayCrossesTable(s, beacons_m[a], beacons_m[b]));
  if (score.min_visible < 3) score.violation = "fewer than 3 beacons in range somewhere on the table";
  else if (ray || score.min_separation_margin_rad < 0.0)
    score.violation = "two beacons' windows merge somewhere on the table (code collision)";
  else if (score.min_separation_margin_rad < collision_margin_rad)
    score.violation = "two beacons' windows come closer than the collision margin somewhere on the table";
  else if (map.summary.too_few_cells > 0) score.violation = "fewer than 3 usable beacons somewhere on the table";
  score.feasible = score.violation.empty();
  return score;
}

}  // namespace

PlacementScore ScorePlacement(const SceneDef& scene, const std::vector<Eigen::Vector2d>& beacons_m,
                              PlacementObjective objective, double grid_m, double collision_margin_rad, int threads) {
  ThreadPool pool(threads);
  return ScoreOn(scene, beacons_m, objective, grid_m, collision_margin_rad, &pool);
}

PlacementResult OptimizePlacement(const SceneDef& scene, const PlacementOptions& options, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  PlacementResult r;
  std::string why;
  if (!options.Validate(&why)) {
    r.status = PlacementStatus::kInvalidOptions;
    r.message = why;
    return r;
  }
  if (!ValidateRegion(scene.placement, &why)) {
    r.status = PlacementStatus::kInvalidRegion;
    r.message = "placement region: expected " + why;
    return r;
  }
  const int n = options.beacons > 0 ? options.beacons : static_cast<int>(scene.beacons.size());
  if (n < 3) {
    r.status = PlacementStatus::kInvalidOptions;
    r.message = "expected at least 3 beacons to place, found " + std::to_string(n);
    return r;
  }
  const std::vector<Eigen::Vector2d> candidates = Candidates(scene, scene.placement, options.candidate_step_m);
  if (static_cast<int>(candidates.size()) < n) {
    r.status = PlacementStatus::kInvalidRegion;
    r.message = "placement region: expected at least " + std::to_string(n) + " candidate spots, found " +
                std::to_string(candidates.size());
    return r;
  }
  // the scene with n beacons (new ones take free codes of the family).
  std::vector<Eigen::Vector2d> start;
  for (int k = 0; k < n && k < static_cast<int>(scene.beacons.size()); ++k) start.push_back(scene.beacons[static_cast<size_t>(k)].pos_m);
  SceneDef work = scene;
  while (static_cast<int>(start.size()) < n) {
    if (FreeCode(work) == 0) {
      r.status = PlacementStatus::kInvalidOptions;
      r.message = std::to_string(n) + " beacons need more codes than the family has (sensor.code_family_size = " +
                  std::to_string(scene.sensor.code_family_size) + ")";
      return r;
    }
    // a new beacon starts at the candidate farthest from the others.
    Eigen::Vector2d far = candidates.front();
    double best = -1.0;
    for (const Eigen::Vector2d& c : candidates) {
      double d = INFINITY;
      for (const Eigen::Vector2d& p : start) d = std::min(d, (c - p).norm());
      if (d > best) {
        best = d;
        far = c;
      }
    }
    start.push_back(far);
    work = WithBeacons(work, start);
  }
  work = WithBeacons(work, start);

  ThreadPool pool(options.threads);
  // one scorer per thread, copies of the first (its tables built on the pool).
  std::vector<std::unique_ptr<Scorer>> scorers;
  scorers.push_back(std::make_unique<Scorer>(work, options.objective, options.search_grid_m, options.collision_margin_rad, &pool));
  while (static_cast<int>(scorers.size()) < pool.threads()) scorers.push_back(std::make_unique<Scorer>(*scorers.front()));
  // progress: the starts searched so far, of starts_total.
  int64_t starts_done = 0, starts_total = 1;
  bool stopped = false;
  auto keep_going = [&] {
    stopped = stopped || (progress && !progress(starts_done, starts_total));
    return !stopped;
  };
  Search search{work, work.placement, candidates, scorers, pool, keep_going};
  // starts: the scene's placement when it is inside the region, then spreads of the
  // candidates rotated by a fraction of their spacing.
  std::vector<std::vector<Eigen::Vector2d>> starts;
  bool start_in_region = true;
  for (const Eigen::Vector2d& p : start) start_in_region = start_in_region && InRegion(work, work.placement, p);
  if (start_in_region) starts.push_back(start);
  const size_t nc = candidates.size();
  for (int s = 0; s < options.starts; ++s) {
    std::vector<Eigen::Vector2d> x;
    for (int k = 0; k < n; ++k) {
      const size_t idx = (static_cast<size_t>(k) * nc / static_cast<size_t>(n) +
                          static_cast<size_t>(s) * nc / static_cast<size_t>(n * std::max(1, options.starts))) % nc;
      x.push_back(candidates[idx]);
    }
    starts.push_back(x);
  }
  // every start's local optimum, best first; a small candidate list is searched whole.
  std::vector<std::pair<double, std::vector<Eigen::Vector2d>>> found;
  double combinations = 1.0;
  for (int k = 0; k < n; ++k) combinations *= static_cast<double>(nc - static_cast<size_t>(k)) / (k + 1);
  starts_total = static_cast<int64_t>(starts.size());
  if (scene.placement.region == PlacementRegion::kCandidates && combinations <= kExhaustiveCombinations) {
    starts.clear();
    starts_total = 1;
    std::vector<size_t> idx(static_cast<size_t>(n));
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    while (true) {
      std::vector<Eigen::Vector2d> x;
      for (size_t i : idx) x.push_back(candidates[i]);
      found.emplace_back(0.0, x);
      // next combination in lexicographic order.
      int k = n - 1;
      while (k >= 0 && idx[static_cast<size_t>(k)] == nc - static_cast<size_t>(n - k)) --k;
      if (k < 0) break;
      ++idx[static_cast<size_t>(k)];
      for (size_t j = static_cast<size_t>(k) + 1; j < idx.size(); ++j) idx[j] = idx[j - 1] + 1;
    }
    pool.For(found.size(), [&](size_t k, int w) { found[k].first = scorers[static_cast<size_t>(w)]->Score(found[k].second); });
    search.evaluations += static_cast<int>(found.size());
  }
  for (std::vector<Eigen::Vector2d> x : starts) {
    if (!keep_going()) break;
    double score = scorers[0]->Score(x);
    ++search.evaluations;
    search.Descend(&x, &score, options.max_sweeps);
    search.Polish(&x, &score, 0.5 * options.candidate_step_m);
    found.emplace_back(score, x);
    ++starts_done;
  }
  if (progress && !stopped) progress(starts_total, starts_total);
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  std::vector<Eigen::Vector2d> original;
  for (const BeaconDef& b : scene.beacons) original.push_back(b.pos_m);
  r.original = ScoreOn(scene, original, options.objective, options.final_grid_m, options.collision_margin_rad, &pool);
  r.start_m = start;
  r.start = ScoreOn(work, start, options.objective, options.final_grid_m, options.collision_margin_rad, &pool);
  const bool start_ok = start_in_region && r.start.feasible;
  r.best_m = start;
  r.best = r.start;
  // the best local optimum that passes the fine check and beats the start (never worse).
  for (const auto& [score, x] : found) {
    if (score >= kInfeasible) break;
    const PlacementScore fine = ScoreOn(work, x, options.objective, options.final_grid_m, options.collision_margin_rad, &pool);
    if (!fine.feasible) continue;
    if (!start_ok || fine.objective_mm < r.start.objective_mm) {
      r.best_m = x;
      r.best = fine;
    }
    break;
  }
  r.evaluations = search.evaluations;
  r.stopped = stopped;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.best.feasible) {
    r.status = PlacementStatus::kNoFeasible;
    r.message = "no placement in the region meets the constraints: " + r.best.violation;
    return r;
  }
  r.status = PlacementStatus::kOk;
  r.message = "ok";
  return r;
}

}  // namespace beams
