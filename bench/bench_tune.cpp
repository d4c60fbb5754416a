// BM_TuneDragFrame: from a drag event on a beacon's handle to the updated
// frame at 1024 x 683, heatmap included — the mouse move goes through the interactor and
// the handle widget, the session moves the beacon, the robots' turns and the (coarse,
// while dragging) precision map are recomputed, the scene is composed and rendered off
// screen and read back. Target <= 100 ms. BM_TuneReleaseFrame: the frame after the
// release, with the full map (the scene's grid, as `beams map`).
#include <benchmark/benchmark.h>

#include "workbench/render/image.h"
#include "workbench/tune/session.h"
#include "workbench/tune/tune_view.h"

namespace beams::tune {
namespace {

struct Bench {
  Session session;
  std::unique_ptr<TuneView> view;
  render::RgbaImage frame;
  bool ok = false;

  Bench() {
    std::string why;
    if (!session.Load(std::string(BEAMS_SOURCE_DIR) + "/scenes/eurobot.json", &why)) return;
    session.set_save_path("/dev/null");
    view = std::make_unique<TuneView>(&session);
    ok = view->Init(&why) && Draw();
  }
  bool Draw() {
    bool changed = false;
    std::string why;
    return view->Frame(&frame, &changed, &why);
  }
};

void BM_TuneDragFrame(benchmark::State& state) {
  Bench b;
  if (!b.ok) return state.SkipWithError("no off-screen context");
  // grab B3 (middle of the far short side) and drag it up and down the band.
  const Eigen::Vector2d start = b.session.scene().beacons[2].pos_m;
  const Eigen::Vector2d px = b.view->ToWindowPx(start);
  b.view->MouseMove(static_cast<int>(px.x()), static_cast<int>(px.y()));
  b.view->MouseButton(true, static_cast<int>(px.x()), static_cast<int>(px.y()));
  int k = 0;
  for (auto _ : state) {
    const Eigen::Vector2d to = b.view->ToWindowPx(start + Eigen::Vector2d(0.0, (k++ % 2 ? 0.2 : -0.2)));
    b.view->MouseMove(static_cast<int>(to.x()), static_cast<int>(to.y()));
    if (!b.Draw()) return state.SkipWithError("frame failed");
    benchmark::DoNotOptimize(b.frame.rgba.data());
  }
  b.view->MouseButton(false, static_cast<int>(px.x()), static_cast<int>(px.y()));
  state.counters["map_cell_mm"] = b.view->hud().cell_mm;
}
BENCHMARK(BM_TuneDragFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_TuneReleaseFrame(benchmark::State& state) {
  Bench b;
  if (!b.ok) return state.SkipWithError("no off-screen context");
  const Eigen::Vector2d start = b.session.scene().beacons[2].pos_m;
  int k = 0;
  for (auto _ : state) {
    // a whole drag step and its release: the frame after the release has the full map.
    const Eigen::Vector2d from = b.view->ToWindowPx(b.session.scene().beacons[2].pos_m);
    const Eigen::Vector2d to = b.view->ToWindowPx(start + Eigen::Vector2d(0.0, (k++ % 2 ? 0.2 : -0.2)));
    b.view->MouseMove(static_cast<int>(from.x()), static_cast<int>(from.y()));
    b.view->MouseButton(true, static_cast<int>(from.x()), static_cast<int>(from.y()));
    b.view->MouseMove(static_cast<int>(to.x()), static_cast<int>(to.y()));
    b.view->MouseButton(false, static_cast<int>(to.x()), static_cast<int>(to.y()));
    if (!b.Draw()) return state.SkipWithError("frame failed");
    benchmark::DoNotOptimize(b.frame.rgba.data());
  }
  state.counters["map_cell_mm"] = b.view->hud().cell_mm;
}
BENCHMARK(BM_TuneReleaseFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace
}  // namespace beams::tune
