// BM_SimulateTurn and BM_DecodeWindow: the sweep + decoder (target >= 200 000
// turns/s on one core for the default scene with noise on); items are edges, so the
// report also gives the cost of one edge.
#include <benchmark/benchmark.h>

#include <cmath>

#include "engine/onboard/code.h"
#include "engine/onboard/units.h"
#include "engine/onboard_defs.h"
#include "engine/optics.h"
#include "engine/simulate.h"

namespace beams {
namespace {

void BM_SimulateTurn(benchmark::State& state) {
  const SceneDef scene = DefaultScene();
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  std::vector<Edge> edges;
  int64_t edge_count = 0;
  for (auto _ : state) {
    edges.clear();
    run.Step(scene.robots[0].pose, &done, &edges);
    edge_count += static_cast<int64_t>(edges.size());
    benchmark::DoNotOptimize(done.data());
    for (TurnRecord& rec : done) run.Recycle(std::move(rec));
    done.clear();
  }
  state.SetItemsProcessed(edge_count);
  state.counters["turns/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["edges/turn"] = static_cast<double>(edge_count) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimulateTurn);

void BM_DecodeWindow(benchmark::State& state) {
  // one window of the default scene (about 7 deg, 60 edges), decoded again and again.
  const SceneDef scene = DefaultScene();
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  std::vector<Edge> edges;
  run.Step(scene.robots[0].pose, &done, &edges);
  run.Finish(&done, &edges);
  const DecoderDef def = MakeDecoderDef(scene);
  std::vector<Edge> window;
  for (const Edge& e : edges) {
    if (!window.empty() && e.level == 1 && static_cast<double>(e.tick - window.back().tick) > def.timeout_ticks) break;
    window.push_back(e);
  }
  // the same window one turn later each time, so the decoder streams as in the firmware.
  Decoder decoder(def);
  std::vector<Detection> out;
  int64_t shift = 0;
  for (auto _ : state) {
    out.clear();
    shift += def.steps_per_turn;
    for (const Edge& e : window) decoder.Push(Edge{e.tick + shift, e.level}, &out);
    decoder.AdvanceTo(window.back().tick + shift + def.steps_per_turn / 2, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(window.size()));
}
BENCHMARK(BM_DecodeWindow);

void BM_SweepTurn(benchmark::State& state) {
  // the sweep alone (no decoding): how the turn's cost splits.
  const SceneDef scene = DefaultScene();
  Sweep sweep(scene, 0);
  std::vector<Edge> edges;
  std::vector<WindowTruth> truths;
  for (auto _ : state) {
    edges.clear();
    truths.clear();
    sweep.Turn(scene.robots[0].pose, &edges, &truths);
    benchmark::DoNotOptimize(edges.data());
  }
}
BENCHMARK(BM_SweepTurn);

// cost per edge against the number of beacons: N beacons with the first N codes of a family
// of 50 (distinct codes, the same code length whatever N), evenly around the robot at the
// distance of a 5.5 deg window (apart by 7.2 deg or more: no two windows merge), so every
// window looks alike and only the number of beacons and codes changes.
void BM_SimulateBeacons(benchmark::State& state) {
  SceneDef scene = DefaultScene();
  const int n = static_cast<int>(state.range(0));
  scene.sensor.code_family_size = 50;
  const BeaconDef model = scene.beacons.front();
  const double radius_m = DistanceForWindow_m(scene.sensor, model.power_w, DegToRad(5.5));
  const Eigen::Vector2d centre = scene.robots[0].pose.pos_m;
  scene.beacons.clear();
  for (int i = 0; i < n; ++i) {
    BeaconDef b = model;
    b.name = "B" + std::to_string(i + 1);
    b.code_index = i + 1;
    b.code = FamilyCode(i + 1, scene.sensor.code_family_size);
    const double a = kTwoPi * (i + 0.5) / n;
    b.pos_m = centre + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    scene.beacons.push_back(b);
  }
  RobotRun run(scene, 0);
  std::vector<TurnRecord> done;
  std::vector<Edge> edges;
  int64_t edge_count = 0, ok = 0, observed = 0;
  for (auto _ : state) {
    edges.clear();
    run.Step(scene.robots[0].pose, &done, &edges);
    edge_count += static_cast<int64_t>(edges.size());
    for (const TurnRecord& rec : done)
      for (const Observation& o : rec.observations) {
        ok += o.status == ObservationStatus::kOk ? 1 : 0;
        ++observed;
      }
    done.clear();
  }
  // seconds per edge (printed as e.g. 42.1n: ns).
  state.counters["s/edge"] =
      benchmark::Counter(static_cast<double>(edge_count), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["edges/turn"] = static_cast<double>(edge_count) / static_cast<double>(state.iterations());
  state.counters["ok"] = observed > 0 ? static_cast<double>(ok) / static_cast<double>(observed) : 0.0;
}
BENCHMARK(BM_SimulateBeacons)->Arg(3)->Arg(10)->Arg(25)->Arg(50);

}  // namespace
}  // namespace beams
