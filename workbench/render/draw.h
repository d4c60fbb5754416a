// Drawing helpers of the scene layer (internal to workbench/render): a View is one VTK
// renderer over a pixel rectangle of the window, with a parallel camera mapping table
// metres to pixels at a fixed scale, so marks can be sized in pixels and placed in metres.
// Lines, fills, discs, squares and text become VTK actors; colours are drawn unlit, exactly.
#pragma once

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "workbench/render/rgb.h"
#include "workbench/render/text_box.h"

namespace beams::render {

struct PixelRect {
  int x = 0;  // from the window's left
  int y = 0;  // from the window's bottom
  int w = 0;
  int h = 0;
};

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kBottom, kCentre, kTop };

struct TextStyle {
  int size_px = 14;
  Rgb colour{0.1, 0.1, 0.12};
  bool bold = false;
  HAlign h = HAlign::kLeft;
  VAlign v = VAlign::kBottom;
  Rgb background{1.0, 1.0, 1.0};
  double background_opacity = 0.0;  // > 0: a box behind the text
};

class View {
 public:
  // `rect` in window pixels; `centre_m` is shown at the rect's centre, `px_per_m` its scale.
  View(vtkRenderWindow* window, int window_w, int window_h, PixelRect rect, Eigen::Vector2d centre_m,
       double px_per_m, Rgb background);

  vtkRenderer* renderer() const { return renderer_; }
  const PixelRect& rect() const { return rect_; }
  double px_per_m() const { return px_per_m_; }
  double M(double px) const { return px / px_per_m_; }
  // viewport pixel (from the rect's lower-left corner) of a world point.
  Eigen::Vector2d ToPx(const Eigen::Vector2d& p_m) const;
  // the world rectangle shown.
  Eigen::Vector2d min_m() const;
  Eigen::Vector2d max_m() const;

  // a polyline (closed: back to the first point); dash_px > 0 draws dashes of that length.
  void Line(const std::vector<Eigen::Vector2d>& pts, Rgb c, double width_px, double z, double dash_px = 0.0,
            bool closed = false, double opacity = 1.0);
  // a filled convex polygon.
  void Fill(const std::vector<Eigen::Vector2d>& pts, Rgb c, double opacity, double z);
  void Disc(const Eigen::Vector2d& centre, double radius_m, Rgb c, double opacity, double z);
  void Circle(const Eigen::Vector2d& centre, double radius_m, Rgb c, double width_px, double z,
              double dash_px = 0.0);
  // squares of side `size_px` centred on each point, one actor.
  void Squares(const std::vector<Eigen::Vector2d>& pts, double size_px, Rgb c, double z);
  // filled axis-aligned cells (heatmap, colour bar): cell k spans [lo_k, hi_k], colour c_k.
  void Cells(const std::vector<Eigen::Vector2d>& lo, const std::vector<Eigen::Vector2d>& hi,
             const std::vector<Rgb>& colours, double z);
  // an image of nx x ny square cells of side cell_m, lower-left corner at origin_m, drawn
  // as a texture without interpolation; rgb holds 3 bytes per cell, row j = 0 first.
  void Image(const std::vector<uint8_t>& rgb, int nx, int ny, const Eigen::Vector2d& origin_m, double cell_m,
             double z);
  // text anchored at a world point, moved by (dx, dy) pixels.
  void Text(const std::string& text, const Eigen::Vector2d& at_m, const TextStyle& style, double dx_px = 0.0,
            double dy_px = 0.0);
  // text anchored at a viewport pixel. Text is measured and moved into the view when it
  // would cross an edge (text larger than the view is cut); text anchored outside the view
  // is not drawn.
  void TextPx(const std::string& text, double x_px, double y_px, const TextStyle& style);

  // where every text drawn is listed with its box (null: nowhere).
  void LogTexts(std::vector<PlacedText>* log) { texts_ = log; }

 private:
  vtkSmartPointer<vtkRenderer> renderer_;
  PixelRect rect_;
  Eigen::Vector2d centre_m_;
  double px_per_m_;
  std::vector<PlacedText>* texts_ = nullptr;
};

// the size in pixels (width, height) of a text in a style, as the view would draw it.
Eigen::Vector2i TextSize(const std::string& text, const TextStyle& style);

// points of a circle arc from a0 to a1 (radians, CCW), `n` segments.
std::vector<Eigen::Vector2d> Arc(const Eigen::Vector2d& centre, double radius_m, double a0, double a1, int n);

// the part of the segment a-b inside the box [lo, hi]: a + t (b - a) for t in [*t0, *t1]
// (0 <= t0 <= t1 <= 1); false when it misses the box.
bool ClipSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                 const Eigen::Vector2d& hi, double* t0, double* t1);

// the pieces of a polyline that lie inside the box [lo, hi]: dashes `on` long and `off`
// apart when on > 0 (the pattern starts at the first point and runs along the whole line,
// so clipping moves no dash), else solid runs. Clipped first: the work grows with the
// number of points and the length inside the box, never with the length outside it.
std::vector<std::vector<Eigen::Vector2d>> VisiblePieces(const std::vector<Eigen::Vector2d>& pts, double on, double off,
                                                        const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

}  // namespace beams::render
