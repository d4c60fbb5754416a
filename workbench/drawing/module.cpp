// The drawing module's table of entry points (drawing.h), its one exported symbol.
#include "workbench/drawing/commands.h"
#include "workbench/render/chart.h"

namespace {

const beams::cli::DrawingModule kModule = [] {
  beams::cli::DrawingModule m;
  m.abi = beams::cli::kDrawingAbi;
  for (size_t k = 0; k < 3; ++k) m.sizes[k] = beams::cli::kDrawingSizes[k];
  m.render = &beams::cli::RunRender;
  m.render_image = &beams::cli::RenderImage;
  m.renderer_versions = &beams::cli::RendererVersionsOrThrow;
  m.render_png = &beams::cli::RenderPng;
  m.tune = &beams::cli::RunTune;
  m.chart_png = &beams::render::RenderChartPng;
  return m;
}();

}  // namespace

extern "C" __attribute__((visibility("default"))) const beams::cli::DrawingModule* beams_drawing_module() {
  return &kModule;
}
