#include "total.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <bit>
#include <cstdint>
#include <limits>

#include "units.h"

namespace beams {

namespace {

inline uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }
inline double Real(uint64_t b) { return std::bit_cast<double>(b); }
constexpr uint64_t kSignBit = uint64_t{1} << 63;

// sin and cos of two angles at once (packed), to within an ulp or two for |x| < 1e6:
// x = n pi/2 + r with |r| <= pi/4 (pi/2 in two parts, Cody-Waite), then the Taylor series
// of sin to r^15 and of cos to r^16 (truncation below 7e-17 on |r| <= pi/4), by Estrin's
// scheme, and the quadrant of n, without branches (random bearings would mispredict them).
[[gnu::always_inline]] inline void SinCos2(const Eigen::Array2d& x, Eigen::Array2d* s, Eigen::Array2d* c) {
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  constexpr double kTwoOverPi = 0.636619772367581343076;
  // round to nearest by the 1.5 * 2^52 shift (exact for |x| < 2^50): the low bits of the
  // shifted sum are n in two's complement.
  constexpr double kShift = 6755399441055744.0;
  alignas(16) static constexpr double kReduce[4][2] = {
      {kTwoOverPi, kTwoOverPi}, {kShift, kShift}, {kPio2Hi, kPio2Hi}, {kPio2Lo, kPio2Lo}};
  auto R = [](int i) { return Eigen::Map<const Eigen::Array2d, Eigen::Aligned16>(kReduce[i]); };
  const Eigen::Array2d shifted = x * R(0) + R(1);
  const Eigen::Array2d n = shifted - R(1);
  const Eigen::Array2d r = (x - n * R(2)) - n * R(3);
  const Eigen::Array2d z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r / r = sum (-z)^k / (2k+1)!, cos r = sum (-z)^k / (2k)!, k = 0..7 / 0..8; each
  // coefficient stored twice, so that it loads as one packed pair (SSE2 cannot broadcast).
  alignas(16) static constexpr double kSin[8][2] = {
      {1.0, 1.0}, {1.0 / 6, 1.0 / 6}, {1.0 / 120, 1.0 / 120}, {1.0 / 5040, 1.0 / 5040},
      {1.0 / 362880, 1.0 / 362880}, {1.0 / 39916800, 1.0 / 39916800}, {1.0 / 6227020800, 1.0 / 6227020800},
      {1.0 / 1307674368000, 1.0 / 1307674368000}};
  alignas(16) static constexpr double kCos[9][2] = {
      {1.0, 1.0}, {0.5, 0.5}, {1.0 / 24, 1.0 / 24}, {1.0 / 720, 1.0 / 720}, {1.0 / 40320, 1.0 / 40320},
      {1.0 / 3628800, 1.0 / 3628800}, {1.0 / 479001600, 1.0 / 479001600}, {1.0 / 87178291200, 1.0 / 87178291200},
      {1.0 / 20922789888000, 1.0 / 20922789888000}};
  auto S = [](int i) { return Eigen::Map<const Eigen::Array2d, Eigen::Aligned16>(kSin[i]); };
  auto C = [](int i) { return Eigen::Map<const Eigen::Array2d, Eigen::Aligned16>(kCos[i]); };
  const Eigen::Array2d ps = ((S(0) - z * S(1)) + z2 * (S(2) - z * S(3))) + z4 * ((S(4) - z * S(5)) + z2 * (S(6) - z * S(7)));
  const Eigen::Array2d pc = ((C(0) - z * C(1)) + z2 * (C(2) - z * C(3))) +
                            z4 * ((C(4) - z * C(5)) + z2 * (C(6) - z * C(7)) + z4 * C(8));
  const Eigen::Array2d sr = r * ps;
  // odd quadrants swap sine and cosine, quadrants 2-3 negate the sine, 1-2 the cosine.
  for (int k = 0; k < 2; ++k) {
    const uint64_t q = Bits(shifted[k]);
    const uint64_t swap = uint64_t{0} - (q & 1);
    const uint64_t bs = Bits(sr[k]), bc = Bits(pc[k]);
    (*s)[k] = Real(((bs & ~swap) | (bc & swap)) ^ ((q & 2) << 62));
    (*c)[k] = Real(((bc & ~swap) | (bs & swap)) ^ (((q + 1) & 2) << 62));
  }
}

// atan2 to within an ulp or two, without branches: the ratio t = min/max in [0, 1] is
// reduced by the nearest k/8 (from a single-precision ratio), atan t = atan(k/8) +
// atan u with u = (min - max k/8) / (max + min k/8), |u| <= 1/16, whose Taylor series to
// u^11 is exact to 2e-17; then the octant by sign flips.
[[gnu::always_inline]] inline double Atan2(double y, double x) {
  static constexpr double kAtanK8[9] = {0.0, 0.12435499454676144, 0.24497866312686414, 0.35877067027057225,
                                        0.46364760900080609, 0.55859931534356244, 0.64350110879328437,
                                        0.71882999962162453, 0.78539816339744828};
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  // k = round(8 lo / hi) in single precision (an error there only makes |u| a little
  // larger); 0 at the origin.
  const float hf = static_cast<float>(hi);
  const int k = static_cast<int>(8.0f * static_cast<float>(lo) / std::max(hf, std::numeric_limits<float>::min()) + 0.5f);
  const double ck = 0.125 * k;
  const double den = hi + ck * lo;
  const double u = (lo - ck * hi) / std::max(den, std::numeric_limits<double>::min());  // 0 at the origin
  const double z = u * u, z2 = z * z;
  const double p = (1.0 - z * (1.0 / 3)) + z2 * ((1.0 / 5 - z * (1.0 / 7)) + z2 * (1.0 / 9 - z * (1.0 / 11)));
  double a = kAtanK8[k] + u * p;
  // |y| > |x|: pi/2 - a; x < 0: pi - a; y < 0: -a.
  const uint64_t swap = uint64_t{0} - static_cast<uint64_t>(ay > ax);
  a = Real(Bits(a) ^ (swap & kSignBit)) + Real(Bits(0.5 * kPi) & swap);
  const uint64_t left = uint64_t{0} - (Bits(x) >> 63);
  a = Real(Bits(a) ^ (left & kSignBit)) + Real(Bits(kPi) & left);
  return Real(Bits(a) ^ (Bits(y) & kSignBit));
}

// h + 2 pi while h < 0, twice at most, without branches.
inline double AddTurnsBelowZero(double h) {
  for (int i = 0; i < 2; ++i) h += Real(Bits(kTwoPi) & (uint64_t{0} - (Bits(h) >> 63)));
  return h;
}

}  // namespace

const char* ToString(TotalStatus status) {
  switch (status) {
    case TotalStatus::kOk: return "ok";
    case TotalStatus::kOnCircle: return "on_circle";
    case TotalStatus::kInconsistent: return "inconsistent";
    case TotalStatus::kInvalidInput: return "invalid_input";
    case TotalStatus::kCoincidentBeacons: return "coincident_beacons";
  }
  return "invalid_input";
}

bool TotalOptions::Validate(std::string* why) const {
  if (max_residual_rad > 0.0 && max_residual_rad <= kPi) return true;
  if (why) *why = "max_residual_rad: expected in (0, pi]";
  return false;
}

TotalResult Total(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>& bearings_rad,
                  const TotalOptions& options) {
  TotalResult r;
  const Eigen::Vector2d& b1 = beacons_m[0];
  const Eigen::Vector2d& b2 = beacons_m[1];
  const Eigen::Vector2d& b3 = beacons_m[2];
  const double a1 = bearings_rad[0], a2 = bearings_rad[1], a3 = bearings_rad[2];
  // beacon coordinates relative to beacon 2; a NaN or an infinity anywhere makes their sum
  // with the bearing differences (and with a1, for the heading) NaN or infinite.
  const double x1 = b1.x() - b2.x(), y1 = b1.y() - b2.y();
  const double x3 = b3.x() - b2.x(), y3 = b3.y() - b2.y();
  const double a12 = a2 - a1, a23 = a3 - a2;
  if (!std::isfinite(((x1 + y1) + (x3 + y3)) + ((a12 + a23) + a1))) {
    r.status = TotalStatus::kInvalidInput;
    r.message = "a beacon coordinate or a bearing is not a finite number";
    return r;
  }
  if ((x1 == 0.0 && y1 == 0.0) || (x3 == 0.0 && y3 == 0.0) || (x1 == x3 && y1 == y3)) {
    r.status = TotalStatus::kCoincidentBeacons;
    r.message = "two beacons are at the same spot";
    return r;
  }
  // sines and cosines of the bearing differences a12 = a2 - a1 and a23 = a3 - a2.
  Eigen::Array2d sn, cs;
  SinCos2(Eigen::Array2d(a12, a23), &sn, &cs);
  const double s12 = sn[0], c12 = cs[0], s23 = sn[1], c23 = cs[1];
  // the doubled centres of circles 12 and 23 (relative to beacon 2) times their sine: the
  // paper's x'_ij = x + T_ij y with T_ij = c_ij / s_ij, never divided out.
  const double X12 = s12 * x1 + c12 * y1, Y12 = s12 * y1 - c12 * x1;
  const double X23 = s23 * x3 - c23 * y3, Y23 = s23 * y3 + c23 * x3;
  // their difference d times s12 s23, formed before any product: near the beacons' circle
  // the centres nearly meet and d is what is left.
  const double dx = X23 * s12 - X12 * s23, dy = Y23 * s12 - Y12 * s23;
  const double d2 = dx * dx + dy * dy;
  const double scale = std::max({std::abs(x1), std::abs(y1), std::abs(x3), std::abs(y3)});
  const double s1223 = s12 * s23;
  if (!(d2 > kTotalCircleTolerance * kTotalCircleTolerance * scale * scale * s1223 * s1223)) {
    r.status = TotalStatus::kOnCircle;
    r.message = "the robot is on the circle (or line) through the three beacons: no unique position";
    r.reliability = INFINITY;
    return r;
  }
  // the robot is beacon 2 mirrored across the line of the centres: with n = (-dy, dx) its
  // normal, robot = n (n . c) / |n|^2 for either centre c. s12 times the form of centre 12
  // plus s23 times that of centre 23 stays finite when either sine vanishes:
  // robot = n m / den with m and den > 0 below.
  const double m = dx * (s12 * Y12 + s23 * Y23) - dy * (s12 * X12 + s23 * X23);
  const double den = (s12 * s12 + s23 * s23) * d2;
  const double inv = 1.0 / den;
  r.pos_m = Eigen::Vector2d(b2.x() - dy * m * inv, b2.y() + dx * m * inv);
  // a31 = a1 - a3 = -(a12 + a23); the paper's k'31 = K31 / s31 and D = k'31 |d|^2 / (n . c).
  const double s31 = -(s12 * c23 + c12 * s23);
  const double c31 = c12 * c23 - s12 * s23;
  const double K31 = s31 * (x1 * x3 + y1 * y3) + c31 * (x1 * y3 - x3 * y1);
  r.reliability = std::abs(m * s1223 * s31 / (den * K31));
  // heading: the directions to the beacons rotated back by their bearing (relative to
  // beacon 1) all point along heading + a1; their sum, weighted by distance (the position
  // error turns a far beacon's direction least), averages the three. All of it times den,
  // which changes no direction and keeps the division off the heading's path.
  const double qx = -dy * m, qy = dx * m;  // robot - beacon 2, times den
  const double w1x = x1 * den - qx, w1y = y1 * den - qy;
  const double w2x = -(qx * c12 + qy * s12), w2y = qx * s12 - qy * c12;  // (beacon 2 - robot) exp(-i a12)
  const double u3x = x3 * den - qx, u3y = y3 * den - qy;
  const double w3x = u3x * c31 - u3y * s31, w3y = u3y * c31 + u3x * s31;  // (beacon 3 - robot) exp(i a31)
  const double vx = w1x + w2x + w3x, vy = w1y + w2y + w3y;
  double h = AddTurnsBelowZero(Atan2(vy, vx) - a1);
  if (!(h >= 0.0 && h < kTwoPi)) h = WrapTwoPi(h);
  r.heading_rad = h;
  // reprojection: bearing i is off by at most t when its rotated direction w_i makes an
  // angle of at most t with v. Sufficient (tan t >= t): v . w > 0 and |v x w| <= t v . w;
  // exact: (v . w) |v . w| >= cos t |cos t| |v|^2 |w|^2, tried only when the first fails.
  const double t = options.max_residual_rad;
  auto surely = [&](double wx, double wy) {
    const double dot = vx * wx + vy * wy, cross = vx * wy - vy * wx;
    return (dot > 0.0) & (cross * cross <= t * t * dot * dot);
  };
  if (!(surely(w1x, w1y) & surely(w2x, w2y) & surely(w3x, w3y))) {
    const double ct = std::cos(t), cc = ct * std::abs(ct);
    auto within = [&](double wx, double wy) {
      const double dot = vx * wx + vy * wy, cross = vx * wy - vy * wx;
      return dot * std::abs(dot) >= cc * (dot * dot + cross * cross);
    };
    if (!(within(w1x, w1y) && within(w2x, w2y) && within(w3x, w3y))) {
      r.status = TotalStatus::kInconsistent;
      r.message = "a bearing reprojected from the fix is off by more than the tolerance: the bearings are not of one pose";
      return r;
    }
  }
  r.message = "ok";
  return r;
}

std::array<double, 3> TotalResiduals(const std::array<Eigen::Vector2d, 3>& beacons_m,
                                     const std::array<double, 3>& bearings_rad, const TotalResult& fix) {
  std::array<double, 3> res;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d d = beacons_m[i] - fix.pos_m;
    res[i] = d.squaredNorm() > 0.0 ? WrapPi(bearings_rad[i] - (std::atan2(d.y(), d.x()) - fix.heading_rad)) : NAN;
  }
  return res;
}

}  // namespace beams
