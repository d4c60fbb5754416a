// BM_TrackMatch: the whole 90 s match of scenes/match.json (901 turns x 4 robots, a shiny
// border, an IR source): sweeps, decoders, odometry, the three positioning methods and the
// EKF, on one core (BM_TrackMatch/1) and with the robots on two threads (/2, real time).
// Target: <= 1 s per match.
#include <benchmark/benchmark.h>

#include <string>

#include "engine/track.h"

namespace beams {
namespace {

void BM_TrackMatch(benchmark::State& state) {
  const SceneLoadResult l = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/match.json");
  if (!l.ok) {
    state.SkipWithError(l.message.c_str());
    return;
  }
  TrackOptions options;
  options.keep_turns = false;
  options.threads = static_cast<int>(state.range(0));
  int64_t turns = 0;
  for (auto _ : state) {
    const TrackResult r = Track(l.scene, options);
    benchmark::DoNotOptimize(r.all.methods[0].rms_position_m);
    turns += r.all.turns;
  }
  state.counters["robot_turns/s"] = benchmark::Counter(static_cast<double>(turns), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrackMatch)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace beams
