#include "engine/scene_check.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "engine/number_format.h"
#include "engine/optics.h"
#include "engine/sweep.h"

namespace beams {

namespace {

using Eigen::Vector2d;

// at most this many node-pair evaluations (the grid coarsens for huge tables or many beacons).
constexpr double kMaxPairWork = 5e7;

std::string M(double v) { return FormatFixed(v, 3); }
std::string At(const Vector2d& p) { return "(" + M(p.x()) + ", " + M(p.y()) + ") m"; }
std::string Percent(double share) { return share < 0.001 ? "under 0.1 %" : FormatFixed(100.0 * share, 1) + " %"; }

class Checker {
 public:
  Checker(const SceneDef& scene, const SceneCheckOptions& options) : s_(scene), o_(options) {
    const TableDef& t = s_.table;
    table_ = M(t.width_m) + " x " + M(t.height_m) + " m table";
    size_m_ = std::max(t.width_m, t.height_m);
  }

  std::vector<SceneWarning> Run() {
    std::vector<bool> skip_range(s_.beacons.size(), false);
    for (size_t i = 0; i < s_.beacons.size(); ++i) {
      const BeaconDef& b = s_.beacons[i];
      const std::string path = "beacons[" + std::to_string(i) + "]";
      if (Millimetres(path, b.pos_m)) {
        skip_range[i] = true;
        continue;
      }
      const double d = OutsideTable_m(b.pos_m);
      if (d > o_.beacon_off_table_m)
        Warn(path + "." + FarAxis(b.pos_m), b.name + " at " + At(b.pos_m) + " is " + M(d) + " m outside the " + table_ +
                                                 " (more than " + M(o_.beacon_off_table_m) + " m)");
    }
    for (size_t i = 0; i < s_.robots.size(); ++i) {
      const RobotDef& r = s_.robots[i];
      const std::string path = "robots[" + std::to_string(i) + "]";
      if (!Millimetres(path, r.pose.pos_m)) RobotOnTable(path, r.name, r.pose.pos_m, r.radius_m);
      for (size_t k = 0; k < r.trajectory.waypoints.size(); ++k) {
        const std::string wp = path + ".trajectory.waypoints[" + std::to_string(k) + "]";
        const Vector2d p = r.trajectory.waypoints[k].pos_m;
        if (!Millimetres(wp, p) && OutsideTable_m(p) > 0.0)
          Warn(wp + "." + FarAxis(p), r.name + "'s waypoint " + std::to_string(k + 1) + " at " + At(p) + " is off the " + table_);
      }
    }
    OverTheTable(skip_range);
    return std::move(warnings_);
  }

 private:
  void Warn(std::string path, std::string message, double share = 0.0) {
    warnings_.push_back({std::move(path), std::move(message), share});
  }

  // a coordinate plausible only in millimetres: huge, and by the table once divided by 1000.
  bool Millimetres(const std::string& path, const Vector2d& p) {
    bool found = false;
    const double extent[2] = {s_.table.width_m, s_.table.height_m};
    for (int axis = 0; axis < 2; ++axis) {
      const double v = p[axis], as_m = v * 1e-3;
      if (std::abs(v) < kMillimetreSuspectM || as_m < -size_m_ || as_m > extent[axis] + size_m_) continue;
      Warn(path + (axis ? ".y_m" : ".x_m"), FormatSignificant(v) + " m is plausible only in millimetres (" +
                                                FormatSignificant(as_m) + " m would be by the " + table_ +
                                                "); coordinates are in metres");
      found = true;
    }
    return found;
  }

  // the distance from p to the table (0 on it).
  double OutsideTable_m(const Vector2d& p) const {
    const double dx = std::max({0.0, -p.x(), p.x() - s_.table.width_m});
    const double dy = std::max({0.0, -p.y(), p.y() - s_.table.height_m});
    return std::hypot(dx, dy);
  }
  // the coordinate farther outside the table ("x_m" or "y_m").
  std::string FarAxis(const Vector2d& p) const {
    const double dx = std::max({0.0, -p.x(), p.x() - s_.table.width_m});
    const double dy = std::max({0.0, -p.y(), p.y() - s_.table.height_m});
    return dy > dx ? "y_m" : "x_m";
  }

  void RobotOnTable(const std::string& path, const std::string& name, const Vector2d& p, double radius_m) {
    const double off = OutsideTable_m(p);
    if (off > 0.0) {
      Warn(path + "." + FarAxis(p), name + " at " + At(p) + " is off the " + table_ + " (" + M(off) + " m outside)");
      return;
    }
    // how far the footprint reaches beyond the nearest edge.
    const double edge = std::min({p.x(), s_.table.width_m - p.x(), p.y(), s_.table.height_m - p.y()});
    constexpr double kToleranceM = 1e-6;
    if (radius_m - edge > kToleranceM)
      Warn(path + ".radius_m", name + "'s footprint (radius " + M(radius_m) + " m at " + At(p) + ") reaches " +
                                   M(radius_m - edge) + " m beyond the edge of the " + table_);
  }

  // range and collisions, on the grid of table nodes.
  void OverTheTable(const std::vector<bool>& skip_range) {
    const size_t nb = s_.beacons.size();
    if (nb == 0) return;
    const TableDef& t = s_.table;
    const double max_nodes = std::max(100.0, kMaxPairWork / std::max(1.0, static_cast<double>(nb * nb)));
    const double step = std::max(o_.grid_m, std::sqrt(t.width_m * t.height_m / max_nodes));
    const int nx = static_cast<int>(std::ceil(t.width_m / step)) + 1, ny = static_cast<int>(std::ceil(t.height_m / step)) + 1;
    const double sep = SeparationAngle_rad(s_.sensor);
    std::vector<int> out(nb, 0);
    std::vector<Vector2d> farthest(nb);
    std::vector<double> farthest_m(nb, -1.0);
    struct Merge {
      int nodes = 0;
      double worst_rad = 0.0;
      Vector2d at{0.0, 0.0};
    };
    std::map<std::pair<int, int>, Merge> merges;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Pose2 pose{{t.width_m * i / (nx - 1), t.height_m * j / (ny - 1)}, 0.0};
        const std::vector<BeaconView> views = ViewBeacons(s_, pose);
        for (size_t b = 0; b < nb; ++b) {
          if (views[b].in_range()) continue;
          ++out[b];
          if (views[b].distance_m > farthest_m[b]) farthest_m[b] = views[b].distance_m, farthest[b] = pose.pos_m;
        }
        for (const ViewPair& p : PairsInRange(views, sep)) {
          if (!p.merge()) continue;
          Merge& m = merges[{p.a, p.b}];
          if (m.nodes++ == 0 || p.margin_rad < m.worst_rad) m.worst_rad = p.margin_rad, m.at = pose.pos_m;
        }
      }
    const double nodes = static_cast<double>(nx) * ny;
    for (size_t b = 0; b < nb; ++b) {
      if (skip_range[b] || out[b] == 0) continue;
      const BeaconDef& d = s_.beacons[b];
      Warn("beacons[" + std::to_string(b) + "].power_mw",
           d.name + " is out of range of " + Percent(out[b] / nodes) + " of the table: " + FormatSignificant(d.power_w * 1e3) +
               " mW reach " + M(MaxRange_m(s_.sensor, d.power_w)) + " m, the point " + At(farthest[b]) + " is " +
               M(farthest_m[b]) + " m away",
           out[b] / nodes);
    }
    for (const auto& [pair, m] : merges) {
      const BeaconDef &a = s_.beacons[static_cast<size_t>(pair.first)], &b = s_.beacons[static_cast<size_t>(pair.second)];
      Warn("beacons[" + std::to_string(pair.first) + "]",
           a.name + " and " + b.name + " (beacons[" + std::to_string(pair.second) + "]): their windows merge on " +
               Percent(m.nodes / nodes) + " of the table (worst at " + At(m.at) +
               "), where the decoder cannot tell the codes apart",
           m.nodes / nodes);
    }
  }

  const SceneDef& s_;
  SceneCheckOptions o_;
  std::string table_;
  double size_m_ = 0.0;
  std::vector<SceneWarning> warnings_;
};

}  // namespace

std::vector<SceneWarning> CheckScene(const SceneDef& scene, const SceneCheckOptions& options) {
  return Checker(scene, options).Run();
}

}  // namespace beams
