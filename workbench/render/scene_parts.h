// The pieces of the scene image that other figures of workbench/render reuse (internal to
// the scene layer): the image's pixel metrics, text wrapping, the table and heatmap layers,
// the scale bar, the legend and the colour bar, all drawn exactly as in a scene image
// (scene_render.cpp). The comparison figure (compare_render.h) is built from them.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "workbench/render/draw.h"
#include "workbench/render/scene_render.h"

namespace beams::render::parts {

inline constexpr Rgb kHall{0.925, 0.925, 0.918};
inline constexpr Rgb kTableFill{0.976, 0.965, 0.937};
inline constexpr Rgb kNoFix{0.62, 0.62, 0.62};
inline constexpr Rgb kPanel{0.97, 0.97, 0.97};
inline constexpr Rgb kFrameInk{0.30, 0.30, 0.33};

// a number in a printf format (engine/number_format.h).
std::string Fmt(const char* f, double v);

// the pixel sizes of one image: fonts and marks scale with the image, 1 at 1600 x 1100,
// more slowly than the image itself so that small images keep readable text (8 px at least).
struct Metrics {
  double s = 1.0;
  int title = 24, body = 15, small = 13, label = 14;
  int title_h = 64, caption_h = 54, pad = 14;
  double beacon_px = 8.0;
  explicit Metrics(int w, int h) {
    const double k = std::min(w / 1600.0, h / 1100.0);
    s = std::clamp(0.4 + 0.6 * k, 0.6, 1.6);
    auto px = [&](double v) { return static_cast<int>(std::lround(v * s)); };
    title = px(24);
    body = px(15);
    small = px(13);
    label = px(14);
    title_h = px(64);
    caption_h = px(54);
    pad = px(14);
    beacon_px = 8.0 * s;
  }
};

// `text` in lines no wider than `width_px` in `style`, existing line breaks kept: broken
// between fields ("   " separates the caption's) where it can, else between words; a word
// wider than that gets a line of its own.
std::string Wrap(const std::string& text, const TextStyle& style, double width_px);

// the title band (a bold title, the muted description wrapped beside it) and the caption
// band (muted, wrapped to the width) of an image: styles, wrapped texts and band heights.
struct Bands {
  std::string title, description, caption;
  TextStyle title_style, description_style, caption_style;
  double description_x = 0.0;  // where the description starts, px
  int title_h = 0, caption_h = 0;
};
Bands LayoutBands(const Metrics& m, int width_px, const std::string& title, const std::string& description,
                  const std::string& caption);
// the title at the top left, the description beside it, the caption at the bottom.
void DrawBands(View& page, const Metrics& m, int height_px, const Bands& b);

// what the layers of one view draw from.
struct Ctx {
  const SceneFrame& frame;
  const RenderOptions& options;
  const Metrics& m;
  double heat_lo = 0.0, heat_hi = 1.0;
  bool heat_log = false;
  bool heat_fixed = false;
  bool inset = false;  // drawing into an inset: no labels, thinner context
  int legend_px = 13;  // legend font (the small font, smaller when the panel is narrow)
};

// the table, its grid and (outside insets) its axis labels in m.
void DrawTable(View& v, const Ctx& c);
// the frame's precision map on the scale c.heat_lo .. c.heat_hi, no-fix cells kNoFix.
void DrawHeatmap(View& v, const Ctx& c);
// a metric scale bar in the view's lower-right corner.
void DrawScaleBar(View& v, const Ctx& c, Rgb ink);

// a horizontal colour bar: a bold title, the bar (colour_at(t), t in [0, 1] left to right),
// ticks (position t, label) under it and a muted note wrapped to its width; returns the y
// below it.
double DrawBar(View& page, const Ctx& c, double x, double y, double w, const std::string& title,
               const std::function<Rgb(double)>& colour_at, const std::vector<std::pair<double, std::string>>& ticks,
               const std::string& note);

}  // namespace beams::render::parts
