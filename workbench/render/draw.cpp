#include "workbench/render/draw.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
#include <vtkRenderStepsPass.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCellData.h>
#include <vtkImageData.h>
#include <vtkImageProperty.h>
#include <vtkImageSlice.h>
#include <vtkImageSliceMapper.h>

#include <cmath>

#include "workbench/render/style.h"

namespace beams::render {

namespace {

unsigned char Byte(double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

// an unlit actor over the poly data.
vtkSmartPointer<vtkActor> Unlit(vtkPolyData* poly, Rgb c, double opacity, double width_px) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* p = actor->GetProperty();
  p->SetColor(c.r, c.g, c.b);
  p->SetOpacity(opacity);
  p->LightingOff();
  p->SetLineWidth(static_cast<float>(width_px));
  return actor;
}

// Arial at the style's size, colour, alignment and background.
void ApplyStyle(vtkTextProperty* p, const TextStyle& style) {
  SetFont(p, style.size_px, style.colour, style.bold);
  switch (style.h) {
    case HAlign::kLeft: p->SetJustificationToLeft(); break;
    case HAlign::kCentre: p->SetJustificationToCentered(); break;
    case HAlign::kRight: p->SetJustificationToRight(); break;
  }
  switch (style.v) {
    case VAlign::kBottom: p->SetVerticalJustificationToBottom(); break;
    case VAlign::kCentre: p->SetVerticalJustificationToCentered(); break;
    case VAlign::kTop: p->SetVerticalJustificationToTop(); break;
  }
  if (style.background_opacity > 0.0) {
    p->SetBackgroundColor(style.background.r, style.background.g, style.background.b);
    p->SetBackgroundOpacity(style.background_opacity);
  }
}

// the text's box {x0, x1, y0, y1} in pixels from its anchor (FreeType metrics, 72 dpi as
// the render window draws); false when it cannot be measured.
bool TextBox(vtkTextProperty* p, const std::string& text, int box[4]) {
  return vtkTextRenderer::GetInstance()->GetBoundingBox(p, text, box, 72);
}

vtkSmartPointer<vtkPoints> Points(const std::vector<Eigen::Vector2d>& pts, double z) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) points->SetPoint(static_cast<vtkIdType>(i), pts[i].x(), pts[i].y(), z);
  return points;
}

}  // namespace

View::View(vtkRenderWindow* window, int window_w, int window_h, PixelRect rect, Eigen::Vector2d centre_m,
           double px_per_m, Rgb background)
    : renderer_(vtkSmartPointer<vtkRenderer>::New()), rect_(rect), centre_m_(centre_m), px_per_m_(px_per_m) {
  renderer_->SetViewport(static_cast<double>(rect.x) / window_w, static_cast<double>(rect.y) / window_h,
                         static_cast<double>(rect.x + rect.w) / window_w,
                         static_cast<double>(rect.y + rect.h) / window_h);
  renderer_->SetBackground(background.r, background.g, background.b);
  renderer_->AutomaticLightCreationOff();
  renderer_->SetUseDepthPeeling(false);
  renderer_->SetUseFXAA(false);
  // the standard steps with plain alpha blending for translucent marks (drawn in layer
  // order): no order-independent translucency pass and its window-sized buffers.
  vtkNew<vtkRenderStepsPass> steps;
  renderer_->SetPass(steps);
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetFocalPoint(centre_m.x(), centre_m.y(), 0.0);
  cam->SetPosition(centre_m.x(), centre_m.y(), 10.0);
  cam->SetViewUp(0.0, 1.0, 0.0);
  cam->SetParallelScale(0.5 * rect.h / px_per_m);
  cam->SetClippingRange(1.0, 20.0);
  window->AddRenderer(renderer_);
}

Eigen::Vector2d View::ToPx(const Eigen::Vector2d& p) const {
  return (p - centre_m_) * px_per_m_ + Eigen::Vector2d(0.5 * rect_.w, 0.5 * rect_.h);
}

Eigen::Vector2d View::min_m() const { return centre_m_ - Eigen::Vector2d(0.5 * rect_.w, 0.5 * rect_.h) / px_per_m_; }
Eigen::Vector2d View::max_m() const { return centre_m_ + Eigen::Vector2d(0.5 * rect_.w, 0.5 * rect_.h) / px_per_m_; }

std::vector<Eigen::Vector2d> Arc(const Eigen::Vector2d& c, double r, double a0, double a1, int n) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(static_cast<size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    pts.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

bool ClipSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                 double* t0, double* t1) {
  // Liang-Barsky: the segment's parameter range inside each slab, intersected.
  double u0 = 0.0, u1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double e0 = (lo[k] - a[k]) / d[k], e1 = (hi[k] - a[k]) / d[k];
    if (e0 > e1) std::swap(e0, e1);
    u0 = std::max(u0, e0);
    u1 = std::min(u1, e1);
    if (!(u0 <= u1)) return false;
  }
  *t0 = u0;
  *t1 = u1;
  return true;
}

std::vector<std::vector<Eigen::Vector2d>> VisiblePieces(const std::vector<Eigen::Vector2d>& pts, double on, double off,
                                                        const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  const bool dashed = on > 0.0 && off > 0.0 && std::isfinite(on + off);
  const double period = on + off;
  std::vector<Eigen::Vector2d> cur;  // the piece being built
  double cur_end = -1.0;             // where it ends, as length along the polyline
  auto flush = [&] {
    if (cur.size() > 1) out.push_back(std::move(cur));
    cur.clear();
  };
  // [u0, u1] of the polyline (by length), on the segment a-b that starts at length `base`.
  auto emit = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double base, double len, double u0, double u1) {
    if (!(u1 > u0)) return;
    const Eigen::Vector2d p0 = a + (b - a) * ((u0 - base) / len), p1 = a + (b - a) * ((u1 - base) / len);
    if (cur.empty() || u0 != cur_end) {
      flush();
      cur.push_back(p0);
    }
    cur.push_back(p1);
    cur_end = u1;
  };
  double base = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i], b = pts[i + 1];
    const double len = (b - a).norm();
    double t0 = 0.0, t1 = 0.0;
    if (len > 0.0 && std::isfinite(len) && ClipSegment(a, b, lo, hi, &t0, &t1)) {
      const double v0 = base + t0 * len, v1 = base + t1 * len;
      if (!dashed) {
        emit(a, b, base, len, v0, v1);
      } else {
        // dash k covers [k period, k period + on].
        for (double k = std::floor(v0 / period); k * period < v1; k += 1.0)
          emit(a, b, base, len, std::max(v0, k * period), std::min(v1, k * period + on));
      }
    }
    base += std::isfinite(len) ? len : 0.0;
  }
  flush();
  return out;
}

void View::Line(const std::vector<Eigen::Vector2d>& pts_in, Rgb c, double width_px, double z, double dash_px,
                bool closed, double opacity) {
  if (pts_in.size() < 2) return;
  std::vector<Eigen::Vector2d> pts = pts_in;
  if (closed) pts.push_back(pts.front());
  // the visible box, widened by the line's width so that its ends keep their shape.
  const Eigen::Vector2d margin = Eigen::Vector2d::Constant(M(width_px + 2.0));
  const std::vector<std::vector<Eigen::Vector2d>> pieces =
      VisiblePieces(pts, dash_px > 0.0 ? M(dash_px) : 0.0, M(0.7 * dash_px), min_m() - margin, max_m() + margin);
  if (pieces.empty()) return;
  std::vector<Eigen::Vector2d> all;
  vtkNew<vtkCellArray> lines;
  for (const auto& piece : pieces) {
    lines->InsertNextCell(static_cast<int>(piece.size()));
    for (const auto& p : piece) {
      lines->InsertCellPoint(static_cast<vtkIdType>(all.size()));
      all.push_back(p);
    }
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(Points(all, z));
  poly->SetLines(lines);
  renderer_->AddActor(Unlit(poly, c, opacity, width_px));
}

void View::Fill(const std::vector<Eigen::Vector2d>& pts, Rgb c, double opacity, double z) {
  if (pts.size() < 3) return;
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(static_cast<int>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) polys->InsertCellPoint(static_cast<vtkIdType>(i));
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(Points(pts, z));
  poly->SetPolys(polys);
  renderer_->AddActor(Unlit(poly, c, opacity, 1.0));
}

void View::Disc(const Eigen::Vector2d& centre, double radius_m, Rgb c, double opacity, double z) {
  std::vector<Eigen::Vector2d> pts = Arc(centre, radius_m, 0.0, 2.0 * M_PI, 48);
  pts.pop_back();
  Fill(pts, c, opacity, z);
}

void View::Circle(const Eigen::Vector2d& centre, double radius_m, Rgb c, double width_px, double z, double dash_px) {
  Line(Arc(centre, radius_m, 0.0, 2.0 * M_PI, 96), c, width_px, z, dash_px);
}

void View::Squares(const std::vector<Eigen::Vector2d>& centres, double size_px, Rgb c, double z) {
  if (centres.empty()) return;
  const double h = 0.5 * M(size_px);
  std::vector<Eigen::Vector2d> pts;
  vtkNew<vtkCellArray> polys;
  for (const auto& p : centres) {
    const vtkIdType base = static_cast<vtkIdType>(pts.size());
    pts.push_back(p + Eigen::Vector2d(-h, -h));
    pts.push_back(p + Eigen::Vector2d(h, -h));
    pts.push_back(p + Eigen::Vector2d(h, h));
    pts.push_back(p + Eigen::Vector2d(-h, h));
    const vtkIdType quad[4] = {base, base + 1, base + 2, base + 3};
    polys->InsertNextCell(4, quad);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(Points(pts, z));
  poly->SetPolys(polys);
  renderer_->AddActor(Unlit(poly, c, 1.0, 1.0));
}

void View::Cells(const std::vector<Eigen::Vector2d>& lo, const std::vector<Eigen::Vector2d>& hi,
                 const std::vector<Rgb>& colours, double z) {
  if (lo.empty()) return;
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(lo.size() * 4);
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  rgb->SetName("colour");
  for (size_t k = 0; k < lo.size(); ++k) {
    const vtkIdType base = static_cast<vtkIdType>(pts.size());
    pts.push_back(lo[k]);
    pts.push_back({hi[k].x(), lo[k].y()});
    pts.push_back(hi[k]);
    pts.push_back({lo[k].x(), hi[k].y()});
    const vtkIdType quad[4] = {base, base + 1, base + 2, base + 3};
    polys->InsertNextCell(4, quad);
    const unsigned char v[3] = {Byte(colours[k].r), Byte(colours[k].g), Byte(colours[k].b)};
    rgb->InsertNextTypedTuple(v);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(Points(pts, z));
  poly->SetPolys(polys);
  poly->GetCellData()->SetScalars(rgb);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();
  renderer_->AddActor(actor);
}

void View::Image(const std::vector<uint8_t>& rgb, int nx, int ny, const Eigen::Vector2d& origin_m, double cell_m,
                 double z) {
  if (nx <= 0 || ny <= 0) return;
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, 1);
  image->SetSpacing(cell_m, cell_m, 1.0);
  // points at the cell centres; the mapper's border shows each cell whole.
  image->SetOrigin(origin_m.x() + 0.5 * cell_m, origin_m.y() + 0.5 * cell_m, z);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::copy(rgb.begin(), rgb.end(), static_cast<uint8_t*>(image->GetScalarPointer()));
  vtkNew<vtkImageSliceMapper> mapper;
  mapper->SetInputData(image);
  mapper->BorderOn();
  vtkNew<vtkImageSlice> slice;
  slice->SetMapper(mapper);
  slice->GetProperty()->SetInterpolationTypeToNearest();
  slice->GetProperty()->SetColorWindow(255.0);
  slice->GetProperty()->SetColorLevel(127.5);
  renderer_->AddViewProp(slice);
}

void View::Text(const std::string& text, const Eigen::Vector2d& at_m, const TextStyle& style, double dx_px,
                double dy_px) {
  const Eigen::Vector2d px = ToPx(at_m);
  TextPx(text, px.x() + dx_px, px.y() + dy_px, style);
}

void View::TextPx(const std::string& text, double x_px, double y_px, const TextStyle& style) {
  // a label of something outside the view is not drawn (insets, a still view while dragging).
  if (x_px < 0.0 || y_px < 0.0 || x_px > rect_.w || y_px > rect_.h) return;
  vtkNew<vtkTextActor> actor;
  actor->SetInput(text.c_str());
  vtkTextProperty* p = actor->GetTextProperty();
  ApplyStyle(p, style);
  double x = std::round(x_px), y = std::round(y_px);
  int box[4];
  if (TextBox(p, text, box)) {
    PlacedText placed;
    placed.text = text;
    auto keep_inside = [&](double* at, int lo, int hi, int side) {
      const double a = *at + lo, b = *at + hi;
      if (b - a > side) placed.clipped = true;
      else if (a < 0) *at -= a, placed.moved = true;
      else if (b > side) *at -= b - side, placed.moved = true;
    };
    keep_inside(&x, box[0], box[1], rect_.w - 1);
    keep_inside(&y, box[2], box[3], rect_.h - 1);
    placed.x0 = rect_.x + static_cast<int>(x) + box[0];
    placed.x1 = rect_.x + static_cast<int>(x) + box[1];
    placed.y0 = rect_.y + static_cast<int>(y) + box[2];
    placed.y1 = rect_.y + static_cast<int>(y) + box[3];
    if (texts_) texts_->push_back(std::move(placed));
  }
  actor->GetPositionCoordinate()->SetCoordinateSystemToViewport();
  actor->SetPosition(x, y);
  renderer_->AddActor2D(actor);
}

Eigen::Vector2i TextSize(const std::string& text, const TextStyle& style) {
  vtkNew<vtkTextProperty> p;
  ApplyStyle(p, style);
  int box[4];
  if (!TextBox(p, text, box)) return {0, 0};
  return {box[1] - box[0] + 1, box[3] - box[2] + 1};
}

}  // namespace beams::render
