#include "workbench/render/chart.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContext2D.h>
#include <vtkContextActor.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "workbench/render/offscreen.h"
#include "workbench/render/style.h"

namespace beams::render {

namespace {

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
  }
  bool valid() const { return min <= max; }
};

// the automatic range of an axis: the data padded by 5 % (log axes: in decades).
Range Padded(Range r, bool log) {
  if (!r.valid()) return {0.0, 1.0};
  if (log) {
    double lo = std::log10(r.min), hi = std::log10(r.max);
    if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
    const double pad = 0.05 * (hi - lo);
    return {std::pow(10.0, lo - pad), std::pow(10.0, hi + pad)};
  }
  double span = r.max - r.min;
  if (span < 1e-12 * std::max(1.0, std::abs(r.max))) span = std::max(1.0, std::abs(r.max)) * 0.1;
  return {r.min - 0.05 * span, r.max + 0.05 * span};
}

vtkSmartPointer<vtkTable> XyTable(const std::vector<double>& xs, const std::vector<double>& ys) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> x, y;
  x->SetName("x");
  y->SetName("y");
  x->SetNumberOfValues(static_cast<vtkIdType>(xs.size()));
  y->SetNumberOfValues(static_cast<vtkIdType>(ys.size()));
  for (size_t i = 0; i < xs.size(); ++i) {
    x->SetValue(static_cast<vtkIdType>(i), xs[i]);
    y->SetValue(static_cast<vtkIdType>(i), ys[i]);
  }
  table->AddColumn(x);
  table->AddColumn(y);
  return table;
}

void StylePlot(vtkPlot* plot, const std::string& name, Rgb c, bool dashed, double width_px) {
  plot->SetColor(static_cast<unsigned char>(std::lround(c.r * 255)), static_cast<unsigned char>(std::lround(c.g * 255)),
                 static_cast<unsigned char>(std::lround(c.b * 255)), 255);
  plot->SetWidth(static_cast<float>(width_px));
  plot->GetPen()->SetLineType(dashed ? vtkPen::DASH_LINE : vtkPen::SOLID_LINE);
  plot->SetLabel(name);
  plot->SetLegendVisibility(!name.empty());
}

void StyleAxis(vtkAxis* axis, const std::string& title, const Range& r, bool log) {
  axis->SetTitle(title);
  SetFont(axis->GetTitleProperties(), kChartAxisTitlePx, kInk, true);
  SetFont(axis->GetLabelProperties(), kChartTickPx, kInk, false);
  axis->SetLogScale(log);
  axis->SetBehavior(vtkAxis::FIXED);
  axis->SetRange(r.min, r.max);
  axis->GetGridPen()->SetColor(215, 215, 215, 255);
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

bool ChartDef::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (size_t s = 0; s < series.size(); ++s) {
    const ChartSeries& c = series[s];
    const std::string where = "series[" + std::to_string(s) + "] \"" + c.name + "\"";
    if (c.xs.size() != c.ys.size())
      return fail(where + ": expected as many xs as ys, found " + std::to_string(c.xs.size()) + " and " +
                  std::to_string(c.ys.size()));
    if (c.xs.empty()) return fail(where + ": expected at least one point, found none");
    for (size_t i = 0; i < c.xs.size(); ++i) {
      if (!Finite(c.xs[i]) || !Finite(c.ys[i])) return fail(where + ": point " + std::to_string(i) + " is not finite");
      if (log_y && c.ys[i] <= 0) return fail(where + ": point " + std::to_string(i) + " has y <= 0 on a log axis");
    }
    if (!(c.width_px > 0)) return fail(where + ": expected width_px > 0");
  }
  for (const auto* lines : {&hlines, &vlines})
    for (const ChartLine& l : *lines)
      if (!Finite(l.value)) return fail("line \"" + l.name + "\": value is not finite");
  for (const ChartLine& l : hlines)
    if (log_y && l.value <= 0) return fail("line \"" + l.name + "\": y <= 0 on a log axis");
  for (const AxisRange* r : {&x_range, &y_range})
    if (r->fixed && !(r->min < r->max)) return fail("a fixed axis range needs min < max");
  if (log_y && y_range.fixed && y_range.min <= 0) return fail("a log y axis needs a range above 0");
  return true;
}

double ChartLayout::PixelY(double y) const {
  const double f = log_y ? (std::log10(y) - std::log10(y_min)) / (std::log10(y_max) - std::log10(y_min))
                         : (y - y_min) / (y_max - y_min);
  return axes.y0 + f * (axes.y1 - axes.y0);
}

bool RenderChart(const ChartDef& def, int width, int height, RgbaImage* image, std::string* why, ChartLayout* layout) {
  if (!def.Validate(why)) return false;
  OffscreenWindow off;
  if (!off.Init(width, height, why)) return false;

  // axis ranges: fixed, or the data and lines padded.
  Range xr, yr;
  for (const ChartSeries& s : def.series) {
    for (double x : s.xs) xr.Add(x);
    for (double y : s.ys) yr.Add(y);
  }
  for (const ChartLine& l : def.vlines) xr.Add(l.value);
  for (const ChartLine& l : def.hlines) yr.Add(l.value);
  xr = def.x_range.fixed ? Range{def.x_range.min, def.x_range.max} : Padded(xr, false);
  yr = def.y_range.fixed ? Range{def.y_range.min, def.y_range.max} : Padded(yr, def.log_y);

  // a context actor in our own renderer (a vtkContextView would first make an X window).
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(kPaper.r, kPaper.g, kPaper.b);
  off.window()->AddRenderer(renderer);
  vtkNew<vtkContextActor> context;
  renderer->AddActor(context);
  vtkNew<vtkChartXY> chart;
  context->GetScene()->AddItem(chart);
  chart->SetTitle(def.title);
  SetFont(chart->GetTitleProperties(), kChartTitlePx, kInk, true);
  StyleAxis(chart->GetAxis(vtkAxis::BOTTOM), def.x_label, xr, false);
  StyleAxis(chart->GetAxis(vtkAxis::LEFT), def.y_label, yr, def.log_y);
  bool entries = false;
  for (const ChartSeries& c : def.series) entries = entries || !c.name.empty();
  for (const auto* lines : {&def.hlines, &def.vlines})
    for (const ChartLine& l : *lines) entries = entries || !l.name.empty();
  const bool show_legend = def.legend && entries;
  chart->SetShowLegend(show_legend);
  vtkChartLegend* legend = chart->GetLegend();
  // under the x axis, centred, outside the plot area: the chart reserves its height.
  legend->SetInline(false);
  legend->SetHorizontalAlignment(vtkChartLegend::CENTER);
  legend->SetVerticalAlignment(vtkChartLegend::BOTTOM);
  legend->SetDragEnabled(false);
  SetFont(legend->GetLabelProperties(), kChartLegendPx, kInk, false);
  legend->GetBrush()->SetColor(255, 255, 255, 235);
  legend->GetPen()->SetColor(160, 160, 160, 255);

  for (const ChartSeries& s : def.series) {
    vtkPlot* plot = chart->AddPlot(s.line ? vtkChart::LINE : vtkChart::POINTS);
    plot->SetInputData(XyTable(s.xs, s.ys), 0, 1);
    StylePlot(plot, s.name, s.colour, s.dashed, s.width_px);
    if (auto* points = vtkPlotPoints::SafeDownCast(plot))
      points->SetMarkerStyle(s.markers || !s.line ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
  }
  // bound lines span the whole axis range.
  for (const ChartLine& l : def.hlines) {
    vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
    plot->SetInputData(XyTable({xr.min, xr.max}, {l.value, l.value}), 0, 1);
    StylePlot(plot, l.name, l.colour, l.dashed, l.width_px);
  }
  for (const ChartLine& l : def.vlines) {
    vtkPlot* plot = chart->AddPlot(vtkChart::LINE);
    plot->SetInputData(XyTable({l.value, l.value}, {yr.min, yr.max}), 0, 1);
    StylePlot(plot, l.name, l.colour, l.dashed, l.width_px);
  }
  // the chart leaves room on the right for the last tick label and at the bottom for the
  // caption.
  vtkNew<vtkTextActor> caption;
  float bottom = 0.0f;
  if (!def.caption.empty()) {
    caption->SetInput(def.caption.c_str());
    SetFont(caption->GetTextProperty(), kChartCaptionPx, kMutedInk, false);
    caption->SetPosition(8, 6);
    renderer->AddActor2D(caption);
    bottom = static_cast<float>(kChartCaptionPx + 10);
  }
  chart->SetAutoSize(false);
  chart->SetSize(vtkRectf(0.0f, bottom, static_cast<float>(width - kChartRightMarginPx),
                          static_cast<float>(height) - bottom - 6.0f));
  if (!off.Render(image, why)) return false;
  if (layout) {
    layout->axes = {static_cast<double>(chart->GetPoint1()[0]), static_cast<double>(chart->GetPoint1()[1]),
                    static_cast<double>(chart->GetPoint2()[0]), static_cast<double>(chart->GetPoint2()[1])};
    layout->legend = {};
    vtkContext2D* painter = context->GetScene()->GetLastPainter();
    if (show_legend && painter) {
      // the box in frame pixels (the rectangle is absolute, anchored at the legend's point).
      const vtkRectf r = legend->GetBoundingRect(painter);
      layout->legend = {r.GetX(), r.GetY(), r.GetX() + r.GetWidth(), r.GetY() + r.GetHeight()};
    }
    layout->x_min = xr.min;
    layout->x_max = xr.max;
    layout->y_min = yr.min;
    layout->y_max = yr.max;
    layout->log_y = def.log_y;
  }
  return true;
}

bool RenderChartPng(const ChartDef& chart, const std::string& path, int width, int height, std::string* why) {
  RgbaImage image;
  if (!RenderChart(chart, width, height, &image, why)) return false;
  return WritePng(path, image, why);
}

}  // namespace beams::render
