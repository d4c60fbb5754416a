#include "total.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include "units.h"

namespace beams {

namespace {

// two lanes of doubles (GCC and Clang vector extensions: SSE2 on x86-64) and their bits.
using V2 = double __attribute__((vector_size(16)));
using U2 = uint64_t __attribute__((vector_size(16)));

// two values of a lane type, for two poses at once: a pair of what one pose keeps in the
// two lanes of a V2 (the x and y of a vector, or the 12 and 23 of a bearing difference).
// Every helper below takes a double or a V2 and a V2 or a Two<V2> alike, so that the
// one-pose and the two-pose paths run the same operations on every value (the same numbers).
template <class L>
struct Two {
  L a, b;
};
template <class L>
Two<L> operator+(Two<L> p, Two<L> q) {
  return {p.a + q.a, p.b + q.b};
}
template <class L>
Two<L> operator-(Two<L> p, Two<L> q) {
  return {p.a - q.a, p.b - q.b};
}
template <class L>
Two<L> operator*(Two<L> p, Two<L> q) {
  return {p.a * q.a, p.b * q.b};
}
template <class L>
Two<L> operator&(Two<L> p, Two<L> q) {
  return {p.a & q.a, p.b & q.b};
}

// the pair of a lane type: V2 for one pose, Two<V2> for two.
template <class T>
struct PairOf {
  using type = Two<T>;
};
template <>
struct PairOf<double> {
  using type = V2;
};
template <class T>
using Pair = typename PairOf<T>::type;

inline double Lane0(V2 p) { return p[0]; }
inline double Lane1(V2 p) { return p[1]; }
inline uint64_t Lane0(U2 p) { return p[0]; }
inline uint64_t Lane1(U2 p) { return p[1]; }
template <class L>
L Lane0(Two<L> p) {
  return p.a;
}
template <class L>
L Lane1(Two<L> p) {
  return p.b;
}
inline V2 Splat(double x) { return V2{x, x}; }
inline Two<V2> Splat(V2 x) { return {x, x}; }
// {p0, q0}, {p1, q1} and {p1, p0}.
inline V2 Lo(V2 p, V2 q) { return __builtin_shufflevector(p, q, 0, 2); }
inline V2 Hi(V2 p, V2 q) { return __builtin_shufflevector(p, q, 1, 3); }
inline V2 Swap(V2 p) { return __builtin_shufflevector(p, p, 1, 0); }
template <class L>
Two<L> Lo(Two<L> p, Two<L> q) {
  return {p.a, q.a};
}
template <class L>
Two<L> Hi(Two<L> p, Two<L> q) {
  return {p.b, q.b};
}
template <class L>
Two<L> Swap(Two<L> p) {
  return {p.b, p.a};
}
inline U2 Bits(V2 x) { return std::bit_cast<U2>(x); }
inline V2 Real(U2 b) { return std::bit_cast<V2>(b); }
constexpr uint64_t kSignBit = uint64_t{1} << 63;

// {-p0, p1} and {p0, -p1} (a sign flip, one xor for a V2).
inline V2 NegLane0(V2 p) { return Real(Bits(p) ^ U2{kSignBit, 0}); }
inline V2 NegLane1(V2 p) { return Real(Bits(p) ^ U2{0, kSignBit}); }
inline Two<V2> NegLane0(Two<V2> p) { return {-p.a, p.b}; }
inline Two<V2> NegLane1(Two<V2> p) { return {p.a, -p.b}; }
// {-p1, p0}: the vector turned by a quarter turn.
template <class P>
P Perp(P p) {
  return NegLane0(Swap(p));
}

// all ones where the sign bit is set (-0 and negative NaN included).
template <class U>
U SignMask(U bits) {
  return -(bits >> 63);
}
// all ones where a < b.
inline uint64_t Less(double a, double b) { return uint64_t{0} - static_cast<uint64_t>(a < b); }
inline U2 Less(V2 a, V2 b) { return std::bit_cast<U2>(a < b); }
inline Two<U2> Less(Two<V2> a, Two<V2> b) { return {Less(a.a, b.a), Less(a.b, b.b)}; }
inline U2 LessEq(V2 a, V2 b) { return std::bit_cast<U2>(a <= b); }
// std::max, std::min and std::abs: (a < b) ? b : a, (b < a) ? b : a, the sign bit cleared.
inline double Max(double a, double b) { return std::max(a, b); }
inline double Abs(double x) { return std::abs(x); }
inline V2 Max(V2 a, V2 b) { return a < b ? b : a; }
inline V2 Min(V2 a, V2 b) { return b < a ? b : a; }
inline V2 Abs(V2 x) { return Real(Bits(x) & ~kSignBit); }
inline Two<V2> Abs(Two<V2> x) { return {Abs(x.a), Abs(x.b)}; }

// a constant table seen through a pointer the compiler cannot follow: GCC 12 builds every
// splatted vector constant from a scalar load and a shuffle (two instructions); an entry of
// the table is one memory operand.
template <class E>
const E* Opaque(const E* table) {
  asm("" : "+r"(table));
  return table;
}

// each of `values` in both lanes (a table for Opaque).
template <size_t N>
struct alignas(16) LaneTable {
  V2 v[N];
};
template <size_t N>
constexpr LaneTable<N> BothLanes(const double (&values)[N]) {
  LaneTable<N> t{};
  for (size_t i = 0; i < N; ++i) t.v[i] = V2{values[i], values[i]};
  return t;
}

// sin and cos of two angles at once (packed), to within an ulp or two for |x| < 1e6:
// x = n pi/2 + r with |r| <= pi/4 (pi/2 in two parts, Cody-Waite), then the Taylor series
// of sin to r^15 and of cos to r^16 (truncation below 7e-17 on |r| <= pi/4), by Estrin's
// scheme, and the quadrant of n, without branches (random bearings would mispredict them).
[[gnu::always_inline]] inline void SinCos2(V2 x, V2* s, V2* c) {
  // first 33 bits of pi/2, pi/2 minus those, 2/pi; the round to nearest by the 1.5 * 2^52
  // shift (exact for |x| < 2^50): the low bits of the shifted sum are n in two's complement.
  // sin r / r = sum (-z)^k / (2k+1)!, cos r = sum (-z)^k / (2k)!, k = 0..7 / 0..8, each
  // c - z k as c + z (-k) (the same number; one instruction fewer).
  enum { kPio2Hi, kPio2Lo, kTwoOverPi, kShift, kOne, kS3, kS5, kS7, kS9, kS11, kS13, kS15,
         kHalf, kC4, kC6, kC8, kC10, kC12, kC14, kC16, kCount };
  static constexpr double kValue[kCount] = {
      1.57079632673412561417e+00, 6.07710050650619224932e-11, 0.636619772367581343076, 6755399441055744.0,
      1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800, -1.0 / 1307674368000,
      -0.5, 1.0 / 24, -1.0 / 720, 1.0 / 40320, -1.0 / 3628800, 1.0 / 479001600, -1.0 / 87178291200,
      1.0 / 20922789888000};
  static constexpr LaneTable<kCount> kTable = BothLanes(kValue);
  const V2* k = Opaque(kTable.v);
  const V2 shifted = x * k[kTwoOverPi] + k[kShift];
  const V2 n = shifted - k[kShift];
  const V2 r = (x - n * k[kPio2Hi]) - n * k[kPio2Lo];
  const V2 z = r * r, z2 = z * z, z4 = z2 * z2;
  const V2 ps = ((k[kOne] + z * k[kS3]) + z2 * (k[kS5] + z * k[kS7])) +
                z4 * ((k[kS9] + z * k[kS11]) + z2 * (k[kS13] + z * k[kS15]));
  const V2 pc = ((k[kOne] + z * k[kHalf]) + z2 * (k[kC4] + z * k[kC6])) +
                z4 * ((k[kC8] + z * k[kC10]) + z2 * (k[kC12] + z * k[kC14]) + z4 * k[kC16]);
  const V2 sr = r * ps;
  // odd quadrants swap sine and cosine, quadrants 2-3 negate the sine, 1-2 the cosine.
  const U2 q = Bits(shifted);
  const U2 bs = Bits(sr), bc = Bits(pc);
  const U2 swapped = (bs ^ bc) & -(q & 1);
  *s = Real(bs ^ swapped ^ ((q & 2) << 62));
  *c = Real(bc ^ swapped ^ (((q + 1) & 2) << 62));
}
inline void SinCos(V2 x, V2* s, V2* c) { SinCos2(x, s, c); }
inline void SinCos(Two<V2> x, Two<V2>* s, Two<V2>* c) {
  SinCos2(x.a, &s->a, &c->a);
  SinCos2(x.b, &s->b, &c->b);
}

// the k/8 nearest lo / hi (from a single-precision ratio: an error there only makes the
// reduced argument a little larger; 0 at the origin) and atan(k/8).
inline void NearestEighth(double lo, double hi, double* ck, double* atan_k) {
  // k/8 and atan(k/8) for k = 0..8, and 9 for k = 0 again.
  static constexpr struct {
    double ck[10], atan_k[10];
    float nine;
  } kTable = {{0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0, 0.0},
              {0.0, 0.12435499454676144, 0.24497866312686414, 0.35877067027057225, 0.46364760900080609,
               0.55859931534356244, 0.64350110879328437, 0.71882999962162453, 0.78539816339744828, 0.0},
              9.0f};
  const auto* t = Opaque(&kTable);
  const float hf = static_cast<float>(hi);
  const float eighths = 8.0f * static_cast<float>(lo) / std::max(hf, std::numeric_limits<float>::min()) + 0.5f;
  // in [0.5, 8.5] but for an infinity or a NaN (8 lo beyond the float range, a NaN or an
  // infinite lo or hi), which the minimum with 9 ((b < a) ? b : a) takes to 9 (the 9 read
  // from the hidden table: a known one would make the compiler branch on the result).
  const int64_t k = static_cast<int64_t>(std::min(t->nine, eighths));
  *ck = t->ck[k];
  *atan_k = t->atan_k[k];
}
// the first kLanes lanes of two (the rest 0).
template <int kLanes>
void NearestEighth(V2 lo, V2 hi, V2* ck, V2* atan_k) {
  *ck = V2{};
  *atan_k = V2{};
  for (int i = 0; i < kLanes; ++i) {
    double c = 0.0, a = 0.0;
    NearestEighth(lo[i], hi[i], &c, &a);
    (*ck)[i] = c;
    (*atan_k)[i] = a;
  }
}

// atan2 to within an ulp or two, without branches, in the first kLanes lanes: the ratio
// t = min/max in [0, 1] is reduced by the nearest k/8, atan t = atan(k/8) + atan u with
// u = (min - max k/8) / (max + min k/8), |u| <= 1/16, whose Taylor series to u^11 is exact
// to 2e-17 (c - z k written c + z (-k)); then the octant by sign flips.
template <int kLanes>
[[gnu::always_inline]] inline V2 Atan2(V2 y, V2 x) {
  enum { kOne, kA3, kA5, kA7, kA9, kA11, kTiny, kHalfPi, kPiBits, kCount };
  static constexpr double kValue[kCount] = {1.0,      -1.0 / 3, 1.0 / 5, -1.0 / 7, 1.0 / 9, -1.0 / 11,
                                            std::numeric_limits<double>::min(), 0.5 * kPi, kPi};
  static constexpr LaneTable<kCount> kTable = BothLanes(kValue);
  const V2* k = Opaque(kTable.v);
  const V2 ax = Abs(x), ay = Abs(y);
  const V2 hi = Max(ax, ay), lo = Min(ax, ay);
  V2 ck, atan_k;
  NearestEighth<kLanes>(lo, hi, &ck, &atan_k);
  const V2 den = hi + ck * lo;
  const V2 u = (lo - ck * hi) / Max(den, k[kTiny]);  // 0 at the origin
  const V2 z = u * u, z2 = z * z;
  const V2 p = (k[kOne] + z * k[kA3]) + z2 * ((k[kA5] + z * k[kA7]) + z2 * (k[kA9] + z * k[kA11]));
  V2 a = atan_k + u * p;
  // |y| > |x| (lo < |y|): pi/2 - a; x < 0: pi - a; y < 0: -a.
  const U2 swap = Less(lo, ay);
  a = Real(Bits(a) ^ (swap & kSignBit)) + Real(Bits(k[kHalfPi]) & swap);
  const U2 left = SignMask(Bits(x));
  a = Real(Bits(a) ^ (left & kSignBit)) + Real(Bits(k[kPiBits]) & left);
  return Real(Bits(a) ^ (Bits(y) & kSignBit));
}

// h + 2 pi while h < 0, twice at most, without branches.
inline V2 AddTurnsBelowZero(V2 h) {
  for (int i = 0; i < 2; ++i) h += Real(Bits(V2{} + kTwoPi) & SignMask(Bits(h)));
  return h;
}

// the heading from v = (vx, vy) and a1: atan2(vy, vx) - a1 in [0, 2 pi) (but for a wrong
// or huge a1). One pose: v in one V2, the work in its lane 0.
inline double Heading(V2 v, double a1) { return AddTurnsBelowZero(Atan2<1>(Swap(v), v) - a1)[0]; }
inline V2 Heading(Two<V2> v, V2 a1) { return AddTurnsBelowZero(Atan2<2>(v.b, v.a) - a1); }

// beacons 1 and 3 relative to beacon 2, the reference of the construction, in the pairs
// the construction takes.
template <class T>
struct Frame {
  Pair<T> p1, p3;      // {x1, y1}, {x3, y3}
  Pair<T> x13, y13;    // {x1, x3}, {y1, y3}
  Pair<T> y1m3, mx13;  // {y1, -y3}, {-x1, x3}
  T dot13, cross13;    // x1 x3 + y1 y3, x1 y3 - x3 y1
  T circle;            // (tolerance spread)^2, the spread the largest |coordinate|
};

inline Frame<double> MakeFrame(V2 p1, V2 p3) {
  Frame<double> f;
  f.p1 = p1;
  f.p3 = p3;
  f.x13 = Lo(p1, p3);
  f.y13 = Hi(p1, p3);
  f.y1m3 = NegLane1(f.y13);
  f.mx13 = NegLane0(f.x13);
  const V2 dot = p1 * p3, cross = p1 * Swap(p3);
  f.dot13 = Lane0(dot) + Lane1(dot);
  f.cross13 = Lane0(cross) - Lane1(cross);
  const V2 spread = Max(Abs(p1), Abs(p3));
  const double scale = Max(Lane0(spread), Lane1(spread));
  f.circle = kTotalCircleTolerance * kTotalCircleTolerance * scale * scale;
  return f;
}
// the same frame in both lanes.
inline Two<V2> Widen(V2 p) { return {Splat(p[0]), Splat(p[1])}; }
inline Frame<V2> Widen(const Frame<double>& f) {
  return {Widen(f.p1),    Widen(f.p3),     Widen(f.x13),      Widen(f.y13),   Widen(f.y1m3),
          Widen(f.mx13), Splat(f.dot13), Splat(f.cross13), Splat(f.circle)};
}

// the fix from the sines and cosines of a12 and a23 (one pose, or two in lanes): position
// relative to beacon 2, reliability, the heading's direction, and what the checks need.
template <class T>
struct Core {
  T d2, s1223;  // the on-circle test: d2 against s1223
  Pair<T> p;    // robot - beacon 2
  T reliability;
  Pair<T> v, w1, w2, w3;  // v along heading + a1 (Heading); w1..w3 the reprojection test
};

// sn = {s12, s23}, cs = {c12, c23}.
template <class T>
[[gnu::always_inline]] inline Core<T> Solve(const Frame<T>& f, Pair<T> sn, Pair<T> cs) {
  using P = Pair<T>;
  Core<T> o;
  // the doubled centres of circles 12 and 23 (relative to beacon 2) times their sine: the
  // paper's x'_ij = x + T_ij y with T_ij = c_ij / s_ij, never divided out:
  // X12 = s12 x1 + c12 y1, Y12 = s12 y1 - c12 x1, X23 = s23 x3 - c23 y3, Y23 = s23 y3 + c23 x3.
  const P x = sn * f.x13 + cs * f.y1m3;  // {X12, X23}
  const P y = sn * f.y13 + cs * f.mx13;  // {Y12, Y23}
  // their difference d times s12 s23, formed before any product: near the beacons' circle
  // the centres nearly meet and d is what is left. dx = X23 s12 - X12 s23, dy likewise.
  const P sw = Swap(sn);
  const P xs = x * sw, ys = y * sw;
  const P d = Hi(xs, ys) - Lo(xs, ys);  // {dx, dy}
  const P dd = d * d;
  o.d2 = Lane0(dd) + Lane1(dd);
  const P c23s23 = Hi(cs, sn);
  const P products = Lo(cs, sn) * c23s23;  // {c12 c23, s12 s23}
  o.s1223 = Lane1(products);
  // the robot is beacon 2 mirrored across the line of the centres: with n = (-dy, dx) its
  // normal, robot = n (n . c) / |n|^2 for either centre c. s12 times the form of centre 12
  // plus s23 times that of centre 23 stays finite when either sine vanishes:
  // robot = n m / den with m = dx (s12 Y12 + s23 Y23) - dy (s12 X12 + s23 X23) and den > 0.
  const P sy = sn * y, sx = sn * x;
  const P dm = d * (Lo(sy, sx) + Hi(sy, sx));
  const T m = Lane0(dm) - Lane1(dm);
  const P ss = sn * sn;
  const T den = (Lane0(ss) + Lane1(ss)) * o.d2;
  const T inv = 1.0 / den;
  const P q = Perp(d) * Splat(m);  // robot - beacon 2, times den
  o.p = q * Splat(inv);
  // a31 = a1 - a3 = -(a12 + a23); the paper's k'31 = K31 / s31 and D = k'31 |d|^2 / (n . c).
  const P cross = Lo(sn, cs) * c23s23;  // {s12 c23, c12 s23}
  const T s31 = -(Lane0(cross) + Lane1(cross));
  const T c31 = Lane0(products) - o.s1223;
  const T K31 = s31 * f.dot13 + c31 * f.cross13;
  o.reliability = Abs(m * o.s1223 * s31 / (den * K31));
  // heading: the directions to the beacons rotated back by their bearing (relative to
  // beacon 1) all point along heading + a1; their sum, weighted by distance (the position
  // error turns a far beacon's direction least), averages the three. All of it times den,
  // which changes no direction and keeps the division off the heading's path.
  const P dn = Splat(den);
  o.w1 = f.p1 * dn - q;
  // (beacon 2 - robot) exp(-i a12) = {-(qx c12 + qy s12), qx s12 - qy c12}.
  const T c12 = Lane0(cs), s12 = Lane0(sn);
  o.w2 = NegLane0(q * NegLane1(Splat(c12)) + Swap(q) * Splat(s12));
  // (beacon 3 - robot) exp(i a31) = {u3x c31 - u3y s31, u3y c31 + u3x s31}.
  const P u3 = f.p3 * dn - q;
  o.w3 = u3 * Splat(c31) + Swap(u3) * NegLane0(Splat(s31));
  o.v = o.w1 + o.w2 + o.w3;
  return o;
}

// reprojection: bearing i is off by at most t when its rotated direction w_i makes an
// angle of at most t with v. Sufficient (tan t >= t): |v x w| < t v . w (so v . w > 0).
// w1 and w2 in the two lanes of a pair, w3 in both lanes of another.
template <class T>
auto Surely(const Core<T>& o, T t) {
  using P = Pair<T>;
  const P vx = Splat(Lane0(o.v)), vy = Splat(Lane1(o.v)), tt = Splat(t);
  auto within = [&](P wx, P wy) {
    const P dot = vx * wx + vy * wy, cross = vx * wy - vy * wx;
    return Less(Abs(cross), tt * dot);
  };
  const auto m = within(Lo(o.w1, o.w2), Hi(o.w1, o.w2)) & within(Splat(Lane0(o.w3)), Splat(Lane1(o.w3)));
  return Lane0(m) & Lane1(m);
}

// the on-circle test passed: d2 > (tolerance spread s12 s23)^2.
template <class T>
auto OffCircle(const Core<T>& o, const Frame<T>& f) {
  return Less(f.circle * o.s1223 * o.s1223, o.d2);
}

// (x1 + y1) + (x3 + y3): a NaN or an infinity in the beacons makes it NaN or infinite.
inline double Spread(V2 p1, V2 p3) {
  const V2 s = Lo(p1, p3) + Hi(p1, p3);
  return s[0] + s[1];
}
// ((x1 + y1) + (x3 + y3)) + ((a12 + a23) + a1) finite: no NaN or infinity anywhere.
inline bool Finite(V2 p1, V2 p3, V2 diff, double a1) {
  const V2 s = Lo(p1, p3) + Hi(p1, p3);
  const V2 sums = Lo(s, diff) + Hi(s, diff);  // {(x1 + y1) + (x3 + y3), a12 + a23}
  return std::isfinite(sums[0] + (sums[1] + a1));
}
// beacon 1 or 3 at beacon 2 (x and y both 0), or beacons 1 and 3 at one spot.
inline bool Coincident(V2 p1, V2 p3) {
  const U2 at2 = std::bit_cast<U2>(Lo(p1, p3) == 0.0) & std::bit_cast<U2>(Hi(p1, p3) == 0.0);
  const U2 same = std::bit_cast<U2>(p1 == p3);
  return (at2[0] | at2[1] | (same[0] & same[1])) != 0;
}
inline V2 Load(const Eigen::Vector2d& v) {
  V2 p;
  std::memcpy(&p, v.data(), sizeof p);
  return p;
}
// every field written at once (no store of the defaults first).
inline TotalResult Result(TotalStatus status, const char* message, V2 pos_m = V2{}, double heading_rad = 0.0,
                          double reliability = 0.0) {
  TotalResult r;
  r.status = status;
  r.message = message;
  std::memcpy(r.pos_m.data(), &pos_m, sizeof pos_m);
  r.heading_rad = heading_rad;
  r.reliability = reliability;
  return r;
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
  const V2 b2 = Load(beacons_m[1]);
  const double a1 = bearings_rad[0], a2 = bearings_rad[1], a3 = bearings_rad[2];
  // beacon coordinates relative to beacon 2; a NaN or an infinity anywhere makes their sum
  // with the bearing differences (and with a1, for the heading) NaN or infinite.
  const V2 p1 = Load(beacons_m[0]) - b2, p3 = Load(beacons_m[2]) - b2;
  const V2 diff = V2{a2, a3} - V2{a1, a2};  // {a12, a23}
  if (!Finite(p1, p3, diff, a1))
    return Result(TotalStatus::kInvalidInput, "a beacon coordinate or a bearing is not a finite number");
  const Frame<double> f = MakeFrame(p1, p3);
  // coincident beacons make x1 y3 - x3 y1 zero (so do beacons on a line: tried then).
  if (f.cross13 == 0.0 && Coincident(p1, p3))
    return Result(TotalStatus::kCoincidentBeacons, "two beacons are at the same spot");
  // sines and cosines of the bearing differences a12 = a2 - a1 and a23 = a3 - a2.
  V2 sn, cs;
  SinCos(diff, &sn, &cs);
  const Core<double> o = Solve(f, sn, cs);
  if (!OffCircle(o, f))
    return Result(TotalStatus::kOnCircle,
                  "the robot is on the circle (or line) through the three beacons: no unique position", V2{}, 0.0,
                  INFINITY);
  const V2 pos = b2 + o.p;
  // exact reprojection test, (v . w) |v . w| >= cos t |cos t| |v|^2 |w|^2, tried only when
  // the sufficient one fails.
  const double t = options.max_residual_rad;
  bool consistent = true;
  if (!Surely(o, t)) {
    const double ct = std::cos(t), cc = ct * std::abs(ct);
    auto within = [&](V2 w) {
      const double vx = Lane0(o.v), vy = Lane1(o.v), wx = Lane0(w), wy = Lane1(w);
      const double dot = vx * wx + vy * wy, cross = vx * wy - vy * wx;
      return dot * std::abs(dot) >= cc * (dot * dot + cross * cross);
    };
    consistent = within(o.w1) && within(o.w2) && within(o.w3);
  }
  // the heading last, the longest chain of dependent operations (the rest runs beside it).
  // Outside [0, 2 pi) (-0 included, which WrapTwoPi keeps): the bits of a double with its
  // sign clear grow with it.
  double h = Heading(o.v, a1);
  if (std::bit_cast<uint64_t>(h) >= std::bit_cast<uint64_t>(kTwoPi)) h = WrapTwoPi(h);
  if (!consistent)
    return Result(TotalStatus::kInconsistent,
                  "a bearing reprojected from the fix is off by more than the tolerance: the bearings are not of one "
                  "pose",
                  pos, h, o.reliability);
  return Result(TotalStatus::kOk, "ok", pos, h, o.reliability);
}

void TotalBatch(const std::array<Eigen::Vector2d, 3>& beacons_m, const std::array<double, 3>* bearings_rad, size_t n,
                TotalResult* out, const TotalOptions& options) {
  const V2 b2 = Load(beacons_m[1]);
  const V2 p1 = Load(beacons_m[0]) - b2, p3 = Load(beacons_m[2]) - b2;
  const double spread = Spread(p1, p3);
  size_t i = 0;
  if (std::isfinite(spread) && !Coincident(p1, p3)) {
    const Frame<V2> f = Widen(MakeFrame(p1, p3));
    const V2 t = V2{} + options.max_residual_rad;
    // two sets at a time; a set that fails a check the common case passes (a NaN, the
    // circle, a heading to wrap, the sufficient reprojection test) is done alone by Total.
    for (; i + 2 <= n; i += 2) {
      const std::array<double, 3>& p = bearings_rad[i];
      const std::array<double, 3>& q = bearings_rad[i + 1];
      const V2 a1{p[0], q[0]}, a2{p[1], q[1]}, a3{p[2], q[2]};
      const V2 a12 = a2 - a1, a23 = a3 - a2;
      const V2 sum = spread + ((a12 + a23) + a1);
      Two<V2> sn, cs;
      SinCos(Two<V2>{a12, a23}, &sn, &cs);
      const Core<V2> o = Solve(f, sn, cs);
      const V2 heading = Heading(o.v, a1);
      const U2 good = std::bit_cast<U2>(sum - sum == 0.0) & OffCircle(o, f) & LessEq(V2{}, heading) &
                      Less(heading, V2{} + kTwoPi) & Surely(o, t);
      for (int k = 0; k < 2; ++k) {
        TotalResult& r = out[i + static_cast<size_t>(k)];
        if (!good[k]) {
          r = Total(beacons_m, bearings_rad[i + static_cast<size_t>(k)], options);
          continue;
        }
        r.status = TotalStatus::kOk;
        r.message = "ok";
        r.pos_m = Eigen::Vector2d(b2[0] + o.p.a[k], b2[1] + o.p.b[k]);
        r.heading_rad = heading[k];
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
