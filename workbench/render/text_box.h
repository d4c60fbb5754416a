// Where a text of an image ended up (docs/rendering.md "Layout"): its box in window pixels,
// from the bottom-left corner, so that tests and reports can check that nothing is cut.
#pragma once

#include <string>

namespace beams::render {

struct PlacedText {
  std::string text;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive box, window pixels from the bottom left
  bool moved = false;                  // shifted into its view from an edge it crossed
  bool clipped = false;                // larger than its view: cut by an edge
};

}  // namespace beams::render
