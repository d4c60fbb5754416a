// BM_StudyWindow: one window of the Monte Carlo study (engine/study.h) — 1000 turns of one
// beacon through Sweep + Decoder with streamed statistics — for the ideal and the
// experiment-like receiver. The full `beams study table2` (4 codes x 100 windows x 1000 turns,
// both receivers) is timed by bench/time_study.sh (target <= 2 s wall on 2 cores).
#include <benchmark/benchmark.h>

#include "engine/study.h"
#include "engine/onboard/units.h"

namespace beams {
namespace {

void BM_StudyWindow(benchmark::State& state) {
  const bool ideal = state.range(0) == 0;
  const SensorDef sensor = ideal ? IdealSensor(SensorDef{}) : SensorDef{};
  const Code code = *NamedCode("C5");
  StudyOptions options;
  options.turns = 1000;
  int index = 0;
  for (auto _ : state) {
    const WindowStudy w = RunStudyWindow(sensor, code, DegToRad(4.5), index++, options);
    benchmark::DoNotOptimize(w.b.m2);
  }
  state.SetLabel(ideal ? "ideal receiver" : "experiment-like receiver");
  state.counters["turns/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * options.turns, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StudyWindow)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace beams
