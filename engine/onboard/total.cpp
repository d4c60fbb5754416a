#include "total.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "units.h"

namespace beams {

namespace {

// sin and cos of two angles at once (packed), to within an ulp or two for |x| < 1e6:
// x = n pi/2 + r with |r| <= pi/4 (pi/2 in two parts, Cody-Waite), then the Taylor series
// of sin to r^15 and of cos to r^16 (truncation below 7e-17 on |r| <= pi/4), by Estrin's
// scheme, and the quadrant of n.
inline void SinCos2(const Eigen::Array2d& x, Eigen::Array2d* s, Eigen::Array2d* c) {
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  constexpr double kTwoOverPi = 0.636619772367581343076;
  // round to nearest by the 1.5 * 2^52 shift (exact for |x| < 2^50).
  constexpr double kShift = 6755399441055744.0;
  const Eigen::Array2d n = (x * kTwoOverPi + kShift) - kShift;
  const Eigen::Array2d r = (x - n * kPio2Hi) - n * kPio2Lo;
  const Eigen::Array2d z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r / r = sum (-z)^k / (2k+1)!, cos r = sum (-z)^k / (2k)!, k = 0..7 / 0..8.
  const Eigen::Array2d ps =
      ((1.0 - z * (1.0 / 6)) + z2 * (1.0 / 120 - z * (1.0 / 5040))) +
      z4 * ((1.0 / 362880 - z * (1.0 / 39916800)) + z2 * (1.0 / 6227020800 - z * (1.0 / 1307674368000)));
  const Eigen::Array2d pc =
      ((1.0 - z * 0.5) + z2 * (1.0 / 24 - z * (1.0 / 720))) +
      z4 * ((1.0 / 40320 - z * (1.0 / 3628800)) + z2 * (1.0 / 479001600 - z * (1.0 / 87178291200)) +
            z4 * (1.0 / 20922789888000));
  const Eigen::Array2d sr = r * ps;
  // the quadrant without branches (random bearings would mispredict a switch): odd
  // quadrants swap sine and cosine, quadrants 2-3 negate the sine, 1-2 the cosine.
  for (int k = 0; k < 2; ++k) {
    const int64_t q = static_cast<int64_t>(n[k]);
    const bool swap = (q & 1) != 0;
    const double sv = swap ? pc[k] : sr[k], cv = swap ? sr[k] : pc[k];
    (*s)[k] = (q & 2) ? -sv : sv;
    (*c)[k] = ((q + 1) & 2) ? -cv : cv;
  }
}

// atan2 to within an ulp or two: the ratio t = min/max in [0, 1] is reduced by the
// nearest k/8, atan t = atan(k/8) + atan u with u = (t - k/8) / (1 + t k/8), |u| < 1/16,
// whose Taylor series to u^11 is exact to 2e-17.
inline double Atan2(double y, double x) {
  static constexpr double kAtanK8[9] = {0.0, 0.12435499454676144, 0.24497866312686414, 0.35877067027057225,
                                        0.46364760900080609, 0.55859931534356244, 0.64350110879328437,
                                        0.71882999962162453, 0.78539816339744828};
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double hi = swap ? ay : ax, lo = swap ? ax : ay;
  if (hi == 0.0) return 0.0;
  const double t = lo / hi;
  const int k = static_cast<int>(t * 8.0 + 0.5);
  const double ck = 0.125 * k;
  const double u = (t - ck) / (1.0 + t * ck);
  const double z = u * u, z2 = z * z;
  const double p = (1.0 - z * (1.0 / 3)) + z2 * ((1.0 / 5 - z * (1.0 / 7)) + z2 * (1.0 / 9 - z * (1.0 / 11)));
  double a = kAtanK8[k] + u * p;
  if (swap) a = 0.5 * kPi - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}

}  // namespace

const char* ToString(TotalStatus status) {
  switch (status) {
    case TotalStatus::kOk: return "ok";
    case TotalStatus::kOnCircle: return "on_circle";
    case TotalStatus::kInvalidInput: return "invalid_input";
    case TotalStatus::kCoincidentBeacons: return "coincident_beacons";
  }
  return "invalid_input";
}

TotalResult Total(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>& bearings_rad) {
  TotalResult r;
  const Eigen::Vector2d& b1 = beacons_m[0];
  const Eigen::Vector2d& b2 = beacons_m[1];
  const Eigen::Vector2d& b3 = beacons_m[2];
  const double a1 = bearings_rad[0], a2 = bearings_rad[1], a3 = bearings_rad[2];
  if (!std::isfinite(b1.x() + b1.y() + b2.x() + b2.y() + b3.x() + b3.y() + a1 + a2 + a3)) {
    r.status = TotalStatus::kInvalidInput;
    r.message = "a beacon coordinate or a bearing is not a finite number";
    return r;
  }
  // beacon coordinates relative to beacon 2.
  const double x1 = b1.x() - b2.x(), y1 = b1.y() - b2.y();
  const double x3 = b3.x() - b2.x(), y3 = b3.y() - b2.y();
  if ((x1 == 0.0 && y1 == 0.0) || (x3 == 0.0 && y3 == 0.0) || (x1 == x3 && y1 == y3)) {
    r.status = TotalStatus::kCoincidentBeacons;
    r.message = "two beacons are at the same spot";
    return r;
  }
  // sines and cosines of the bearing differences a12 = a2 - a1, a23 = a3 - a2 and
  // a31 = a1 - a3 = -(a12 + a23): the homogeneous weights of the three circles.
  Eigen::Array2d sn, cs;
  SinCos2(Eigen::Array2d(a2 - a1, a3 - a2), &sn, &cs);
  const double s12 = sn[0], c12 = cs[0], s23 = sn[1], c23 = cs[1];
  const double s31 = -(s12 * c23 + c12 * s23);
  const double c31 = c12 * c23 - s12 * s23;
  // circle centres (times 2, relative to beacon 2) multiplied by their sine: the paper's
  // x'_ij = x + T_ij y with T_ij = c_ij / s_ij, never divided out.
  const double X12 = s12 * x1 + c12 * y1, Y12 = s12 * y1 - c12 * x1;
  const double X23 = s23 * x3 - c23 * y3, Y23 = s23 * y3 + c23 * x3;
  const double X31 = s31 * (x3 + x1) + c31 * (y3 - y1), Y31 = s31 * (y3 + y1) - c31 * (x3 - x1);
  const double K31 = s31 * (x1 * x3 + y1 * y3) + c31 * (x1 * y3 - x3 * y1);
  // homogeneous determinant: s12 s23 s31 D (twice the area of the centres' triangle).
  const double Dh = X12 * (Y23 * s31 - s23 * Y31) - Y12 * (X23 * s31 - s23 * X31) + s12 * (X23 * Y31 - Y23 * X31);
  const double scale = std::max({std::abs(x1), std::abs(y1), std::abs(x3), std::abs(y3)});
  if (!(std::abs(Dh) > kTotalCircleTolerance * scale * scale)) {
    r.status = TotalStatus::kOnCircle;
    r.message = "the robot is on the circle (or line) through the three beacons: no unique position";
    r.reliability = INFINITY;
    return r;
  }
  const double inv = 1.0 / Dh;
  const double px = K31 * (Y12 * s23 - Y23 * s12) * inv;
  const double py = K31 * (X23 * s12 - X12 * s23) * inv;
  r.pos_m = Eigen::Vector2d(b2.x() + px, b2.y() + py);
  r.reliability = std::abs(s12 * s23 * s31 * inv);
  // heading: the directions to the beacons rotated back by their bearing (relative to
  // beacon 1) all point along heading + a1; their sum, weighted by distance (the position
  // error turns a far beacon's direction least), averages the three.
  const double u1x = x1 - px, u1y = y1 - py;
  const double u2x = -px, u2y = -py;
  const double u3x = x3 - px, u3y = y3 - py;
  // u1 + u2 exp(-i a12) + u3 exp(i a31).
  const double vx = u1x + (u2x * c12 + u2y * s12) + (u3x * c31 - u3y * s31);
  const double vy = u1y + (u2y * c12 - u2x * s12) + (u3y * c31 + u3x * s31);
  double h = Atan2(vy, vx) - a1;
  if (h < 0.0) h += kTwoPi;
  if (h < 0.0 || h >= kTwoPi) h = WrapTwoPi(h);
  r.heading_rad = h;
  r.message = "ok";
  return r;
}

}  // namespace beams
