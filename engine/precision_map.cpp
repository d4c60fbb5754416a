#include "engine/precision_map.h"

#include <algorithm>
#include <cmath>

#include "engine/grid.h"
#include "engine/optics.h"
#include "engine/pose.h"
#include "engine/thread_pool.h"
#include "engine/onboard/units.h"

namespace beams {

namespace {

// samples of the per-beacon tables over [0, max range].
constexpr int kTableSize = 8192;
// the most beacons one cell handles without allocating.
constexpr int kMaxCellBeacons = 64;

}  // namespace

bool PrecisionMapOptions::Validate(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(cell_m >= 1e-4 && cell_m <= 10.0)) return fail("cell: expected 0.1 mm to 10 m");
  if (!(threshold_m > 0.0 && std::isfinite(threshold_m))) return fail("threshold: expected a number > 0");
  if (!(singular_sigma_m > 0.0 && std::isfinite(singular_sigma_m))) return fail("singular sigma: expected a number > 0");
  if (!(bearing_sigma_rad >= 0.0 && std::isfinite(bearing_sigma_rad))) return fail("bearing sigma: expected >= 0");
  if (!(collision_margin_rad >= 0.0 && collision_margin_rad <= DegToRad(10.0))) return fail("collision margin: expected 0 to 10 deg");
  return true;
}

PrecisionMapOptions PrecisionMapOptionsFrom(const SceneDef& scene) {
  PrecisionMapOptions o;
  o.cell_m = scene.positioning.grid_m;
  o.threshold_m = scene.positioning.threshold_m;
  o.singular_sigma_m = scene.positioning.singular_sigma_m;
  o.bearing_sigma_rad = scene.positioning.bearing_sigma_rad;
  return o;
}

PrecisionEvaluator::PrecisionEvaluator(const SceneDef& scene, const PrecisionMapOptions& options, ThreadPool* pool)
    : options_(options) {
  nx_ = static_cast<int>(GridCellsAlong(scene.table.width_m, options.cell_m));
  ny_ = static_cast<int>(GridCellsAlong(scene.table.height_m, options.cell_m));
  separation_rad_ = SeparationAngle_rad(scene.sensor) + options.collision_margin_rad;
  SceneDef model = scene;
  model.positioning.bearing_sigma_rad = options.bearing_sigma_rad;
  const size_t nb = scene.beacons.size();
  max_range_m_.resize(nb);
  table_step_m_.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    max_range_m_[b] = MaxRange_m(scene.sensor, scene.beacons[b].power_w);
    table_step_m_[b] = max_range_m_[b] / kTableSize;
  }
  weight_table_.assign(nb, std::vector<double>(kTableSize + 1));
  half_table_.assign(nb, std::vector<double>(kTableSize + 1));
  bias_table_.assign(nb, std::vector<double>(kTableSize + 1));
  independent_bias_ = scene.positioning.bias_correction == BiasCorrection::kCalibration;
  max_half_rad_.resize(nb);
  // per beacon: the weight 1 / variance, the half window and the bias the correction leaves
  // (engine/pose.h) at k * step, k = 0..N, in blocks of samples (each written by one
  // iteration: the same tables on any number of threads).
  constexpr size_t kBlock = 256;
  const size_t blocks_per_beacon = (kTableSize + kBlock) / kBlock;
  auto fill = [&](size_t job, int) {
    const size_t b = job / blocks_per_beacon;
    const int first = static_cast<int>((job % blocks_per_beacon) * kBlock);
    const int last = std::min(kTableSize, first + static_cast<int>(kBlock) - 1);
    for (int k = first; k <= last; ++k) {
      const double d = std::min(k * table_step_m_[b], max_range_m_[b] * (1.0 - 1e-9));
      weight_table_[b][k] = 1.0 / ObservationVariance_rad2(model, static_cast<int>(b), d);
      half_table_[b][k] = HalfWindow_rad(scene.sensor, scene.beacons[b].power_w, d);
      bias_table_[b][k] = RemainingBias_rad(model, static_cast<int>(b), d);
    }
  };
  if (pool) pool->For(nb * blocks_per_beacon, fill);
  else
    for (size_t job = 0; job < nb * blocks_per_beacon; ++job) fill(job, 0);
  for (size_t b = 0; b < nb; ++b) {
    // a bias table is kept only when it is not 0 everywhere.
    if (std::all_of(bias_table_[b].begin(), bias_table_[b].end(), [](double v) { return v == 0.0; })) bias_table_[b].clear();
    max_half_rad_[b] = half_table_[b][0];
  }
  // per pair: the cosine of the widest gap at which their windows could merge.
  pair_cos_.assign(nb * nb, -2.0);
  for (size_t a = 0; a < nb; ++a)
    for (size_t b = 0; b < nb; ++b) {
      const double widest = max_half_rad_[a] + max_half_rad_[b] + separation_rad_;
      if (widest < kPi) pair_cos_[a * nb + b] = std::cos(widest);
    }
  scratch_.reserve(static_cast<size_t>(nx_) * static_cast<size_t>(ny_));
}

double PrecisionEvaluator::Weight(int b, double distance_m, double* half_rad) const {
  const double x = distance_m / table_step_m_[b];
  const int k = std::min(static_cast<int>(x), kTableSize - 1);
  const double f = x - k;
  const std::vector<double>& w = weight_table_[b];
  const std::vector<double>& h = half_table_[b];
  *half_rad = h[k] + f * (h[k + 1] - h[k]);
  return w[k] + f * (w[k + 1] - w[k]);
}

double PrecisionEvaluator::Bias(int b, double distance_m) const {
  const std::vector<double>& t = bias_table_[b];
  if (t.empty()) return 0.0;
  const double x = distance_m / table_step_m_[b];
  const int k = std::min(static_cast<int>(x), kTableSize - 1);
  return t[k] + (x - k) * (t[k + 1] - t[k]);
}

double PrecisionEvaluator::Variance_rad2(int b, double distance_m) const {
  if (!(distance_m < max_range_m_[b])) return INFINITY;
  double half;
  return 1.0 / Weight(b, distance_m, &half);
}

uint8_t PrecisionEvaluator::Cell(const Eigen::Vector2d& p, const Eigen::Vector2d* beacons_m, double* semi_major_m,
                                 double* heading_sigma_rad, double* rms_m) const {
  const int nb = std::min(beacons(), kMaxCellBeacons);
  double dx[kMaxCellBeacons], dy[kMaxCellBeacons], dist[kMaxCellBeacons], w[kMaxCellBeacons], half[kMaxCellBeacons];
  bool use[kMaxCellBeacons];
  uint8_t flags = kCellOk;
  for (int b = 0; b < nb; ++b) {
    dx[b] = beacons_m[b].x() - p.x();
    dy[b] = beacons_m[b].y() - p.y();
    dist[b] = std::sqrt(dx[b] * dx[b] + dy[b] * dy[b]);
    use[b] = dist[b] < max_range_m_[b];
    w[b] = use[b] ? Weight(b, dist[b], &half[b]) : 0.0;
  }
  // code collisions: a pair whose windows merge is rejected by the decoder; both drop out.
  for (int a = 0; a < nb; ++a) {
    for (int b = a + 1; b < nb; ++b) {
      if (!(w[a] > 0.0 && w[b] > 0.0)) continue;
      const double dot = dx[a] * dx[b] + dy[a] * dy[b];
      // quick reject: the gap is wider than any merge limit of this pair.
      if (dot < pair_cos_[static_cast<size_t>(a * beacons() + b)] * dist[a] * dist[b]) continue;
      const double gap = std::atan2(std::abs(dx[a] * dy[b] - dy[a] * dx[b]), dot);
      if (WindowsMerge(gap, half[a], half[b], separation_rad_)) {
        use[a] = use[b] = false;
        flags |= kCellCollision;
      }
    }
  }
  // information of (x, y, heading): per bearing w g g^T with g = (dy/d^2, -dx/d^2, -1).
  // with the remaining biases b: J^T W b = (sum w b gx, sum w b gy, -sum w b), one term
  // for a bias common to every turn (a model's), one per bearing for a calibration's left
  // bias, whose sign is unknown bearing by bearing (engine/pose.h AddSystematicSpread).
  int usable = 0, terms = 0;
  bool biased = false;
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
  double rx[kMaxCellBeacons] = {}, ry[kMaxCellBeacons] = {}, rb[kMaxCellBeacons] = {};
  for (int b = 0; b < nb; ++b) {
    if (!use[b] || !(w[b] > 0.0)) continue;
    ++usable;
    const double inv = 1.0 / (dist[b] * dist[b]);
    const double gx = dy[b] * inv, gy = -dx[b] * inv;
    sw += w[b];
    sx += w[b] * gx;
    sy += w[b] * gy;
    sxx += w[b] * gx * gx;
    sxy += w[b] * gx * gy;
    syy += w[b] * gy * gy;
    const double bias = Bias(b, dist[b]);
    if (bias == 0.0) continue;
    biased = true;
    rx[terms] += w[b] * bias * gx;
    ry[terms] += w[b] * bias * gy;
    rb[terms] += w[b] * bias;
    if (independent_bias_) ++terms;
  }
  if (biased && !independent_bias_) terms = 1;
  *semi_major_m = NAN;
  *heading_sigma_rad = NAN;
  if (rms_m) *rms_m = NAN;
  if (usable < 3) return flags | kCellTooFewBeacons;
  // position information with the heading marginalised: the Schur complement S.
  const double a = sxx - sx * sx / sw, c = syy - sy * sy / sw, bxy = sxy - sx * sy / sw;
  const double mean = 0.5 * (a + c), half_diff = std::hypot(0.5 * (a - c), bxy);
  const double lmin = mean - half_diff, lmax = mean + half_diff;
  if (!(lmin > 1e-12 * lmax)) return flags | kCellSingular;
  double semi = 1.0 / std::sqrt(lmin);
  if (!(semi <= options_.singular_sigma_m)) return flags | kCellSingular;
  // heading variance = det(M) / det(I) with det(I) = sw det(S), M the (x, y) block.
  const double det_m = sxx * syy - sxy * sxy, det_s = a * c - bxy * bxy;
  double heading_var = std::max(0.0, det_m / (sw * det_s));
  double trace = (a + c) / det_s;
  if (biased) {
    // each shift s = I^-1 J^T W b by blocks: position S^-1 (r_xy - sum w g rb / sw), then the
    // heading; the covariance gains s s^T per term (engine/pose.h AddSystematic).
    double pxx = c / det_s, pyy = a / det_s, pxy = -bxy / det_s;
    for (int t = 0; t < terms; ++t) {
      const double ux = rx[t] - sx * rb[t] / sw, uy = ry[t] - sy * rb[t] / sw;
      const double px = (c * ux - bxy * uy) / det_s, py = (a * uy - bxy * ux) / det_s;
      const double ph = (sx * px + sy * py - rb[t]) / sw;
      pxx += px * px;
      pyy += py * py;
      pxy += px * py;
      heading_var += ph * ph;
    }
    semi = std::sqrt(0.5 * (pxx + pyy) + std::hypot(0.5 * (pxx - pyy), pxy));
    trace = pxx + pyy;
  }
  *semi_major_m = semi;
  *heading_sigma_rad = std::sqrt(heading_var);
  if (rms_m) *rms_m = std::sqrt(trace);
  return flags;
}

void PrecisionEvaluator::Compute(const Eigen::Vector2d* beacons_m, PrecisionMap* map, ThreadPool* pool) const {
  map->origin_m = Eigen::Vector2d(0.0, 0.0);
  map->cell_m = options_.cell_m;
  map->nx = nx_;
  map->ny = ny_;
  const size_t cells = static_cast<size_t>(nx_) * static_cast<size_t>(ny_);
  map->values_mm.resize(cells);
  map->rms_mm.resize(cells);
  map->heading_deg.resize(cells);
  map->flags.resize(cells);
  auto row = [&](size_t j, int) {
    for (int i = 0; i < nx_; ++i) {
      const size_t k = j * static_cast<size_t>(nx_) + static_cast<size_t>(i);
      double semi, heading, rms;
      map->flags[k] = Cell(map->CellCentre(i, static_cast<int>(j)), beacons_m, &semi, &heading, &rms);
      map->values_mm[k] = 1e3 * semi;
      map->rms_mm[k] = 1e3 * rms;
      map->heading_deg[k] = RadToDeg(heading);
    }
  };
  if (pool) pool->For(static_cast<size_t>(ny_), row);
  else
    for (size_t j = 0; j < static_cast<size_t>(ny_); ++j) row(j, 0);
  map->summary = Summarise(*map, options_.threshold_m, &scratch_);
}

PrecisionSummary Summarise(const PrecisionMap& map, double threshold_m, std::vector<double>* scratch) {
  PrecisionSummary s;
  s.cells = static_cast<int>(map.values_mm.size());
  s.threshold_mm = 1e3 * threshold_m;
  scratch->clear();
  double sum = 0.0, hsum = 0.0, rsum = 0.0;
  int under = 0;
  s.max_mm = s.heading_max_deg = 0.0;
  for (size_t k = 0; k < map.values_mm.size(); ++k) {
    const uint8_t f = map.flags[k];
    if (f & kCellTooFewBeacons) ++s.too_few_cells;
    if (f & kCellSingular) ++s.singular_cells;
    if (f & kCellCollision) ++s.collision_cells;
    if (f & (kCellTooFewBeacons | kCellSingular)) continue;
    const double v = map.values_mm[k], h = map.heading_deg[k];
    ++s.valid_cells;
    sum += v;
    hsum += h;
    rsum += k < map.rms_mm.size() ? map.rms_mm[k] : NAN;
    s.max_mm = std::max(s.max_mm, v);
    s.heading_max_deg = std::max(s.heading_max_deg, h);
    if (v <= s.threshold_mm) ++under;
    scratch->push_back(v);
  }
  if (s.valid_cells == 0) {
    s.mean_mm = s.p95_mm = s.max_mm = s.rms_mean_mm = NAN;
    s.heading_mean_deg = s.heading_p95_deg = s.heading_max_deg = NAN;
    return s;
  }
  s.mean_mm = sum / s.valid_cells;
  s.heading_mean_deg = hsum / s.valid_cells;
  s.rms_mean_mm = rsum / s.valid_cells;
  s.share_under_threshold = s.cells > 0 ? static_cast<double>(under) / s.cells : 0.0;
  // nearest-rank 95th percentile.
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(scratch->size()))) - 1;
  std::nth_element(scratch->begin(), scratch->begin() + static_cast<std::ptrdiff_t>(rank), scratch->end());
  s.p95_mm = (*scratch)[rank];
  scratch->clear();
  for (size_t k = 0; k < map.heading_deg.size(); ++k)
    if (!(map.flags[k] & (kCellTooFewBeacons | kCellSingular))) scratch->push_back(map.heading_deg[k]);
  std::nth_element(scratch->begin(), scratch->begin() + static_cast<std::ptrdiff_t>(rank), scratch->end());
  s.heading_p95_deg = (*scratch)[rank];
  return s;
}

PrecisionMap ComputePrecisionMap(const SceneDef& scene, const PrecisionMapOptions& options, int threads) {
  ThreadPool pool(threads);
  const PrecisionEvaluator eval(scene, options, &pool);
  std::vector<Eigen::Vector2d> beacons;
  for (const BeaconDef& b : scene.beacons) beacons.push_back(b.pos_m);
  PrecisionMap map;
  eval.Compute(beacons.data(), &map, &pool);
  return map;
}

}  // namespace beams
