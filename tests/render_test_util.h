// Shared by the rendering suites: DISPLAY is removed before any test runs (every
// rendering test proves there is no X server involved; ctest also unsets it), plus small
// pixel helpers that read colours out of a frame.
#pragma once

#include <cstdlib>
#include <cstdint>
#include <string>

#include "workbench/render/image.h"

namespace beams::testing {

inline const bool kDisplayUnset = [] {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  return true;
}();

// number of pixels within `tol` (per channel) of the colour (r, g, b).
inline int CountColour(const render::RgbaImage& img, int r, int g, int b, int tol = 8) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.at(x, y);
      if (std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol) ++n;
    }
  return n;
}

}  // namespace beams::testing
