#include "geometry.h"

#include <algorithm>
#include <cmath>

namespace beams {

Pose2 Compose(const Pose2& pose, const Eigen::Vector3d& inc) {
  const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
  Pose2 out;
  out.pos_m = pose.pos_m + Eigen::Vector2d(c * inc.x() - s * inc.y(), s * inc.x() + c * inc.y());
  out.heading_rad = pose.heading_rad + inc.z();
  return out;
}

bool SegmentsTouch(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                   const Eigen::Vector2d& s) {
  const double d1 = Cross(q - p, r - p), d2 = Cross(q - p, s - p);
  const double d3 = Cross(s - r, p - r), d4 = Cross(s - r, q - r);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double d) {
    return d == 0.0 && std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  return on(p, q, r, d1) || on(p, q, s, d2) || on(r, s, p, d3) || on(r, s, q, d4);
}

double PolygonArea(const std::vector<Eigen::Vector2d>& polygon) {
  double a = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) a += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * a;
}

bool PolygonIsSimple(const std::vector<Eigen::Vector2d>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    if ((polygon[i] - polygon[(i + 1) % n]).norm() == 0.0) return false;
    for (size_t j = i + 1; j < n; ++j) {
      // adjacent edges share a vertex and are allowed to touch there only.
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (SegmentsTouch(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n])) return false;
    }
  }
  return true;
}

bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  const size_t n = polygon.size();
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    // on an edge counts as inside.
    if (std::abs(Cross(b - a, p - a)) <= kPolygonTolerance_m * (b - a).norm() &&
        (p - a).dot(p - b) <= kPolygonTolerance_m * kPolygonTolerance_m)
      return true;
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

}  // namespace beams
