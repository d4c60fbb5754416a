// ToTal three-object triangulation (paper section I-B and reference [34]: V. Pierlot and
// M. Van Droogenbroeck, "A New Three Object Triangulation Algorithm for Mobile Robot
// Positioning", IEEE T-RO 30(3), 2014): the robot is the point common to the circles
// through two beacons and the robot. Here it is the mirror image of beacon 2 across the line
// joining the centres of circles 12 and 23 (their common chord runs from beacon 2 to the
// robot), in homogeneous form: every centre is scaled by the sine of its bearing
// difference, so no cotangent is ever divided and a bearing difference of 0 or pi (robot on
// the line through two beacons) is handled continuously, the circle becoming that line. The
// only singular case is the robot on the circle (or line) through the three beacons, where
// the centres meet; it is flagged. Reliability is the paper's 1/|D| (m^-2): large near that
// circle, 0 on a line through two beacons. The heading comes from the position and the three
// bearings. Three bearings always meet modulo pi, so the bearings are reprojected from the
// fix: a bearing off by more than the tolerance (a half-turn error) makes the set
// inconsistent. Accurate for beacons up to 1e10 m from beacon 2 (beyond 1e11 m the
// heading's atan2, whose first step is in single precision, overflows).
// docs/positioning.md "ToTal" has the derivation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>

#include "units.h"

namespace beams {

enum class TotalStatus {
  kOk,
  kOnCircle,           // robot on the circle (or line) through the three beacons: no fix
  kInconsistent,       // a bearing reprojected from the fix is off by more than the tolerance
  kInvalidInput,       // a NaN or infinite coordinate or bearing
  kCoincidentBeacons,  // two beacons at the same spot
};
const char* ToString(TotalStatus status);

struct TotalResult {
  TotalStatus status = TotalStatus::kOk;
  const char* message = "";      // one line for humans (static text)
  Eigen::Vector2d pos_m{0.0, 0.0};  // also set when inconsistent: the fix modulo pi
  double heading_rad = 0.0;      // [0, 2 pi), counter-clockwise from the table's x axis
  double reliability = 0.0;      // 1/|D| in m^-2 (0: line through two beacons; inf: on the circle)
  bool ok() const { return status == TotalStatus::kOk; }
};

// distance of the centres of circles 12 and 23 (in units of the beacons' spread) under which
// the fix is flagged as on the circle.
inline constexpr double kTotalCircleTolerance = 1e-12;

struct TotalOptions {
  // a bearing reprojected from the fix farther than this from its measurement makes the set
  // inconsistent; in (0, pi].
  double max_residual_rad = DegToRad(1.0);

  bool Validate(std::string* why) const;
};

// beacons in the table frame, bearings relative to the robot heading (CCW, any branch).
TotalResult Total(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>& bearings_rad,
                  const TotalOptions& options = {});

// Total of many bearing sets from the same three beacons: out[i] is Total(beacons_m,
// bearings_rad[i], options), the same numbers, two sets computed at once in the lanes of
// one register where Total packs one set's pairs (x and y, a12 and a23) in them (about two
// thirds of Total's time per set; docs/performance.md).
void TotalBatch(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>* bearings_rad, size_t n,
                TotalResult* out, const TotalOptions& options = {});

// each bearing minus its reprojection from `fix` (rad, wrapped to [-pi, pi)); NaN for a
// beacon at the fix.
std::array<double, 3> TotalResiduals(const std::array<Eigen::Vector2d, 3>& beacons_m,
                                     const std::array<double, 3>& bearings_rad, const TotalResult& fix);

}  // namespace beams
