#include "workbench/render/rgb.h"

namespace beams::render {

Rgb PaletteColour(int i) {
  // Okabe-Ito, readable by colour-blind people, on white.
  static const Rgb kPalette[8] = {{0.00, 0.45, 0.70}, {0.84, 0.37, 0.00}, {0.00, 0.62, 0.45}, {0.80, 0.47, 0.65},
                                  {0.90, 0.62, 0.00}, {0.34, 0.71, 0.91}, {0.20, 0.20, 0.20}, {0.94, 0.89, 0.26}};
  return kPalette[((i % 8) + 8) % 8];
}

}  // namespace beams::render
