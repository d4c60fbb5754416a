// BM_SimulateTurn and BM_DecodeWindow: the sweep + decoder (target >= 200 000
// turns/s on one core for the default scene with noise on); items are edges, so the
// report also gives the cost of one edge.
#include <benchmark/benchmark.h>

#include "engine/onboard_defs.h"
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

}  // namespace
}  // namespace beams
