#include "workbench/render/motion_layers.h"

#include <algorithm>
#include <cmath>

#include "engine/trajectory.h"
#include "engine/onboard/units.h"
#include "workbench/render/draw.h"
#include "workbench/render/style.h"

namespace beams::render {

namespace {

using Eigen::Vector2d;

constexpr Rgb kTruthPath{0.20, 0.32, 0.55};
constexpr Rgb kRawColour{0.85, 0.15, 0.15};
constexpr Rgb kCompensatedColour{0.93, 0.55, 0.05};
constexpr Rgb kEkfColour{0.05, 0.58, 0.30};
constexpr Rgb kShadow{0.25, 0.25, 0.28};
constexpr Rgb kGhostSeen{0.86, 0.10, 0.10};
constexpr Rgb kGhostIdle{0.55, 0.55, 0.58};
constexpr Rgb kMirror{0.45, 0.62, 0.80};
constexpr Rgb kIrSource{0.55, 0.10, 0.55};

// a shadow wedge reaches this far behind the footprint (beyond any table).
constexpr double kShadowLength_m = 6.0;
// the path drawn is sampled this often.
constexpr double kPathStep_s = 0.05;

// the turn of `robot` whose instant is nearest the frame's, or null.
const TrackTurn* TurnAt(const TrackResult& track, int robot, double time_s) {
  const TrackTurn* best = nullptr;
  for (const TrackTurn& t : track.turns)
    if (t.robot == robot && (!best || std::abs(t.time_s - time_s) < std::abs(best->time_s - time_s))) best = &t;
  return best;
}

}  // namespace

std::vector<MotionLegend> MotionLegendEntries(bool trajectories, bool shadows, bool ghosts) {
  std::vector<MotionLegend> e;
  auto add = [&](MotionLegend::Kind k, const Rgb& c, const char* text) { e.push_back({k, c.r, c.g, c.b, text}); };
  if (trajectories) {
    add(MotionLegend::kLine, kTruthPath, "true path");
    add(MotionLegend::kSquare, kRawColour, "raw triangulation, per turn");
    add(MotionLegend::kLine, kCompensatedColour, "odometry-compensated triangulation");
    add(MotionLegend::kLine, kEkfColour, "EKF (odometry + one bearing at a time)");
  }
  if (shadows) {
    add(MotionLegend::kFill, kShadow, "occlusion shadow of a footprint");
    add(MotionLegend::kDashed, kShadow, "blocked line of sight");
  }
  if (ghosts) {
    add(MotionLegend::kLine, kMirror, "shiny segment (reflector)");
    add(MotionLegend::kLine, kIrSource, "ambient IR source (cross)");
    add(MotionLegend::kLine, kGhostSeen, "ghost light path, decoded as its beacon");
    add(MotionLegend::kLine, kGhostIdle, "ghost light path, not decoded");
  }
  return e;
}

SceneDef SceneAtInstant(const SceneDef& scene, double time_s) {
  SceneDef s = scene;
  for (RobotDef& r : s.robots) {
    r.pose = Trajectory(r.pose, r.trajectory).PoseAt(time_s);
    r.pose.heading_rad = WrapTwoPi(r.pose.heading_rad);
  }
  return s;
}

std::shared_ptr<const TrackResult> TrackForImages(const SceneDef& scene) {
  return std::make_shared<const TrackResult>(Track(scene));
}

void DrawTrajectories(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z) {
  if (!motion.has()) return;
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const Trajectory trajectory(scene.robots[r].pose, scene.robots[r].trajectory);
    std::vector<Vector2d> path;
    for (double t = 0.0; t < motion.time_s; t += kPathStep_s) path.push_back(trajectory.PoseAt(t).pos_m);
    path.push_back(trajectory.PoseAt(motion.time_s).pos_m);
    v.Line(path, kTruthPath, 3.0 * scale, z, 0.0, false, 0.55);
    std::vector<Vector2d> raw, compensated, ekf;
    for (const TrackTurn& t : motion.track->turns) {
      if (t.robot != static_cast<int>(r) || t.time_s > motion.time_s) continue;
      const auto& m = t.methods;
      if (m[0].ok) raw.push_back(m[0].pose.pos_m);
      if (m[1].ok) compensated.push_back(m[1].pose.pos_m);
      if (m[2].ok) ekf.push_back(m[2].pose.pos_m);
    }
    v.Squares(raw, 3.0 * scale, kRawColour, z + 0.00001);
    if (compensated.size() > 1) v.Line(compensated, kCompensatedColour, 1.6 * scale, z + 0.00002);
    if (ekf.size() > 1) v.Line(ekf, kEkfColour, 1.6 * scale, z + 0.00003);
  }
}

void DrawShadows(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z) {
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const Vector2d eye = scene.robots[r].pose.pos_m;
    for (size_t k = 0; k < scene.robots.size(); ++k) {
      if (k == r) continue;
      const Vector2d c = scene.robots[k].pose.pos_m;
      const double radius = scene.robots[k].radius_m, d = (c - eye).norm();
      if (!(d > radius)) continue;
      // the two tangents from the eye to the footprint, extended away from the eye.
      const double centre = std::atan2(c.y() - eye.y(), c.x() - eye.x()), half = std::asin(radius / d);
      const double near = std::sqrt(d * d - radius * radius);
      const Vector2d a = eye + near * Vector2d(std::cos(centre - half), std::sin(centre - half));
      const Vector2d b = eye + near * Vector2d(std::cos(centre + half), std::sin(centre + half));
      const Vector2d a2 = eye + kShadowLength_m * Vector2d(std::cos(centre - half), std::sin(centre - half));
      const Vector2d b2 = eye + kShadowLength_m * Vector2d(std::cos(centre + half), std::sin(centre + half));
      v.Fill({a, a2, b2, b}, kShadow, 0.07, z);
    }
    // the beacon lines of sight blocked at the frame's turn.
    if (!motion.has()) continue;
    const TrackTurn* turn = TurnAt(*motion.track, static_cast<int>(r), motion.time_s);
    if (!turn || turn->occluded == 0) continue;
    for (size_t b = 0; b < scene.beacons.size(); ++b) {
      const Vector2d target = scene.beacons[b].pos_m;
      for (size_t k = 0; k < scene.robots.size(); ++k) {
        if (k == r) continue;
        const Vector2d c = scene.robots[k].pose.pos_m, dir = target - eye;
        const double s = std::clamp((c - eye).dot(dir) / dir.squaredNorm(), 0.0, 1.0);
        if ((eye + s * dir - c).norm() < scene.robots[k].radius_m) {
          v.Line({eye, target}, kShadow, 1.4 * scale, z + 0.00001, 5.0 * scale, false, 0.8);
          break;
        }
      }
    }
  }
}

void DrawGhostRays(View& v, const SceneDef& scene, const MotionOverlay& motion, double scale, double z) {
  // the shiny segments and the IR sources themselves, labelled.
  TextStyle ts;
  ts.size_px = static_cast<int>(std::lround(13 * scale));
  ts.background_opacity = 0.7;
  for (const ReflectorDef& m : scene.reflectors) {
    v.Line({m.a_m, m.b_m}, kMirror, 6.0 * scale, z, 0.0, false, 0.8);
    ts.colour = kMirror;
    ts.h = HAlign::kCentre;
    ts.v = VAlign::kTop;
    v.Text(m.name + " (reflectivity " + std::to_string(static_cast<int>(std::lround(100 * m.reflectivity))) + " %)",
           0.5 * (m.a_m + m.b_m), ts, 0.0, -8.0 * scale);
  }
  for (const IrSourceDef& k : scene.ir_sources) {
    const double a = v.M(7.0 * scale);
    v.Line({k.pos_m - Vector2d(a, a), k.pos_m + Vector2d(a, a)}, kIrSource, 3.0 * scale, z);
    v.Line({k.pos_m - Vector2d(a, -a), k.pos_m + Vector2d(a, -a)}, kIrSource, 3.0 * scale, z);
    ts.colour = kIrSource;
    ts.h = HAlign::kLeft;
    ts.v = VAlign::kTop;
    v.Text(k.name, k.pos_m, ts, 10.0 * scale, -6.0 * scale);
  }
  for (size_t r = 0; r < scene.robots.size(); ++r) {
    const Vector2d eye = scene.robots[r].pose.pos_m;
    const TrackTurn* turn = motion.has() ? TurnAt(*motion.track, static_cast<int>(r), motion.time_s) : nullptr;
    for (const ReflectorDef& m : scene.reflectors) {
      const Vector2d u = m.b_m - m.a_m;
      for (size_t b = 0; b < scene.beacons.size(); ++b) {
        const Vector2d beacon = scene.beacons[b].pos_m;
        if (!(Cross(u, eye - m.a_m) * Cross(u, beacon - m.a_m) > 0.0)) continue;
        // the image of the beacon and where the line of sight to it meets the segment.
        const Vector2d foot = m.a_m + u.normalized() * u.normalized().dot(beacon - m.a_m);
        const Vector2d image = 2.0 * foot - beacon, ray = image - eye;
        const double den = Cross(ray, u);
        if (den == 0.0) continue;
        const double s = Cross(m.a_m - eye, u) / den, w = Cross(m.a_m - eye, ray) / den;
        if (s < 0.0 || s > 1.0 || w < 0.0 || w > 1.0) continue;
        const Vector2d hit = eye + s * ray;
        bool seen = false;
        if (turn)
          for (const TrackBearing& tb : turn->bearings)
            seen = seen || (tb.kind == WindowKind::kGhost && tb.beacon == static_cast<int>(b));
        const Rgb colour = seen ? kGhostSeen : kGhostIdle;
        v.Line({beacon, hit, eye}, colour, (seen ? 1.8 : 1.0) * scale, z, 0.0, false, seen ? 0.9 : 0.5);
        v.Line({hit, image}, colour, 1.0 * scale, z, 4.0 * scale, false, 0.5);
        v.Disc(image, v.M(4.0 * scale), colour, seen ? 0.9 : 0.5, z);
      }
    }
  }
}

}  // namespace beams::render
