// A colour and the palette every figure draws its series and beacons in (docs/rendering.md).
// Plain values with no graphics library behind them: the charts, the scene layers, the
// colour scales and the command line all share them.
#pragma once

namespace beams::render {

// a colour, each channel in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

// the i-th colour of a fixed palette of 8 well-separated colours (Okabe-Ito; cycles).
Rgb PaletteColour(int i);

}  // namespace beams::render
