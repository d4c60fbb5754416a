// The colour scale of the precision heatmap and its colour bar: viridis
// (perceptually uniform, readable in grey and by colour-blind people), linear or
// logarithmic between a low and a high value in mm; values beyond are clamped.
#pragma once

#include <vector>

#include "workbench/render/rgb.h"

namespace beams::render {

// viridis at t in [0, 1] (clamped).
Rgb MapColourAt(double t);
// the difference maps' diverging scale at t in [0, 1] (clamped): ColorBrewer's RdBu
// reversed, dark blue at 0, near-white at 0.5, dark red at 1 (readable by colour-blind
// people; blue is "lower", red "higher").
Rgb DivergingColourAt(double t);
// where v falls between lo and hi, in [0, 1].
double MapFraction(double v, double lo, double hi, bool log);
Rgb MapColour(double v, double lo, double hi, bool log);
// a readable range around [min, max] of the data: 1-2-5 bounds, log when they span more
// than a factor 20.
void ChooseMapRange(double data_min, double data_max, double* lo, double* hi, bool* log);
// a 1-2-5 number at or above v (up) or at or below it (down); v itself when not > 0.
double NiceNumber(double v, bool up);
// tick values inside [lo, hi]: 1-2-5 steps (log) or 4-8 even steps (linear).
std::vector<double> MapTicks(double lo, double hi, bool log);

}  // namespace beams::render
