// Snapshot comparison (docs/design.md "Snapshots"). VTK 9.1's default
// vtkRegressionTestImage threshold lets a changed label digit or a white sphere turned pink
// pass with error 0, so this metric is strict and simple: a pixel differs when any channel
// differs by more than `channel_threshold`, and two images differ when more than
// `max_differing_pixels` pixels differ or their sizes differ. Defaults 4/255 and 0 pixels:
// frames are bit-exact on one machine, the slack only absorbs rounding of another llvmpipe
// build. A changed digit (tens of pixels), a beacon moved by 5 mm (its disc and label move
// by >= 2 px) and a changed colour (more than 4/255 in a channel) all exceed them.
#pragma once

#include <string>

#include "workbench/render/image.h"

namespace beams::render {

struct CompareOptions {
  int channel_threshold = 4;     // max |a - b| per channel (0..255) that still counts as equal
  int max_differing_pixels = 0;  // more than this many differing pixels: different

  bool Validate(std::string* why) const;
};

struct CompareResult {
  bool same_size = false;
  bool same = false;              // the verdict
  long differing_pixels = 0;      // pixels with a channel difference above the threshold
  int max_channel_difference = 0; // largest |a - b| over all pixels and channels (0..255)
  double mean_abs_difference = 0; // mean |a - b| over all channels (0..255)
  int bbox_x0 = 0, bbox_y0 = 0, bbox_x1 = -1, bbox_y1 = -1;  // differing region (inclusive)

  // "same: 0 pixels differ by more than 4/255 in a channel (allowed 0); ..." and the like:
  // the verdict, then Metric.
  std::string Describe(const CompareOptions& options) const;
  // the figures behind the verdict: "0 pixels differ by more than 4/255 in a channel
  // (allowed 0); max channel difference 3, mean 0.0012", the differing region when any.
  std::string Metric(const CompareOptions& options) const;
};

CompareResult CompareImages(const RgbaImage& expected, const RgbaImage& actual, const CompareOptions& options);

// a diff image: the expected image faded to grey, differing pixels in red (brightness by
// the difference), the differing region framed in magenta.
RgbaImage DiffImage(const RgbaImage& expected, const RgbaImage& actual, const CompareOptions& options);

}  // namespace beams::render
