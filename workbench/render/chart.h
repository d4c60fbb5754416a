// Line charts on the off-screen path (docs/design.md "Rendering": plots of the statistics study,
// Figures 14-18 of the paper): curves with axes, units, a legend and theoretical bound
// lines (e.g. the bound p0 * phi0^2 / 6 of eq. 22 as a horizontal line), rendered by VTK's
// charts into the same OSMesa context as the scenes, to PNG or to an RGBA frame.
// Plain value types: the caller fills a ChartDef, nothing of VTK shows here.
#pragma once

#include <string>
#include <vector>

#include "workbench/render/image.h"
#include "workbench/render/rgb.h"

namespace beams::render {

// one curve: points (xs[i], ys[i]) joined in order.
struct ChartSeries {
  std::string name;             // legend entry; "" keeps it out of the legend
  std::vector<double> xs;       // same length as ys, at least 1 point
  std::vector<double> ys;
  Rgb colour{0.12, 0.47, 0.71};
  bool dashed = false;          // dashed line (e.g. a theory curve)
  bool markers = false;         // a marker at each point
  bool line = true;             // false: markers only (a scatter)
  double width_px = 2.0;
};

// a horizontal (y = value) or vertical (x = value) line across the whole plot, e.g. a
// theoretical bound; its name goes into the legend.
struct ChartLine {
  std::string name;
  double value = 0.0;
  Rgb colour{0.8, 0.1, 0.1};
  bool dashed = true;
  double width_px = 2.0;
};

// an axis range; automatic (from the data and lines) unless set.
struct AxisRange {
  bool fixed = false;
  double min = 0.0;
  double max = 1.0;
};

struct ChartDef {
  std::string title;    // top line
  std::string x_label;  // with its unit, e.g. "angular window Phi_w (deg)"
  std::string y_label;  // e.g. "var(Phi_b) (deg^2)"
  std::vector<ChartSeries> series;
  std::vector<ChartLine> hlines;  // y = value
  std::vector<ChartLine> vlines;  // x = value
  AxisRange x_range;
  AxisRange y_range;
  bool log_y = false;             // logarithmic y axis (all y > 0)
  bool legend = true;
  std::string caption;            // optional small line under the plot (parameters, seed)

  // false and *why when a series has mismatched or empty xs/ys, a value is not finite, a
  // fixed range is empty, or log_y meets y <= 0.
  bool Validate(std::string* why) const;
};

// a rectangle in frame pixels, x right and y up from the lower-left corner (VTK's frame).
struct ChartRect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  bool Contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// where RenderChart put the axes and the legend: the legend sits under the x axis, outside
// the axes' rectangle, so it never covers a curve.
struct ChartLayout {
  ChartRect axes;      // the plot area: x_min..x_max by y_min..y_max
  ChartRect legend;    // the legend box (all 0 without a legend)
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;  // the axes' ranges
  bool log_y = false;

  // the pixel of a data point.
  double PixelX(double x) const { return axes.x0 + (x - x_min) / (x_max - x_min) * (axes.x1 - axes.x0); }
  double PixelY(double y) const;
};

// render the chart into an RGBA frame of width x height pixels (deterministic: no
// multisampling, fixed fonts), and its layout when asked. False and *why on failure
// (invalid def, no GL context).
bool RenderChart(const ChartDef& chart, int width, int height, RgbaImage* image, std::string* why,
                 ChartLayout* layout = nullptr);

// RenderChart + WritePng (atomic: a temporary file renamed over `path`).
bool RenderChartPng(const ChartDef& chart, const std::string& path, int width, int height, std::string* why);

}  // namespace beams::render
