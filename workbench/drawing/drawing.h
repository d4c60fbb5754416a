// The drawing module (docs/rendering.md "The drawing module"): everything that draws —
// `beams render`, `beams tune`, the study's charts, the snapshot suite — runs in
// libbeams_draw.so, a shared module that `beams` opens with dlopen the first time a command
// needs it. Commands that draw nothing never load VTK, SDL, GL or OSMesa.
//
// This header is the whole interface between the two sides: the parsed options of each
// drawing command as plain structs, and the module's table of entry points. `beams` parses
// the command line (so --help and usage errors need no module), then calls through the
// table; the module reports errors by throwing the InputError / RuntimeFailure of
// cli_common.h, whose functions (atomic files, progress, scene loading) it takes from the
// `beams` executable, which exports the beams::cli namespace for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "workbench/render/chart.h"
#include "workbench/render/image.h"

namespace beams::cli {

// `beams render` (cmd_render.cpp).
struct RenderCommand {
  std::string scene_path;
  std::string out_path;
  std::string size;  // "WIDTHxHEIGHT", empty: the scene's
  std::vector<std::string> layers;
  std::optional<int> turns;
  std::optional<uint64_t> seed;
  std::optional<double> time_s;  // the instant drawn (robots on trajectories)
  std::string frames_dir;        // a numbered frame sequence of the run
  double fps = 2.0;
  std::string heatmap_range;     // "MIN_MM,MAX_MM", empty: the scene's, else from each map
  bool transparent = false;      // leave the background transparent
  std::string compare_path;      // a second scene: both placements and their difference
  bool quiet = false;            // no "wrote" line on stdout (a caller that reports itself)
};

// the window sizes `beams tune` accepts (the same as workbench/tune/script.h, checked there).
inline constexpr int kTuneMinWidthPx = 800;
inline constexpr int kTuneMinHeightPx = 560;
inline constexpr int kTuneMaxPx = 4096;

// `beams tune` (cmd_tune.cpp).
struct TuneCommand {
  std::string scene_path;
  bool headless = false;
  std::string script_path;
  std::string out_dir;
  std::string save_as;
  int width_px = 1024;
  int height_px = 683;
};

// the module's entry points; each returns the command's exit code or throws.
struct DrawingModule {
  // kDrawingAbi and the sizes of the structs above, as the module was built.
  int abi = 0;
  size_t sizes[3] = {0, 0, 0};
  int (*render)(const RenderCommand&) = nullptr;
  // the image `render` would write for a scene (no frames, no comparison), in memory.
  void (*render_image)(const RenderCommand&, render::RgbaImage* image) = nullptr;
  // render::RendererVersions: what turns scenes into pixels, one "name version" a line.
  std::string (*renderer_versions)() = nullptr;
  // `beams render`'s single image as PNG bytes in *png, no file and no message (out_path and
  // frames_dir unused; the Python module's beams.render).
  int (*render_png)(const RenderCommand&, std::string* png) = nullptr;
  int (*tune)(const TuneCommand&) = nullptr;
  // a chart to PNG, atomically (render::RenderChartPng).
  bool (*chart_png)(const render::ChartDef&, const std::string& path, int width_px, int height_px,
                    std::string* why) = nullptr;
};

// raised whenever an entry point or one of the structs above changes.
inline constexpr int kDrawingAbi = 3;
inline constexpr size_t kDrawingSizes[3] = {sizeof(RenderCommand), sizeof(TuneCommand), sizeof(render::ChartDef)};

// the module, opened on first use: $BEAMS_DRAWING_MODULE if set, else libbeams_draw.so next
// to the `beams` executable (the build tree), else in its installed place relative to it
// (../lib/beams/ under the install prefix). Throws RuntimeFailure naming every place tried.
const DrawingModule& Drawing();
// a host other than `beams` (the Python module) names the files to try instead of the
// executable's places, before its first Drawing(); $BEAMS_DRAWING_MODULE still comes first.
void SetDrawingModuleCandidates(std::vector<std::string> paths);

}  // namespace beams::cli

// the one symbol the module exports besides the GLX shim (workbench/drawing/module.cpp).
extern "C" const beams::cli::DrawingModule* beams_drawing_module();
