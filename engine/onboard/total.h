// ToTal three-object triangulation (paper section I-B and reference [34]: V. Pierlot and
// M. Van Droogenbroeck, "A New Three Object Triangulation Algorithm for Mobile Robot
// Positioning", IEEE T-RO 30(3), 2014): the robot is the power centre of the three circles
// through two beacons and the robot. Implemented here in homogeneous form: every circle's
// centre is scaled by the sine of its bearing difference, so no cotangent is ever divided
// and a bearing difference of 0 or pi (robot on the line through two beacons) is handled
// continuously, the circle becoming that line. The only singular case is the robot on the
// circle (or line) through the three beacons, where the determinant D vanishes; it is
// flagged. Reliability is the paper's 1/|D| (m^-2): large near that circle, 0 on a line
// through two beacons. The heading comes from the position and the three bearings.
#pragma once

#include <Eigen/Core>
#include <array>

namespace beams {

enum class TotalStatus {
  kOk,
  kOnCircle,           // robot on the circle (or line) through the three beacons: no fix
  kInvalidInput,       // a NaN or infinite coordinate or bearing
  kCoincidentBeacons,  // two beacons at the same spot
};
const char* ToString(TotalStatus status);

struct TotalResult {
  TotalStatus status = TotalStatus::kOk;
  const char* message = "";      // one line for humans (static text)
  Eigen::Vector2d pos_m{0.0, 0.0};
  double heading_rad = 0.0;      // [0, 2 pi), counter-clockwise from the table's x axis
  double reliability = 0.0;      // 1/|D| in m^-2 (0: line through two beacons; inf: on the circle)
  bool ok() const { return status == TotalStatus::kOk; }
};

// relative size of |D| (in units of the beacons' spread) under which the fix is flagged.
inline constexpr double kTotalCircleTolerance = 1e-12;

// beacons in the table frame, bearings relative to the robot heading (CCW, any branch).
TotalResult Total(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>& bearings_rad);

}  // namespace beams
