// BM_RenderFrame: the default scene at 1280 x 854 with every layer and
// the heatmap, drawn by the off-screen path after a first warm-up frame (context, GLEW,
// shader compilation): actors built from the engine values, rendered by llvmpipe, read
// back to RGBA. Target <= 300 ms on the 2-core machine. BM_SceneFrame times the engine
// part the image needs (20 turns, pose estimates, the 1 cm precision map), done once per
// `beams render`. The whole process is timed in docs/rendering.md.
#include <benchmark/benchmark.h>

#include <cstdlib>

#include "engine/scene.h"
#include "workbench/render/scene_frame.h"
#include "workbench/render/scene_render.h"

namespace beams::render {
namespace {

SceneDef BenchScene() {
  ::unsetenv("DISPLAY");
  SceneLoadResult r = LoadScene(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json");
  return r.ok ? r.scene : DefaultScene();
}

FrameOptions BenchFrameOptions() {
  FrameOptions fo;
  fo.turns = 20;
  fo.precision_map = true;
  return fo;
}

void BM_RenderFrame(benchmark::State& state) {
  const SceneFrame frame = BuildSceneFrame(BenchScene(), BenchFrameOptions());
  RenderOptions ro;
  ro.width_px = 1280;
  ro.height_px = 854;
  ro.layers = LayerSet::All();
  SceneRenderer renderer;
  RgbaImage image;
  std::string why;
  if (!renderer.Render(frame, ro, &image, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  for (auto _ : state) {
    renderer.Render(frame, ro, &image, &why);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.SetLabel("1280x854, all layers + heatmap");
}
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_SceneFrame(benchmark::State& state) {
  const SceneDef scene = BenchScene();
  for (auto _ : state) {
    const SceneFrame frame = BuildSceneFrame(scene, BenchFrameOptions());
    benchmark::DoNotOptimize(frame.map.values_mm.data());
  }
  state.SetLabel("20 turns, estimates, 1 cm precision map");
}
BENCHMARK(BM_SceneFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace beams::render
