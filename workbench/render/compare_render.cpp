#include "workbench/render/compare_render.h"

#include <vtkGenericOpenGLRenderWindow.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "workbench/render/colour_map.h"
#include "workbench/render/offscreen.h"
#include "workbench/render/rgb.h"
#include "workbench/render/scene_parts.h"
#include "workbench/render/style.h"

namespace beams::render {

namespace {

using Eigen::Vector2d;
using namespace parts;

// depths as in the scene image: table 0, map 0.001, grid 0.002, border 0.003, beacons 0.009.
constexpr double kZMap = 0.001, kZBeacon = 0.009;

// the colours of cells where only one map has a fix: stripes of the no-fix grey and the
// end of the difference scale that side stands for (B only: B is better there).
const Rgb kBOnlyStripe = DivergingColourAt(0.0);
const Rgb kAOnlyStripe = DivergingColourAt(1.0);

// diagonal stripes, one third coloured, 12 px apart at the default size.
bool Striped(double x_px, double y_px, double s) {
  return static_cast<long>(std::floor((x_px + y_px) / (4.0 * s))) % 3 == 0;
}

uint8_t Byte(double ch) { return static_cast<uint8_t>(std::lround(std::clamp(ch, 0.0, 1.0) * 255.0)); }

// the difference map into a view: cells with a fix in both on the diverging scale, the
// others grey (neither) or striped (one only).
void DrawDifference(View& v, const DifferenceMap& d, double limit_mm, double s) {
  std::vector<uint8_t> rgb;
  rgb.reserve(static_cast<size_t>(d.nx) * d.ny * 3);
  for (int j = 0; j < d.ny; ++j)
    for (int i = 0; i < d.nx; ++i) {
      const size_t k = static_cast<size_t>(j) * d.nx + i;
      const Vector2d px = v.ToPx(d.origin_m + d.cell_m * Vector2d(i + 0.5, j + 0.5));
      Rgb col = kNoFix;
      switch (d.cells[k]) {
        case kFixBoth: col = DivergingColourAt(0.5 + 0.5 * d.values_mm[k] / limit_mm); break;
        case kFixBOnly: col = Striped(px.x(), px.y(), s) ? kBOnlyStripe : kNoFix; break;
        case kFixAOnly: col = Striped(px.x(), px.y(), s) ? kAOnlyStripe : kNoFix; break;
        default: break;
      }
      for (double ch : {col.r, col.g, col.b}) rgb.push_back(Byte(ch));
    }
  v.Image(rgb, d.nx, d.ny, d.origin_m, d.cell_m, kZMap);
}

// a beacon: a disc in its palette colour (ring: only its outline) and its name.
void DrawBeaconMark(View& v, const Ctx& c, const BeaconDef& b, int index, bool ring, const Vector2d& table_centre) {
  const double r = v.M(c.m.beacon_px);
  const Rgb colour = PaletteColour(index);
  if (ring) {
    v.Circle(b.pos_m, r * 1.15, kInk, 4.0 * c.m.s, kZBeacon);
    v.Circle(b.pos_m, r * 1.15, colour, 2.0 * c.m.s, kZBeacon + 0.0001);
    return;
  }
  v.Disc(b.pos_m, r * 1.3, kInk, 1.0, kZBeacon + 0.0002);
  v.Disc(b.pos_m, r, colour, 1.0, kZBeacon + 0.0003);
  Vector2d u = b.pos_m - table_centre;
  u = u.norm() > 1e-9 ? u.normalized() : Vector2d(0, 1);
  TextStyle ts;
  ts.size_px = c.m.small;
  ts.bold = true;
  ts.h = u.x() > 0.35 ? HAlign::kLeft : u.x() < -0.35 ? HAlign::kRight : HAlign::kCentre;
  ts.v = u.y() > 0.35 ? VAlign::kBottom : u.y() < -0.35 ? VAlign::kTop : VAlign::kCentre;
  ts.background_opacity = 0.7;
  ts.background = kHall;
  const double off = 11 * c.m.s;
  v.Text(b.name, b.pos_m, ts, ts.h == HAlign::kLeft ? off : ts.h == HAlign::kRight ? -off : 0.0,
         ts.v == VAlign::kBottom ? off : ts.v == VAlign::kTop ? -off : 0.0);
}

std::string MapSummary(const PrecisionMap& map) {
  const PrecisionSummary& sum = map.summary;
  return "mean " + Fmt("%.2f", sum.mean_mm) + " mm, 95 % " + Fmt("%.2f", sum.p95_mm) + " mm, max " +
         Fmt("%.1f", sum.max_mm) + " mm, " + Fmt("%.0f", 100.0 * sum.share_under_threshold) + " % under " +
         Fmt("%g", sum.threshold_mm) + " mm";
}

// a swatch of the legend rows under the bars.
enum class Swatch { kGrey, kBOnly, kAOnly };

void DrawSwatch(View& page, Swatch kind, double x, double y, double w, double h, double s) {
  page.Fill({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, kNoFix, 1.0, 0.5);
  if (kind != Swatch::kGrey) {
    const Rgb stripe = kind == Swatch::kBOnly ? kBOnlyStripe : kAOnlyStripe;
    // diagonal stripes as in the map, one-pixel cells.
    std::vector<Vector2d> lo, hi;
    std::vector<Rgb> col;
    for (double py = 0.0; py < h; py += 1.0)
      for (double px = 0.0; px < w; px += 1.0)
        if (Striped(px, py, s)) {
          lo.push_back({x + px, y + py});
          hi.push_back({x + px + 1.0, y + py + 1.0});
          col.push_back(stripe);
        }
    page.Cells(lo, hi, col, 0.55);
  }
  page.Line({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, kMutedInk, 1.0, 0.6, 0.0, true);
}

}  // namespace

bool DifferenceOf(const PrecisionMap& a, const PrecisionMap& b, DifferenceMap* out, std::string* why) {
  if (a.nx != b.nx || a.ny != b.ny || std::abs(a.cell_m - b.cell_m) > 1e-12 || (a.origin_m - b.origin_m).norm() > 1e-12) {
    if (why)
      *why = "expected the same map grid in both scenes (table size and positioning.grid_mm), found " +
             Fmt("%.3f", a.nx * a.cell_m) + " m x " + Fmt("%.3f", a.ny * a.cell_m) + " m in " + Fmt("%g", a.cell_m * 1e3) +
             " mm cells against " + Fmt("%.3f", b.nx * b.cell_m) + " m x " + Fmt("%.3f", b.ny * b.cell_m) + " m in " +
             Fmt("%g", b.cell_m * 1e3) + " mm cells";
    return false;
  }
  DifferenceMap d;
  d.origin_m = a.origin_m;
  d.cell_m = a.cell_m;
  d.nx = a.nx;
  d.ny = a.ny;
  const size_t n = a.values_mm.size();
  d.values_mm.assign(n, std::numeric_limits<double>::quiet_NaN());
  d.cells.assign(n, kFixNeither);
  std::vector<double> abs_mm;
  double sum = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const bool fa = std::isfinite(a.values_mm[k]), fb = std::isfinite(b.values_mm[k]);
    d.cells[k] = static_cast<uint8_t>((fa ? kFixAOnly : 0) | (fb ? kFixBOnly : 0));
    if (!(fa && fb)) {
      (fa ? d.a_only : fb ? d.b_only : d.neither) += 1;
      continue;
    }
    ++d.both;
    const double v = b.values_mm[k] - a.values_mm[k];
    d.values_mm[k] = v;
    d.lower += v < 0.0;
    d.higher += v > 0.0;
    sum += v;
    abs_mm.push_back(std::abs(v));
  }
  d.mean_mm = d.p95_abs_mm = std::numeric_limits<double>::quiet_NaN();
  if (!abs_mm.empty()) {
    d.mean_mm = sum / static_cast<double>(abs_mm.size());
    const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(abs_mm.size()))) - 1;
    std::nth_element(abs_mm.begin(), abs_mm.begin() + static_cast<std::ptrdiff_t>(rank), abs_mm.end());
    d.p95_abs_mm = abs_mm[rank];
  }
  *out = std::move(d);
  return true;
}

double DifferenceLimit_mm(const DifferenceMap& d) {
  return d.p95_abs_mm > 0.0 ? NiceNumber(d.p95_abs_mm, true) : 1.0;
}

bool RenderComparison(const SceneFrame& a, const SceneFrame& b, const std::string& a_label, const std::string& b_label,
                      const RenderOptions& options, RgbaImage* image, std::string* why, ComparisonStats* stats) {
  if (!options.Validate(why)) return false;
  if (!a.has_map || !b.has_map) {
    if (why) *why = "the comparison needs the precision maps of both scenes";
    return false;
  }
  DifferenceMap diff;
  if (!DifferenceOf(a.map, b.map, &diff, why)) return false;
  const HeatScale scale = ChooseHeatScale({&a.map, &b.map}, options.heatmap_range);
  const double limit = DifferenceLimit_mm(diff);

  const int W = options.width_px, H = options.height_px;
  OffscreenWindow window;
  if (!window.Init(W, H, why)) return false;
  vtkGenericOpenGLRenderWindow* win = window.window();
  const Metrics m(W, H);
  RenderOptions ro = options;
  ro.layers = LayerSet().set(Layer::kTable).set(Layer::kHeatmap).set(Layer::kBeacons);
  // the difference view shows the beacons of both: its axis labels keep clear of all.
  SceneFrame both = b;
  both.scene.beacons.insert(both.scene.beacons.end(), a.scene.beacons.begin(), a.scene.beacons.end());
  Ctx ca{a, ro, m}, cb{b, ro, m}, cd{both, ro, m};
  for (Ctx* c : {&ca, &cb, &cd}) {
    c->heat_lo = scale.lo_mm;
    c->heat_hi = scale.hi_mm;
    c->heat_log = scale.log;
    c->heat_fixed = scale.fixed;
    c->legend_px = m.small;
  }
  std::vector<PlacedText> texts;

  // title band: what is compared; caption band: the scenes and the maps' cells.
  auto scene_line = [](const char* which, const SceneDef& s) {
    return std::string(which) + " scene " + s.name + ", " + std::to_string(s.beacons.size()) + " beacons";
  };
  const Bands bands = LayoutBands(
      m, W, "Placements compared",
      "A = " + a_label + ", B = " + b_label + ": the 1-sigma position error of both on one scale, and B - A",
      scene_line("A", a.scene) + "   " + scene_line("B", b.scene) + "   maps: 1-sigma semi-major axis of the predicted "
          "position error in " + Fmt("%g", a.map.cell_m * 1e3) + " mm cells (docs/rendering.md)");
  const int title_h = bands.title_h, caption_h = bands.caption_h;
  View page(win, W, H, {0, 0, W, H}, {0.5 * W, 0.5 * H}, 1.0, kPaper);
  page.LogTexts(&texts);
  DrawBands(page, m, H, bands);

  // four cells: A | B over B - A | colour bars.
  const int col_w = W / 2, row_h = (H - title_h - caption_h) / 2;
  const int x_left = 0, x_right = col_w, y_top = caption_h + row_h, y_bottom = caption_h;
  TextStyle head;
  head.size_px = m.body;
  head.bold = true;
  head.v = VAlign::kTop;
  TextStyle sub;
  sub.size_px = m.small;
  sub.colour = kMutedInk;
  sub.v = VAlign::kTop;
  const double text_w = col_w - 2.0 * m.pad;
  const std::string heads[3] = {Wrap("A: " + a_label, head, text_w), Wrap("B: " + b_label, head, text_w),
                                Wrap("B - A: " + b_label + " minus " + a_label, head, text_w)};
  const std::string subs[3] = {
      Wrap(MapSummary(a.map), sub, text_w), Wrap(MapSummary(b.map), sub, text_w),
      Wrap("B lower in " + Fmt("%.0f", diff.both ? 100.0 * diff.lower / diff.both : 0.0) + " % of the cells where both fix, higher in " +
               Fmt("%.0f", diff.both ? 100.0 * diff.higher / diff.both : 0.0) + " %; B's beacons as discs, A's as rings",
           sub, text_w)};
  double header_h = 0.0;
  for (int k = 0; k < 3; ++k)
    header_h = std::max(header_h, TextSize(heads[k], head).y() + TextSize(subs[k], sub).y() + 14 * m.s);

  // one table scale for the three views: the tables and every beacon of both scenes.
  Vector2d lo{0, 0}, hi{a.scene.table.width_m, a.scene.table.height_m};
  for (const SceneFrame* f : {&a, &b}) {
    hi = hi.cwiseMax(Vector2d(f->scene.table.width_m, f->scene.table.height_m));
    for (const BeaconDef& bd : f->scene.beacons) lo = lo.cwiseMin(bd.pos_m), hi = hi.cwiseMax(bd.pos_m);
  }
  const int view_h = static_cast<int>(row_h - header_h);
  const double mx = std::min(58 * m.s, 0.2 * col_w), my = std::min(26 * m.s, 0.2 * view_h);
  const Vector2d ext = (hi - lo).cwiseMax(1e-3);
  const double ppm = std::min((col_w - 2 * mx) / ext.x(), (view_h - 2 * my) / ext.y());
  const PixelRect rects[3] = {{x_left, y_top, col_w, view_h}, {x_right, y_top, col_w, view_h}, {x_left, y_bottom, col_w, view_h}};
  const Vector2d centre = 0.5 * (lo + hi);
  const Vector2d table_centre{0.5 * a.scene.table.width_m, 0.5 * a.scene.table.height_m};
  for (int k = 0; k < 3; ++k) {
    const PixelRect& r = rects[k];
    const double top = r.y + row_h - 6 * m.s;
    page.TextPx(heads[k], r.x + m.pad, top, head);
    page.TextPx(subs[k], r.x + m.pad, top - TextSize(heads[k], head).y() - 4 * m.s, sub);
    View v(win, W, H, r, centre, ppm, kHall);
    v.LogTexts(&texts);
    const Ctx& own = k == 0 ? ca : cb;
    DrawTable(v, k == 2 ? cd : own);
    if (k < 2) DrawHeatmap(v, own);
    else DrawDifference(v, diff, limit, m.s);
    if (k == 2)
      for (size_t i = 0; i < a.scene.beacons.size(); ++i)
        DrawBeaconMark(v, ca, a.scene.beacons[i], static_cast<int>(i), true, table_centre);
    const SceneDef& s = k == 0 ? a.scene : b.scene;
    for (size_t i = 0; i < s.beacons.size(); ++i) DrawBeaconMark(v, own, s.beacons[i], static_cast<int>(i), false, table_centre);
  }

  // the bottom-right cell: the maps' colour bar and the difference's, each with its key.
  const double px0 = x_right, x = px0 + m.pad, w = col_w - 2.0 * m.pad;
  page.Fill({{px0, double(y_bottom)}, {double(W), double(y_bottom)}, {double(W), double(y_top)}, {px0, double(y_top)}}, kPanel,
            1.0, 0.1);
  double y = y_top - m.pad;
  std::vector<std::pair<double, std::string>> ticks;
  for (double t : MapTicks(scale.lo_mm, scale.hi_mm, scale.log))
    ticks.emplace_back(MapFraction(t, scale.lo_mm, scale.hi_mm, scale.log), Fmt("%g", t));
  const std::string range = Fmt("%g", scale.lo_mm) + "-" + Fmt("%g", scale.hi_mm) + " mm";
  const std::string scale_note =
      (scale.fixed ? "fixed scale " + range : "one scale for A and B, from both maps: " + range + ", saturating at " +
                                                  Fmt("%g", scale.hi_mm) + " mm") +
      (scale.log ? ", logarithmic" : "");
  y = DrawBar(page, ca, x, y, w, "1-sigma position error of A and B (mm)", MapColourAt, ticks, scale_note);
  ticks.clear();
  for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const double v = (2.0 * f - 1.0) * limit;
    ticks.emplace_back(f, v > 0 ? "+" + Fmt("%g", v) : Fmt("%g", v));
  }
  const std::string diff_note = "blue: B lower (better), red: B higher (worse); clamped at \u00b1" + Fmt("%g", limit) +
                                " mm\nmean B - A " + Fmt("%+.2f", diff.mean_mm) + " mm over the cells where both fix";
  y = DrawBar(page, ca, x, y, w, "difference B - A (mm)", DivergingColourAt, ticks, diff_note);

  // the key of the cells outside both colour scales.
  TextStyle key;
  key.size_px = m.small;
  key.v = VAlign::kCentre;
  const double sw = 28 * m.s, sh = 14 * m.s, row = std::max(22 * m.s, 1.25 * m.small);
  const std::pair<Swatch, std::string> rows[3] = {
      {Swatch::kGrey, "no fix (< 3 beacons, singular); in B - A: in neither"},
      {Swatch::kBOnly, "B - A: a fix in B only (" + std::to_string(diff.b_only) + " cells)"},
      {Swatch::kAOnly, "B - A: a fix in A only (" + std::to_string(diff.a_only) + " cells)"}};
  for (const auto& [kind, text] : rows) {
    const double cy = y - 0.5 * row;
    DrawSwatch(page, kind, x, cy - 0.5 * sh, sw, sh, m.s);
    page.TextPx(Wrap(text, key, w - sw - 10 * m.s), x + sw + 10 * m.s, cy, key);
    y -= row;
  }

  if (!window.Render(image, why)) return false;
  if (!options.transparent) MakeOpaque(image);
  if (stats) {
    stats->scale = scale;
    stats->difference_limit_mm = limit;
    stats->difference = std::move(diff);
    for (int k = 0; k < 3; ++k) stats->views[k] = rects[k];
    stats->px_per_m = ppm;
    stats->centre_m = centre;
    stats->texts = std::move(texts);
  }
  return true;
}

}  // namespace beams::render
