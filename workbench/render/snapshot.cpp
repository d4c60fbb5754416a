#include "workbench/render/snapshot.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace beams::render {

namespace {

int ChannelDiff(const uint8_t* a, const uint8_t* b) {
  int d = 0;
  for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

}  // namespace

bool CompareOptions::Validate(std::string* why) const {
  if (channel_threshold < 0 || channel_threshold > 254) {
    if (why) *why = "channel threshold: expected 0..254, found " + std::to_string(channel_threshold);
    return false;
  }
  if (max_differing_pixels < 0) {
    if (why) *why = "max differing pixels: expected >= 0, found " + std::to_string(max_differing_pixels);
    return false;
  }
  return true;
}

CompareResult CompareImages(const RgbaImage& a, const RgbaImage& b, const CompareOptions& options) {
  CompareResult r;
  r.same_size = a.width == b.width && a.height == b.height && !a.empty();
  if (!r.same_size) return r;
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const uint8_t *pa = a.at(x, y), *pb = b.at(x, y);
      for (int k = 0; k < 4; ++k) sum += std::abs(pa[k] - pb[k]);
      const int d = ChannelDiff(pa, pb);
      r.max_channel_difference = std::max(r.max_channel_difference, d);
      if (d <= options.channel_threshold) continue;
      if (r.differing_pixels == 0) r.bbox_x0 = r.bbox_x1 = x, r.bbox_y0 = r.bbox_y1 = y;
      ++r.differing_pixels;
      r.bbox_x0 = std::min(r.bbox_x0, x);
      r.bbox_x1 = std::max(r.bbox_x1, x);
      r.bbox_y0 = std::min(r.bbox_y0, y);
      r.bbox_y1 = std::max(r.bbox_y1, y);
    }
  r.mean_abs_difference = sum / (4.0 * a.width * a.height);
  r.same = r.differing_pixels <= options.max_differing_pixels;
  return r;
}

std::string CompareResult::Describe(const CompareOptions& o) const {
  return std::string(same ? "same" : "different") + ": " + Metric(o);
}

std::string CompareResult::Metric(const CompareOptions& o) const {
  char buf[320];
  if (!same_size) return "the images differ in size";
  std::snprintf(buf, sizeof buf,
                "%ld pixels differ by more than %d/255 in a channel (allowed %d); max channel difference %d, mean %.4f",
                differing_pixels, o.channel_threshold, o.max_differing_pixels, max_channel_difference,
                mean_abs_difference);
  std::string s = buf;
  if (differing_pixels > 0) {
    std::snprintf(buf, sizeof buf, "; differing region x %d..%d, y %d..%d (top row 0)", bbox_x0, bbox_x1, bbox_y0, bbox_y1);
    s += buf;
  }
  return s;
}

RgbaImage DiffImage(const RgbaImage& a, const RgbaImage& b, const CompareOptions& options) {
  RgbaImage out;
  out.width = std::max(a.width, b.width);
  out.height = std::max(a.height, b.height);
  out.rgba.assign(static_cast<size_t>(out.width) * out.height * 4, 255);
  const CompareResult r = CompareImages(a, b, options);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      uint8_t* p = out.at(x, y);
      const bool in_a = x < a.width && y < a.height, in_b = x < b.width && y < b.height;
      if (!in_a || !in_b) {
        p[0] = 255, p[1] = 0, p[2] = 255;  // outside one of them: magenta
        continue;
      }
      const uint8_t *pa = a.at(x, y), *pb = b.at(x, y);
      const int grey = (pa[0] * 3 + pa[1] * 6 + pa[2]) / 10;
      const int faded = 200 + grey * 55 / 255;
      const int d = ChannelDiff(pa, pb);
      if (d > options.channel_threshold) {
        p[0] = 255, p[1] = static_cast<uint8_t>(std::max(0, 160 - d)), p[2] = 0;
      } else {
        p[0] = p[1] = p[2] = static_cast<uint8_t>(faded);
      }
      p[3] = 255;
    }
  // frame the differing region, 2 px out.
  if (r.same_size && r.differing_pixels > 0) {
    const int x0 = std::max(0, r.bbox_x0 - 3), x1 = std::min(out.width - 1, r.bbox_x1 + 3);
    const int y0 = std::max(0, r.bbox_y0 - 3), y1 = std::min(out.height - 1, r.bbox_y1 + 3);
    auto mark = [&](int x, int y) {
      uint8_t* p = out.at(x, y);
      p[0] = 255, p[1] = 0, p[2] = 255, p[3] = 255;
    };
    for (int x = x0; x <= x1; ++x) mark(x, y0), mark(x, y1);
    for (int y = y0; y <= y1; ++y) mark(x0, y), mark(x1, y);
  }
  return out;
}

}  // namespace beams::render
