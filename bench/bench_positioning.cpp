// Speed targets of positioning: BM_Total (ToTal, position + reliability +
// heading, <= 50 ns per call), BM_PoseLeastSquares (4 bearings, consensus + LM + covariance),
// BM_PrecisionMap (300 x 200 map on one core, <= 20 ms; BM_PrecisionMapExact, and the table
// building BM_PrecisionEvaluator and BM_CodeVarianceTable of the "exact" model) and
// BM_Optimize (3 beacons on the EUROBOT band, p95 objective, <= 10 s); BM_PrecisionMapThreads
// and BM_Optimize on 1 and 2 threads (all cores: map <= 5 ms, optimize >= 1.8x on 2 cores).
#include <benchmark/benchmark.h>

#include <cmath>

#include "engine/placement.h"
#include "engine/pose.h"
#include "engine/precision_map.h"
#include "engine/statistics.h"
#include "engine/thread_pool.h"
#include "engine/onboard/total.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

// bearings from a pose to beacons.
std::vector<BearingObservation> Observe(const std::vector<Eigen::Vector2d>& beacons, const Pose2& pose) {
  std::vector<BearingObservation> obs;
  for (const Eigen::Vector2d& b : beacons) {
    BearingObservation o;
    o.beacon_m = b;
    o.bearing_rad = WrapTwoPi(std::atan2(b.y() - pose.pos_m.y(), b.x() - pose.pos_m.x()) - pose.heading_rad);
    o.variance_rad2 = DegToRad(0.05) * DegToRad(0.05);
    obs.push_back(o);
  }
  return obs;
}

void BM_Total(benchmark::State& state) {
  const std::array<Eigen::Vector2d, 3> b = {Eigen::Vector2d(-0.062, -0.062), Eigen::Vector2d(-0.062, 2.062),
                                            Eigen::Vector2d(3.062, 1.0)};
  // 64 poses over the table, cycled (no constant folding, realistic branches).
  std::vector<std::array<double, 3>> bearings;
  for (int k = 0; k < 64; ++k) {
    Pose2 p;
    p.pos_m = {0.1 + 2.8 * ((k * 37) % 64) / 64.0, 0.1 + 1.8 * ((k * 11) % 64) / 64.0};
    p.heading_rad = 0.1 * k;
    const std::vector<BearingObservation> o = Observe({b[0], b[1], b[2]}, p);
    bearings.push_back({o[0].bearing_rad, o[1].bearing_rad, o[2].bearing_rad});
  }
  size_t k = 0;
  for (auto _ : state) {
    const TotalResult r = Total(b, bearings[k++ & 63]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Total);

void BM_PoseLeastSquares(benchmark::State& state) {
  const std::vector<Eigen::Vector2d> b = {{-0.062, -0.062}, {-0.062, 2.062}, {3.062, 2.062}, {3.062, -0.062}};
  Pose2 p;
  p.pos_m = {1.2, 0.8};
  p.heading_rad = 0.7;
  std::vector<BearingObservation> obs = Observe(b, p);
  // bearings off by a little, as measured.
  for (size_t i = 0; i < obs.size(); ++i) obs[i].bearing_rad += DegToRad(0.03) * (i % 2 ? 1.0 : -1.0);
  for (auto _ : state) {
    const PoseEstimate e = EstimatePose(obs);
    benchmark::DoNotOptimize(e.pose);
  }
}
BENCHMARK(BM_PoseLeastSquares)->Unit(benchmark::kMicrosecond);

// the map of the EUROBOT default under a bearing-variance model: the per-cell cost.
void PrecisionMapOf(benchmark::State& state, BearingVarianceModel model) {
  SceneDef scene = DefaultScene();
  scene.positioning.bearing_variance = model;
  const PrecisionEvaluator eval(scene, PrecisionMapOptions{});
  std::vector<Eigen::Vector2d> beacons;
  for (const BeaconDef& b : scene.beacons) beacons.push_back(b.pos_m);
  PrecisionMap map;
  for (auto _ : state) {
    eval.Compute(beacons.data(), &map);
    benchmark::DoNotOptimize(map.summary);
  }
  state.SetLabel(std::to_string(map.nx) + " x " + std::to_string(map.ny) + " cells");
}
void BM_PrecisionMap(benchmark::State& state) { PrecisionMapOf(state, BearingVarianceModel::kBound); }
void BM_PrecisionMapExact(benchmark::State& state) { PrecisionMapOf(state, BearingVarianceModel::kExact); }
BENCHMARK(BM_PrecisionMap)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PrecisionMapExact)->Unit(benchmark::kMillisecond);

// the same map with its rows on N threads (a pool kept across maps, as in beams map and the
// placement search): real time is the figure.
void BM_PrecisionMapThreads(benchmark::State& state) {
  const SceneDef scene = DefaultScene();
  const PrecisionEvaluator eval(scene, PrecisionMapOptions{});
  std::vector<Eigen::Vector2d> beacons;
  for (const BeaconDef& b : scene.beacons) beacons.push_back(b.pos_m);
  PrecisionMap map;
  ThreadPool pool(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    eval.Compute(beacons.data(), &map, &pool);
    benchmark::DoNotOptimize(map.summary);
  }
  state.SetLabel(std::to_string(map.nx) + " x " + std::to_string(map.ny) + " cells, " +
                 std::to_string(pool.threads()) + " threads");
}
BENCHMARK(BM_PrecisionMapThreads)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// the evaluator's per-beacon tables against distance (once per map): 0 bound, 1 exact (the
// code tables behind the exact model are built on first use and shared, see BM_CodeVarianceTable).
void BM_PrecisionEvaluator(benchmark::State& state) {
  SceneDef scene = DefaultScene();
  scene.positioning.bearing_variance = state.range(0) ? BearingVarianceModel::kExact : BearingVarianceModel::kBound;
  for (auto _ : state) {
    const PrecisionEvaluator eval(scene, PrecisionMapOptions{});
    benchmark::DoNotOptimize(eval.beacons());
  }
}
BENCHMARK(BM_PrecisionEvaluator)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// one code's table of var(Phi_b) against the window (C2, AND hypothesis).
void BM_CodeVarianceTable(benchmark::State& state) {
  const Code code = FamilyCode(2, 5);
  for (auto _ : state) {
    const CodeVarianceTable table(code, 0.56);
    benchmark::DoNotOptimize(table.Variance_bits2(30.0));
  }
}
BENCHMARK(BM_CodeVarianceTable)->Unit(benchmark::kMillisecond);

// args: beacons, threads.
void BM_Optimize(benchmark::State& state) {
  const SceneDef scene = DefaultScene();
  PlacementOptions options;
  options.beacons = static_cast<int>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    const PlacementResult r = OptimizePlacement(scene, options);
    benchmark::DoNotOptimize(r.best.objective_mm);
  }
}
BENCHMARK(BM_Optimize)
    ->Args({3, 1})
    ->Args({3, 2})
    ->Args({4, 1})
    ->Args({4, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace beams
