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

// two lanes of doubles (GCC and Clang vector extensions: SSE2 on x86-64) and their bits;
// every helper below takes a double or a V2, so that the one-pose and the two-pose paths
// run the same operations in the same order (the same numbers).
using V2 = double __attribute__((vector_size(16)));
using U2 = uint64_t __attribute__((vector_size(16)));

inline uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }
inline double Real(uint64_t b) { return std::bit_cast<double>(b); }
inline U2 Bits(V2 x) { return std::bit_cast<U2>(x); }
inline V2 Real(U2 b) { return std::bit_cast<V2>(b); }
constexpr uint64_t kSignBit = uint64_t{1} << 63;

// all ones where the sign bit is set (-0 and negative NaN included).
template <class U>
U SignMask(U bits) {
  return -(bits >> 63);
}
// all ones where a < b.
inline uint64_t Less(double a, double b) { return uint64_t{0} - static_cast<uint64_t>(a < b); }
inline U2 Less(V2 a, V2 b) { return std::bit_cast<U2>(a < b); }
inline uint64_t LessEq(double a, double b) { return uint64_t{0} - static_cast<uint64_t>(a <= b); }
inline U2 LessEq(V2 a, V2 b) { return std::bit_cast<U2>(a <= b); }
// std::max, std::min and std::abs: (a < b) ? b : a, (b < a) ? b : a, the sign bit cleared.
inline double Max(double a, double b) { return std::max(a, b); }
inline double Min(double a, double b) { return std::min(a, b); }
inline double Abs(double x) { return std::abs(x); }
inline V2 Max(V2 a, V2 b) {
  const U2 m = Less(a, b);
  return Real((Bits(b) & m) | (Bits(a) & ~m));
}
inline V2 Min(V2 a, V2 b) {
  const U2 m = Less(b, a);
  return Real((Bits(b) & m) | (Bits(a) & ~m));
}
inline V2 Abs(V2 x) { return Real(Bits(x) & ~kSignBit); }

// sin and cos of two angles at once (packed), to within an ulp or two for |x| < 1e6:
// x = n pi/2 + r with |r| <= pi/4 (pi/2 in two parts, Cody-Waite), then the Taylor series
// of sin to r^15 and of cos to r^16 (truncation below 7e-17 on |r| <= pi/4), by Estrin's
// scheme, and the quadrant of n, without branches (random bearings would mispredict them).
[[gnu::always_inline]] inline void SinCos2(V2 x, V2* s, V2* c) {
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  constexpr double kTwoOverPi = 0.636619772367581343076;
  // round to nearest by the 1.5 * 2^52 shift (exact for |x| < 2^50): the low bits of the
  // shifted sum are n in two's complement.
  constexpr double kShift = 6755399441055744.0;
  const V2 shifted = x * kTwoOverPi + kShift;
  const V2 n = shifted - kShift;
  const V2 r = (x - n * kPio2Hi) - n * kPio2Lo;
  const V2 z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r / r = sum (-z)^k / (2k+1)!, cos r = sum (-z)^k / (2k)!, k = 0..7 / 0..8.
  const V2 ps = ((1.0 - z * (1.0 / 6)) + z2 * (1.0 / 120 - z * (1.0 / 5040))) +
                z4 * ((1.0 / 362880 - z * (1.0 / 39916800)) + z2 * (1.0 / 6227020800 - z * (1.0 / 1307674368000)));
  const V2 pc = ((1.0 - z * 0.5) + z2 * (1.0 / 24 - z * (1.0 / 720))) +
                z4 * ((1.0 / 40320 - z * (1.0 / 3628800)) + z2 * (1.0 / 479001600 - z * (1.0 / 87178291200)) +
                      z4 * (1.0 / 20922789888000));
  const V2 sr = r * ps;
  // odd quadrants swap sine and cosine, quadrants 2-3 negate the sine, 1-2 the cosine.
  const U2 q = Bits(shifted);
  const U2 swap = -(q & 1);
  const U2 bs = Bits(sr), bc = Bits(pc);
  *s = Real(((bs & ~swap) | (bc & swap)) ^ ((q & 2) << 62));
  *c = Real(((bc & ~swap) | (bs & swap)) ^ (((q + 1) & 2) << 62));
}

// the k/8 nearest lo / hi (from a single-precision ratio: an error there only makes the
// reduced argument a little larger; 0 at the origin) and atan(k/8).
inline void NearestEighth(double lo, double hi, double* ck, double* atan_k) {
  static constexpr double kAtanK8[9] = {0.0, 0.12435499454676144, 0.24497866312686414, 0.35877067027057225,
                                        0.46364760900080609, 0.55859931534356244, 0.64350110879328437,
                                        0.71882999962162453, 0.78539816339744828};
  const float hf = static_cast<float>(hi);
  const float eighths = 8.0f * static_cast<float>(lo) / std::max(hf, std::numeric_limits<float>::min()) + 0.5f;
  // in [0.5, 8.5] but for a NaN or an infinity (a lane Total answers alone).
  const int k = eighths >= 0.5f && eighths <= 8.5f ? static_cast<int>(eighths) : 0;
  *ck = 0.125 * k;
  *atan_k = kAtanK8[k];
}
inline void NearestEighth(V2 lo, V2 hi, V2* ck, V2* atan_k) {
  for (int i = 0; i < 2; ++i) {
    double c = 0.0, a = 0.0;
    NearestEighth(lo[i], hi[i], &c, &a);
    (*ck)[i] = c;
    (*atan_k)[i] = a;
  }
}

// atan2 to within an ulp or two, without branches: the ratio t = min/max in [0, 1] is
// reduced by the nearest k/8, atan t = atan(k/8) + atan u with u = (min - max k/8) /
// (max + min k/8), |u| <= 1/16, whose Taylor series to u^11 is exact to 2e-17; then the
// octant by sign flips.
template <class T>
[[gnu::always_inline]] inline T Atan2(T y, T x) {
  const T ax = Abs(x), ay = Abs(y);
  const T hi = Max(ax, ay), lo = Min(ax, ay);
  T ck{}, atan_k{};
  NearestEighth(lo, hi, &ck, &atan_k);
  const T den = hi + ck * lo;
  const T tiny = T{} + std::numeric_limits<double>::min();
  const T u = (lo - ck * hi) / Max(den, tiny);  // 0 at the origin
  const T z = u * u, z2 = z * z;
  const T p = (1.0 - z * (1.0 / 3)) + z2 * ((1.0 / 5 - z * (1.0 / 7)) + z2 * (1.0 / 9 - z * (1.0 / 11)));
  T a = atan_k + u * p;
  // |y| > |x|: pi/2 - a; x < 0: pi - a; y < 0: -a.
  const auto swap = Less(ax, ay);
  a = Real(Bits(a) ^ (swap & kSignBit)) + Real(Bits(0.5 * kPi) & swap);
  const auto left = SignMask(Bits(x));
  a = Real(Bits(a) ^ (left & kSignBit)) + Real(Bits(kPi) & left);
  return Real(Bits(a) ^ (Bits(y) & kSignBit));
}

// h + 2 pi while h < 0, twice at most, without branches.
template <class T>
T AddTurnsBelowZero(T h) {
  for (int i = 0; i < 2; ++i) h += Real(Bits(kTwoPi) & SignMask(Bits(h)));
  return h;
}

// beacons 1 and 3 relative to beacon 2, the reference of the construction.
struct Frame {
  double x1, y1, x3, y3;
  double scale;  // the beacons' spread
};

// the fix from the sines and cosines of a12 and a23 (one pose, or two in lanes): position
// relative to beacon 2, reliability, heading, and what the checks need.
template <class T>
struct Core {
  T d2, s1223;            // the on-circle test: d2 against s1223
  T px, py, reliability;  // robot - beacon 2
  T heading;              // after AddTurnsBelowZero
  T vx, vy, w1x, w1y, w2x, w2y, w3x, w3y;  // the reprojection test
};

template <class T>
[[gnu::always_inline]] inline Core<T> Solve(const Frame& f, T a1, T s12, T c12, T s23, T c23) {
  const double x1 = f.x1, y1 = f.y1, x3 = f.x3, y3 = f.y3;
  Core<T> o;
  // the doubled centres of circles 12 and 23 (relative to beacon 2) times their sine: the
  // paper's x'_ij = x + T_ij y with T_ij = c_ij / s_ij, never divided out.
  const T X12 = s12 * x1 + c12 * y1, Y12 = s12 * y1 - c12 * x1;
  const T X23 = s23 * x3 - c23 * y3, Y23 = s23 * y3 + c23 * x3;
  // their difference d times s12 s23, formed before any product: near the beacons' circle
  // the centres nearly meet and d is what is left.
  const T dx = X23 * s12 - X12 * s23, dy = Y23 * s12 - Y12 * s23;
  o.d2 = dx * dx + dy * dy;
  o.s1223 = s12 * s23;
  // the robot is beacon 2 mirrored across the line of the centres: with n = (-dy, dx) its
  // normal, robot = n (n . c) / |n|^2 for either centre c. s12 times the form of centre 12
  // plus s23 times that of centre 23 stays finite when either sine vanishes:
  // robot = n m / den with m and den > 0 below.
  const T m = dx * (s12 * Y12 + s23 * Y23) - dy * (s12 * X12 + s23 * X23);
  const T den = (s12 * s12 + s23 * s23) * o.d2;
  const T inv = 1.0 / den;
  o.px = -dy * m * inv;
  o.py = dx * m * inv;
  // a31 = a1 - a3 = -(a12 + a23); the paper's k'31 = K31 / s31 and D = k'31 |d|^2 / (n . c).
  const T s31 = -(s12 * c23 + c12 * s23);
  const T c31 = c12 * c23 - s12 * s23;
  const T K31 = s31 * (x1 * x3 + y1 * y3) + c31 * (x1 * y3 - x3 * y1);
  o.reliability = Abs(m * o.s1223 * s31 / (den * K31));
  // heading: the directions to the beacons rotated back by their bearing (relative to
  // beacon 1) all point along heading + a1; their sum, weighted by distance (the position
  // error turns a far beacon's direction least), averages the three. All of it times den,
  // which changes no direction and keeps the division off the heading's path.
  const T qx = -dy * m, qy = dx * m;  // robot - beacon 2, times den
  o.w1x = x1 * den - qx;
  o.w1y = y1 * den - qy;
  o.w2x = -(qx * c12 + qy * s12);  // (beacon 2 - robot) exp(-i a12)
  o.w2y = qx * s12 - qy * c12;
  const T u3x = x3 * den - qx, u3y = y3 * den - qy;
  o.w3x = u3x * c31 - u3y * s31;  // (beacon 3 - robot) exp(i a31)
  o.w3y = u3y * c31 + u3x * s31;
  o.vx = o.w1x + o.w2x + o.w3x;
  o.vy = o.w1y + o.w2y + o.w3y;
  o.heading = AddTurnsBelowZero(Atan2(o.vy, o.vx) - a1);
  return o;
}

// reprojection: bearing i is off by at most t when its rotated direction w_i makes an
// angle of at most t with v. Sufficient (tan t >= t): v . w > 0 and |v x w| <= t v . w.
template <class T>
auto Surely(const Core<T>& o, double t) {
  auto one = [&](T wx, T wy) {
    const T dot = o.vx * wx + o.vy * wy, cross = o.vx * wy - o.vy * wx;
    return Less(T{}, dot) & LessEq(cross * cross, t * t * dot * dot);
  };
  return one(o.w1x, o.w1y) & one(o.w2x, o.w2y) & one(o.w3x, o.w3y);
}

// the on-circle test passed: d2 > (tolerance scale s12 s23)^2.
template <class T>
auto OffCircle(const Core<T>& o, double scale) {
  return Less(kTotalCircleTolerance * kTotalCircleTolerance * scale * scale * o.s1223 * o.s1223, o.d2);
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
  V2 sn, cs;
  SinCos2(V2{a12, a23}, &sn, &cs);
  const Frame f{x1, y1, x3, y3, std::max({std::abs(x1), std::abs(y1), std::abs(x3), std::abs(y3)})};
  const Core<double> o = Solve(f, a1, sn[0], cs[0], sn[1], cs[1]);
  if (!OffCircle(o, f.scale)) {
    r.status = TotalStatus::kOnCircle;
    r.message = "the robot is on the circle (or line) through the three beacons: no unique position";
    r.reliability = INFINITY;
    return r;
  }
  r.pos_m = Eigen::Vector2d(b2.x() + o.px, b2.y() + o.py);
  r.reliability = o.reliability;
  double h = o.heading;
  if (!(h >= 0.0 && h < kTwoPi)) h = WrapTwoPi(h);
  r.heading_rad = h;
  // exact reprojection test, (v . w) |v . w| >= cos t |cos t| |v|^2 |w|^2, tried only when
  // the sufficient one fails.
  const double t = options.max_residual_rad;
  if (!Surely(o, t)) {
    const double ct = std::cos(t), cc = ct * std::abs(ct);
    auto within = [&](double wx, double wy) {
      const double dot = o.vx * wx + o.vy * wy, cross = o.vx * wy - o.vy * wx;
      return dot * std::abs(dot) >= cc * (dot * dot + cross * cross);
    };
    if (!(within(o.w1x, o.w1y) && within(o.w2x, o.w2y) && within(o.w3x, o.w3y))) {
      r.status = TotalStatus::kInconsistent;
      r.message = "a bearing reprojected from the fix is off by more than the tolerance: the bearings are not of one pose";
      return r;
    }
  }
  r.message = "ok";
  return r;
}

void TotalBatch(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>* bearings_rad, size_t n,
                TotalResult* out, const TotalOptions& options) {
  const Eigen::Vector2d& b1 = beacons_m[0];
  const Eigen::Vector2d& b2 = beacons_m[1];
  const Eigen::Vector2d& b3 = beacons_m[2];
  const double x1 = b1.x() - b2.x(), y1 = b1.y() - b2.y();
  const double x3 = b3.x() - b2.x(), y3 = b3.y() - b2.y();
  const double spread = (x1 + y1) + (x3 + y3);
  const bool coincident = (x1 == 0.0 && y1 == 0.0) || (x3 == 0.0 && y3 == 0.0) || (x1 == x3 && y1 == y3);
  size_t i = 0;
  if (std::isfinite(spread) && !coincident) {
    const Frame f{x1, y1, x3, y3, std::max({std::abs(x1), std::abs(y1), std::abs(x3), std::abs(y3)})};
    const double t = options.max_residual_rad;
    // two sets at a time; a set that fails a check the common case passes (a NaN, the
    // circle, a heading to wrap, the sufficient reprojection test) is done alone by Total.
    for (; i + 2 <= n; i += 2) {
      const std::array<double, 3>& p = bearings_rad[i];
      const std::array<double, 3>& q = bearings_rad[i + 1];
      const V2 a1{p[0], q[0]}, a2{p[1], q[1]}, a3{p[2], q[2]};
      const V2 a12 = a2 - a1, a23 = a3 - a2;
      const V2 sum = spread + ((a12 + a23) + a1);
      V2 s12, c12, s23, c23;
      SinCos2(a12, &s12, &c12);
      SinCos2(a23, &s23, &c23);
      const Core<V2> o = Solve(f, a1, s12, c12, s23, c23);
      const U2 good = std::bit_cast<U2>(sum - sum == 0.0) & OffCircle(o, f.scale) & LessEq(V2{}, o.heading) &
                      Less(o.heading, V2{} + kTwoPi) & Surely(o, t);
      for (int k = 0; k < 2; ++k) {
        TotalResult& r = out[i + static_cast<size_t>(k)];
        if (!good[k]) {
          r = Total(beacons_m, bearings_rad[i + static_cast<size_t>(k)], options);
          continue;
        }
        r.status = TotalStatus::kOk;
        r.message = "ok";
        r.pos_m = Eigen::Vector2d(b2.x() + o.px[k], b2.y() + o.py[k]);
        r.heading_rad = o.heading[k];
        r.reliability = o.reliability[k];
      }
    }
  }
  for (; i < n; ++i) out[i] = Total(beacons_m, bearings_rad[i], options);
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
