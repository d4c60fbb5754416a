// Plane geometry of the table frame (origin at a table corner, x along the long side,
// angles counter-clockwise): the robot's pose, composing a pose with a body-frame motion
// increment (what odometry reports), and the polygon tests a placement region needs.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace beams {

struct Pose2 {
  Eigen::Vector2d pos_m{0.0, 0.0};
  double heading_rad = 0.0;  // counter-clockwise from the table's x axis
};

// the z component of a x b.
inline double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// a pose moved by a body-frame increment (dx forward, dy to the left, dtheta CCW); the
// heading is not wrapped.
Pose2 Compose(const Pose2& pose, const Eigen::Vector3d& increment);

// points closer than this to a polygon's edge are on it (inside).
inline constexpr double kPolygonTolerance_m = 1e-9;

// signed area (counter-clockwise > 0).
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);
// at least 3 distinct vertices and no two non-adjacent edges touch.
bool PolygonIsSimple(const std::vector<Eigen::Vector2d>& polygon);
// inside or on the boundary (within kPolygonTolerance_m).
bool PointInPolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);
// the closed segments [p, q] and [r, s] share a point.
bool SegmentsTouch(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                   const Eigen::Vector2d& s);

}  // namespace beams
