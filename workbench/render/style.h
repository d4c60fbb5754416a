// The look of every figure (docs/design.md "Rendering"): one font (VTK's
// embedded Arial, so no system font can change a pixel), fixed sizes in pixels, the ink
// and background colours, shared by the scene layers and the charts.
#pragma once

#include "workbench/render/rgb.h"

class vtkTextProperty;

namespace beams::render {

inline constexpr int kChartTitlePx = 22;
inline constexpr int kChartAxisTitlePx = 18;
inline constexpr int kChartTickPx = 15;
inline constexpr int kChartLegendPx = 15;
inline constexpr int kChartCaptionPx = 13;
inline constexpr int kChartRightMarginPx = 28;

inline constexpr Rgb kInk{0.10, 0.10, 0.12};
inline constexpr Rgb kMutedInk{0.35, 0.35, 0.38};
inline constexpr Rgb kPaper{1.0, 1.0, 1.0};

// Arial at `size_px`, left/bottom aligned, no shadow.
void SetFont(vtkTextProperty* prop, int size_px, Rgb colour, bool bold);

}  // namespace beams::render
