// Speed targets of positioning: BM_Total (ToTal, position + reliability + heading +
// consistency) against BM_TotalPublished (the paper's form + libm atan2), ratio <= 0.6
// (BM_TotalRatio measures both alternately; BM_TotalBatchRatio with TotalBatch), BM_PoseLeastSquares (4 bearings, consensus +
// LM + covariance), BM_PrecisionMap (300 x 200 map on one core, <= 20 ms; BM_PrecisionMapExact, and the table
// building BM_PrecisionEvaluator and BM_CodeVarianceTable of the "exact" model) and
// BM_Optimize (3 beacons on the EUROBOT band, p95 objective, <= 10 s); BM_PrecisionMapThreads
// and BM_Optimize on 1 and 2 threads (all cores: map <= 5 ms, optimize >= 1.8x on 2 cores,
// BM_OptimizeRatio measures both alternately).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>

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

// the published ToTal as written in the paper (three cotangents, the power centre of the
// three circles, D from the centres' differences) plus one libm atan2 for the heading: the
// reference BM_Total is measured against.
struct PublishedFix {
  double x_m, y_m, heading_rad, reliability;
  bool ok;
};
PublishedFix PublishedTotal(const std::array<Eigen::Vector2d, 3>& b, const std::array<double, 3>& a) {
  const double x1 = b[0].x() - b[1].x(), y1 = b[0].y() - b[1].y();
  const double x3 = b[2].x() - b[1].x(), y3 = b[2].y() - b[1].y();
  const double t12 = 1.0 / std::tan(a[1] - a[0]), t23 = 1.0 / std::tan(a[2] - a[1]);
  const double t31 = (1.0 - t12 * t23) / (t12 + t23);
  const double x12 = x1 + t12 * y1, y12 = y1 - t12 * x1;
  const double x23 = x3 - t23 * y3, y23 = y3 + t23 * x3;
  const double x31 = (x3 + x1) + t31 * (y3 - y1), y31 = (y3 + y1) - t31 * (x3 - x1);
  const double k31 = x1 * x3 + y1 * y3 + t31 * (x1 * y3 - x3 * y1);
  const double d = (x12 - x23) * (y23 - y31) - (y12 - y23) * (x23 - x31);
  if (d == 0.0) return {0.0, 0.0, 0.0, INFINITY, false};
  const double inv = 1.0 / d;
  const double x = b[1].x() + k31 * (y12 - y23) * inv, y = b[1].y() + k31 * (x23 - x12) * inv;
  double h = std::atan2(b[0].y() - y, b[0].x() - x) - a[0];
  if (h < 0.0) h += kTwoPi;
  return {x, y, h, std::abs(inv), true};
}

// 2^17 distinct random poses on the EUROBOT table (uniform position and heading), so that
// neither the data nor the branches repeat within a measurement.
struct TotalPoses {
  std::array<Eigen::Vector2d, 3> beacons = {Eigen::Vector2d(-0.062, -0.062), Eigen::Vector2d(-0.062, 2.062),
                                            Eigen::Vector2d(3.062, 1.0)};
  std::vector<std::array<double, 3>> bearings;
  TotalPoses() {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> x(0.0, 3.0), y(0.0, 2.0), h(0.0, kTwoPi);
    bearings.resize(size_t{1} << 17);
    for (std::array<double, 3>& a : bearings) {
      const Eigen::Vector2d p(x(rng), y(rng));
      const double heading = h(rng);
      for (int i = 0; i < 3; ++i)
        a[i] = WrapTwoPi(std::atan2(beacons[i].y() - p.y(), beacons[i].x() - p.x()) - heading);
    }
  }
};
const TotalPoses& Poses() {
  static const TotalPoses poses;
  return poses;
}

void BM_Total(benchmark::State& state) {
  const TotalPoses& p = Poses();
  const size_t mask = p.bearings.size() - 1;
  size_t k = 0;
  for (auto _ : state) {
    const TotalResult r = Total(p.beacons, p.bearings[k++ & mask]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Total);

void BM_TotalPublished(benchmark::State& state) {
  const TotalPoses& p = Poses();
  const size_t mask = p.bearings.size() - 1;
  size_t k = 0;
  for (auto _ : state) {
    const PublishedFix r = PublishedTotal(p.beacons, p.bearings[k++ & mask]);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_TotalPublished);

// times `ours` (all the poses) and the published form over the same poses alternately in
// each iteration: counters ns per call of each and their ratio (beams / published), immune
// to the machine's drift between two benchmarks.
template <typename Ours>
void RatioAgainstPublished(benchmark::State& state, const TotalPoses& p, Ours&& ours) {
  using Clock = std::chrono::steady_clock;
  double ours_s = 0.0, published_s = 0.0;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    ours();
    const Clock::time_point t1 = Clock::now();
    for (const std::array<double, 3>& a : p.bearings) benchmark::DoNotOptimize(PublishedTotal(p.beacons, a));
    const Clock::time_point t2 = Clock::now();
    ours_s += std::chrono::duration<double>(t1 - t0).count();
    published_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double calls = static_cast<double>(state.iterations()) * static_cast<double>(p.bearings.size());
  state.counters["beams_ns"] = 1e9 * ours_s / calls;
  state.counters["published_ns"] = 1e9 * published_s / calls;
  state.counters["ratio"] = ours_s / published_s;
}

// Total, one call a pose.
void BM_TotalRatio(benchmark::State& state) {
  const TotalPoses& p = Poses();
  RatioAgainstPublished(state, p, [&] {
    for (const std::array<double, 3>& a : p.bearings) benchmark::DoNotOptimize(Total(p.beacons, a));
  });
}
BENCHMARK(BM_TotalRatio)->Unit(benchmark::kMillisecond);

// TotalBatch (two sets a call in the lanes of a register, the same numbers as Total) and
// the published form over all the poses, alternately in each iteration; as BM_TotalRatio.
void BM_TotalBatchRatio(benchmark::State& state) {
  const TotalPoses& p = Poses();
  std::vector<TotalResult> out(p.bearings.size());
  RatioAgainstPublished(state, p, [&] {
    TotalBatch(p.beacons, p.bearings.data(), p.bearings.size(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  });
}
BENCHMARK(BM_TotalBatchRatio)->Unit(benchmark::kMillisecond);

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

// the same search on 1 and on 2 threads, alternately in each iteration: counters seconds
// of each and their ratio (1 thread / 2 threads), immune to the machine's drift between
// two benchmarks. Args: beacons.
void BM_OptimizeRatio(benchmark::State& state) {
  const SceneDef scene = DefaultScene();
  PlacementOptions options;
  options.beacons = static_cast<int>(state.range(0));
  using Clock = std::chrono::steady_clock;
  double one_s = 0.0, two_s = 0.0;
  for (auto _ : state) {
    options.threads = 1;
    const Clock::time_point t0 = Clock::now();
    benchmark::DoNotOptimize(OptimizePlacement(scene, options).best.objective_mm);
    const Clock::time_point t1 = Clock::now();
    options.threads = 2;
    benchmark::DoNotOptimize(OptimizePlacement(scene, options).best.objective_mm);
    const Clock::time_point t2 = Clock::now();
    one_s += std::chrono::duration<double>(t1 - t0).count();
    two_s += std::chrono::duration<double>(t2 - t1).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["one_thread_s"] = one_s / n;
  state.counters["two_threads_s"] = two_s / n;
  state.counters["speedup"] = one_s / two_s;
}
BENCHMARK(BM_OptimizeRatio)->Arg(3)->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

}  // namespace
}  // namespace beams
