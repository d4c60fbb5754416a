// ToTal (engine/total.h) against poses whose bearings are computed from the geometry, the
// paper's own cotangent formulas for D, and hand-made special cases.
#include "engine/onboard/total.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>
#include <random>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kPositionTolerance_m = 1e-9;
// exact bearings (double atan2 of the pose) anywhere on the EUROBOT table: the published
// form's worst over 10^6 poses is 0.61 nm, beams' 0.55 nm (docs/positioning.md).
constexpr double kExactBearingsTolerance_m = 10e-9;
constexpr double kHeadingTolerance_rad = 1e-9;
constexpr double kNearLineTolerance_m = 1e-6;

using Beacons = std::array<Eigen::Vector2d, 3>;

std::array<double, 3> Bearings(const Beacons& b, const Eigen::Vector2d& p, double heading) {
  std::array<double, 3> a;
  for (int i = 0; i < 3; ++i) a[i] = WrapTwoPi(std::atan2(b[i].y() - p.y(), b[i].x() - p.x()) - heading);
  return a;
}

double HeadingError(double a, double b) { return std::abs(WrapPi(a - b)); }

const Beacons kEurobot = {Eigen::Vector2d(-0.062, -0.062), Eigen::Vector2d(-0.062, 2.062), Eigen::Vector2d(3.062, 1.0)};

// the paper's algorithm as published (three cotangents, the power centre), for comparison:
// the position and the paper's D.
struct Published {
  Eigen::Vector2d pos_m;
  double d = 0.0;
};
Published PublishedTotal(const Beacons& b, const std::array<double, 3>& a) {
  const double x1 = b[0].x() - b[1].x(), y1 = b[0].y() - b[1].y();
  const double x3 = b[2].x() - b[1].x(), y3 = b[2].y() - b[1].y();
  const double t12 = 1.0 / std::tan(a[1] - a[0]), t23 = 1.0 / std::tan(a[2] - a[1]);
  const double t31 = (1.0 - t12 * t23) / (t12 + t23);
  const double x12 = x1 + t12 * y1, y12 = y1 - t12 * x1;
  const double x23 = x3 - t23 * y3, y23 = y3 + t23 * x3;
  const double x31 = (x3 + x1) + t31 * (y3 - y1), y31 = (y3 + y1) - t31 * (x3 - x1);
  const double k31 = x1 * x3 + y1 * y3 + t31 * (x1 * y3 - x3 * y1);
  const double d = (x12 - x23) * (y23 - y31) - (y12 - y23) * (x23 - x31);
  return {{b[1].x() + k31 * (y12 - y23) / d, b[1].y() + k31 * (x23 - x12) / d}, d};
}

// 200 000 random poses, the beacons' circle (through the table) included: within 10 nm
// wherever the published form is, and the published form is everywhere but on the circle.
TEST(Total, ExactBearingsWithinTenNanometresOnTheTable) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0.0, 3.0), y(0.0, 2.0), h(0.0, kTwoPi);
  constexpr int kPoses = 200000;
  int checked = 0, on_circle = 0, published_off = 0;
  double worst_m = 0.0, worst_reliability = 0.0;
  for (int t = 0; t < kPoses; ++t) {
    const Eigen::Vector2d p(x(rng), y(rng));
    const double heading = h(rng);
    const std::array<double, 3> a = Bearings(kEurobot, p, heading);
    const TotalResult r = Total(kEurobot, a);
    if (r.status == TotalStatus::kOnCircle) {
      ++on_circle;
      continue;
    }
    ASSERT_TRUE(r.ok()) << r.message << " at " << p.transpose();
    if ((PublishedTotal(kEurobot, a).pos_m - p).norm() > kExactBearingsTolerance_m) {
      ++published_off;
      continue;
    }
    ++checked;
    worst_m = std::max(worst_m, (r.pos_m - p).norm());
    worst_reliability = std::max(worst_reliability, r.reliability);
    ASSERT_LT((r.pos_m - p).norm(), kExactBearingsTolerance_m) << p.transpose() << " reliability " << r.reliability;
    ASSERT_LT(HeadingError(r.heading_rad, heading), kHeadingTolerance_rad);
    ASSERT_GE(r.heading_rad, 0.0);
    ASSERT_LT(r.heading_rad, kTwoPi);
  }
  EXPECT_EQ(checked + on_circle + published_off, kPoses);
  EXPECT_EQ(checked, kPoses) << on_circle << " on the circle, " << published_off << " where the published form is off";
  // the poses reach close to the circle (1/|D| large), where the former form lost 3-4 um.
  EXPECT_GT(worst_reliability, 1e6);
  RecordProperty("worst_nm", std::to_string(1e9 * worst_m));
}

TEST(Total, RecoversRandomPosesWithRandomBeaconsInAnyOrder) {
  // 4952 of the 5000 cases pass the gate with this seed.
  constexpr int kMinChecked = 4900;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 5.0), h(-10.0, 10.0);
  int checked = 0, refused = 0;
  for (int t = 0; t < 5000; ++t) {
    Beacons b = {Eigen::Vector2d(u(rng), u(rng)), Eigen::Vector2d(u(rng), u(rng)), Eigen::Vector2d(u(rng), u(rng))};
    const Eigen::Vector2d p(u(rng), u(rng));
    const double heading = h(rng);
    std::array<double, 3> a = Bearings(b, p, heading);
    // any branch of the bearings: add whole turns.
    a[1] += kTwoPi;
    a[2] -= 2.0 * kTwoPi;
    const TotalResult r = Total(b, a);
    refused += !r.ok();
    if (!r.ok() || r.reliability > 1e2) continue;
    ++checked;
    EXPECT_NEAR((r.pos_m - p).norm(), 0.0, kPositionTolerance_m);
    EXPECT_LT(HeadingError(r.heading_rad, heading), kHeadingTolerance_rad);
  }
  // random beacons in a 10 m square: a refusal needs three collinear beacons or a pose on
  // their circle (measure zero), and 1/|D| > 1e2 m^-2 is rare.
  EXPECT_EQ(refused, 0);
  EXPECT_GE(checked, kMinChecked);
}


// the range total.h states: the EUROBOT layout scaled from 1e-10 to 1e10 keeps the heading
// to 1e-9 rad and the position to 1e-9 of the scale (beyond 1e11 the atan2's single-precision
// first step overflows).
TEST(Total, AccurateFromTenNanoToTenGigaScale) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.2, 2.8), uy(0.2, 1.8), uh(0.0, kTwoPi);
  for (double scale : {1e-10, 1e-5, 1.0, 1e5, 1e10}) {
    Beacons b = kEurobot;
    for (Eigen::Vector2d& v : b) v *= scale;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector2d p = scale * Eigen::Vector2d(ux(rng), uy(rng));
      const double h = uh(rng);
      const TotalResult r = Total(b, Bearings(b, p, h));
      if (r.status == TotalStatus::kOnCircle) continue;
      ASSERT_TRUE(r.ok()) << "scale " << scale << ": " << r.message;
      EXPECT_LT(HeadingError(r.heading_rad, h), kHeadingTolerance_rad) << "scale " << scale;
      EXPECT_LT((r.pos_m - p).norm(), 1e-9 * scale) << "scale " << scale;
    }
  }
}

TEST(Total, ReliabilityIsThePapersOneOverD) {
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(1.0, 0.7), Eigen::Vector2d(2.5, 1.5), Eigen::Vector2d(0.3, 1.9)}) {
    const std::array<double, 3> a = Bearings(kEurobot, p, 0.4);
    const TotalResult r = Total(kEurobot, a);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.reliability, 1.0 / std::abs(PublishedTotal(kEurobot, a).d), 1e-9 * r.reliability);
  }
}

TEST(Total, HandMadeThreeFourFive) {
  // robot at the origin heading along y: beacons at (3, 0), (0, 4) and (-3, 0) are seen
  // at -90, 0 and 90 degrees; B1 and B3 on a line through the robot (difference pi).
  const Beacons b = {Eigen::Vector2d(3.0, 0.0), Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(-3.0, 0.0)};
  const TotalResult r = Total(b, {DegToRad(270.0), 0.0, DegToRad(90.0)});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.pos_m.norm(), 0.0, kPositionTolerance_m);
  EXPECT_NEAR(r.heading_rad, kPi / 2.0, kHeadingTolerance_rad);
}

// the robot on (or 1e-12 m from) the line through two beacons, outside and between them,
// for every ordering of the beacons: the bearing difference is 0 or pi (or nearly).
TEST(Total, RobotOnOrNearTheLineThroughTwoBeacons) {
  const Beacons b = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 2.0), Eigen::Vector2d(3.0, 1.0)};
  const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (double along : {-0.5, 1.0, 2.7}) {       // beyond B1, between, beyond B2
    for (double off : {0.0, 1e-12, -1e-12, 1e-9}) {
      const Eigen::Vector2d p(off, along);
      for (const auto& o : orders) {
        const Beacons bo = {b[o[0]], b[o[1]], b[o[2]]};
        const TotalResult r = Total(bo, Bearings(bo, p, 0.3));
        ASSERT_TRUE(r.ok()) << r.message << " along " << along << " off " << off;
        EXPECT_LT((r.pos_m - p).norm(), kNearLineTolerance_m) << "along " << along << " off " << off;
        EXPECT_LT(HeadingError(r.heading_rad, 0.3), kNearLineTolerance_m);
      }
    }
  }
}

TEST(Total, ExactZeroAndPiBearingDifferences) {
  // the bearings themselves equal (0 difference) and opposite (pi difference).
  const Beacons b = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(0.0, 1.0)};
  const TotalResult same = Total(b, {0.0, 0.0, kPi / 2.0});  // robot at the origin
  ASSERT_TRUE(same.ok());
  EXPECT_NEAR(same.pos_m.norm(), 0.0, kPositionTolerance_m);
  const Beacons c = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(-1.0, 0.0), Eigen::Vector2d(0.0, 1.0)};
  const TotalResult opposite = Total(c, {0.0, kPi, kPi / 2.0});
  ASSERT_TRUE(opposite.ok());
  EXPECT_NEAR(opposite.pos_m.norm(), 0.0, kPositionTolerance_m);
  EXPECT_LT(opposite.reliability, 1e-15);  // D is infinite on a line through two beacons
}

TEST(Total, RobotOnTheBeaconsCircleIsFlagged) {
  // beacons on the unit circle at 0, 120 and 240 degrees, robot on it at 60 degrees.
  Beacons b;
  for (int i = 0; i < 3; ++i) b[i] = Eigen::Vector2d(std::cos(DegToRad(120.0 * i)), std::sin(DegToRad(120.0 * i)));
  const Eigen::Vector2d p(std::cos(DegToRad(60.0)), std::sin(DegToRad(60.0)));
  const TotalResult r = Total(b, Bearings(b, p, 0.0));
  EXPECT_EQ(r.status, TotalStatus::kOnCircle);
  EXPECT_TRUE(std::isinf(r.reliability));
  // just inside the circle the fix exists, with a huge 1/|D|.
  const TotalResult in = Total(b, Bearings(b, 0.999 * p, 0.0));
  ASSERT_TRUE(in.ok());
  EXPECT_GT(in.reliability, 100.0);
}

TEST(Total, CollinearBeacons) {
  const Beacons b = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(2.0, 0.0)};
  // off their line the robot is found (the "circle" is the line).
  const Eigen::Vector2d p(0.7, 1.3);
  const TotalResult r = Total(b, Bearings(b, p, 1.0));
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR((r.pos_m - p).norm(), 0.0, kPositionTolerance_m);
  // on it, nothing can be said.
  EXPECT_EQ(Total(b, Bearings(b, Eigen::Vector2d(3.0, 0.0), 1.0)).status, TotalStatus::kOnCircle);
}

TEST(Total, BadInput) {
  EXPECT_EQ(Total(kEurobot, {0.1, NAN, 0.3}).status, TotalStatus::kInvalidInput);
  EXPECT_EQ(Total({kEurobot[0], Eigen::Vector2d(INFINITY, 0.0), kEurobot[2]}, {0.1, 0.2, 0.3}).status,
            TotalStatus::kInvalidInput);
  EXPECT_EQ(Total({kEurobot[0], kEurobot[0], kEurobot[2]}, {0.1, 0.2, 0.3}).status, TotalStatus::kCoincidentBeacons);
  EXPECT_EQ(Total({kEurobot[0], kEurobot[1], kEurobot[0]}, {0.1, 0.2, 0.3}).status, TotalStatus::kCoincidentBeacons);
  EXPECT_STRNE(Total(kEurobot, {0.1, NAN, 0.3}).message, "");
}

// the pose behind the two sets of bearings of docs/positioning.md "Consistency": (1.2, 0.7)
// m, heading 28.6479 deg (0.5 rad).
const Eigen::Vector2d kFixPos(1.2, 0.7);
constexpr double kFixHeading_rad = 0.5;

TEST(Total, ABearingOffByHalfATurnIsInconsistent) {
  const std::array<double, 3> exact = Bearings(kEurobot, kFixPos, kFixHeading_rad);
  // by hand: to B1 (-0.062, -0.062) atan2(-0.762, -1.262) - 28.648 deg = -177.524 deg.
  EXPECT_NEAR(RadToDeg(WrapPi(exact[0])), -177.524164037, 1e-8);
  for (int k = 0; k < 3; ++k) {
    std::array<double, 3> a = exact;
    a[k] += kPi;
    const TotalResult r = Total(kEurobot, a);
    EXPECT_EQ(r.status, TotalStatus::kInconsistent) << "bearing " << k + 1;
    EXPECT_FALSE(r.ok());
    // modulo pi the fix is the pose; reprojected, the flipped bearing is half a turn off.
    EXPECT_LT((r.pos_m - kFixPos).norm(), kPositionTolerance_m);
    const std::array<double, 3> res = TotalResiduals(kEurobot, a, r);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::abs(res[i]), i == k ? kPi : 0.0, 1e-9) << k << " " << i;
    // a tolerance of a whole half-turn accepts it.
    TotalOptions loose;
    loose.max_residual_rad = kPi;
    EXPECT_TRUE(Total(kEurobot, a, loose).ok());
    loose.max_residual_rad = DegToRad(179.0);
    EXPECT_EQ(Total(kEurobot, a, loose).status, TotalStatus::kInconsistent);
  }
  // all three turned by half a turn: the same pose looking the other way.
  const TotalResult back = Total(kEurobot, {exact[0] + kPi, exact[1] + kPi, exact[2] + kPi});
  ASSERT_TRUE(back.ok());
  EXPECT_LT((back.pos_m - kFixPos).norm(), kPositionTolerance_m);
  EXPECT_LT(HeadingError(back.heading_rad, kFixHeading_rad + kPi), kHeadingTolerance_rad);
}

TEST(Total, EqualBearingsToTwoBeaconsAndTheThirdOpposite) {
  // 10, 10, 200 deg: B1 and B2 straight ahead together puts the robot on their line beyond
  // one of them, from where B3 cannot be behind (it was answered (-0.062, 18.7) "ok").
  const TotalResult r = Total(kEurobot, {DegToRad(10.0), DegToRad(10.0), DegToRad(200.0)});
  EXPECT_EQ(r.status, TotalStatus::kInconsistent);
  EXPECT_NEAR(r.pos_m.x(), -0.062, 1e-9);  // on the line x = -0.062 of B1 and B2
}

TEST(Total, EveryFlippedBearingOfRandomPosesIsCaught) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(0.0, 3.0), y(0.0, 2.0), h(0.0, kTwoPi);
  int checked = 0;
  for (int t = 0; t < 30000; ++t) {
    const Eigen::Vector2d p(x(rng), y(rng));
    std::array<double, 3> a = Bearings(kEurobot, p, h(rng));
    if (!Total(kEurobot, a).ok()) continue;  // on the circle
    a[static_cast<size_t>(t % 3)] += kPi;
    EXPECT_EQ(Total(kEurobot, a).status, TotalStatus::kInconsistent) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 29990);
}

// TotalBatch answers each set with Total's numbers, bit for bit: random EUROBOT poses (the
// two-lane path, so within 10 nm as Total is), mixed with every case the lanes leave to Total
// (a NaN or infinite bearing, the beacons' circle, a flipped bearing, bearings many turns
// off), in both lanes and an odd count; and beacon sets the batch leaves to Total whole.
TEST(Total, BatchGivesTotalsNumbersBitForBit) {
  auto same = [](const TotalResult& a, const TotalResult& b) {
    return a.status == b.status && std::string(a.message) == b.message &&
           std::bit_cast<uint64_t>(a.pos_m.x()) == std::bit_cast<uint64_t>(b.pos_m.x()) &&
           std::bit_cast<uint64_t>(a.pos_m.y()) == std::bit_cast<uint64_t>(b.pos_m.y()) &&
           std::bit_cast<uint64_t>(a.heading_rad) == std::bit_cast<uint64_t>(b.heading_rad) &&
           std::bit_cast<uint64_t>(a.reliability) == std::bit_cast<uint64_t>(b.reliability);
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(0.0, 3.0), y(0.0, 2.0), h(0.0, kTwoPi);
  std::vector<std::array<double, 3>> sets;
  std::vector<Eigen::Vector2d> truth;
  for (int t = 0; t < 100001; ++t) {
    const Eigen::Vector2d p(x(rng), y(rng));
    std::array<double, 3> a = Bearings(kEurobot, p, h(rng));
    truth.push_back(p);
    switch (t % 97) {
      case 3: a[1] = NAN; break;
      case 8: a[2] = INFINITY; break;
      case 15: a[0] += kPi; break;                      // inconsistent
      case 22: a = {a[0] + 40.0 * kTwoPi, a[1] - 3.0 * kTwoPi, a[2]}; break;  // a heading to wrap
      case 40: a = {0.3, 0.3, 0.3 + kPi}; break;        // inconsistent: equal bearings
      default: break;
    }
    sets.push_back(a);
  }
  std::vector<TotalResult> out(sets.size());
  TotalBatch(kEurobot, sets.data(), sets.size(), out.data());
  int ok = 0;
  double worst_m = 0.0;
  for (size_t i = 0; i < sets.size(); ++i) {
    ASSERT_TRUE(same(out[i], Total(kEurobot, sets[i]))) << i << " " << ToString(out[i].status);
    if (out[i].ok()) ++ok;
    if (out[i].ok() && i < truth.size() && i % 97 != 22) worst_m = std::max(worst_m, (out[i].pos_m - truth[i]).norm());
  }
  EXPECT_GT(ok, 95000);
  EXPECT_LT(worst_m, kExactBearingsTolerance_m);
  // the robot on the beacons' circle (unit circle, beacons at 0, 120, 240 degrees) in
  // either lane, beside fixes just inside it.
  Beacons round;
  for (int i = 0; i < 3; ++i) round[i] = Eigen::Vector2d(std::cos(DegToRad(120.0 * i)), std::sin(DegToRad(120.0 * i)));
  const Eigen::Vector2d rim(std::cos(DegToRad(60.0)), std::sin(DegToRad(60.0)));
  const std::vector<std::array<double, 3>> near = {Bearings(round, rim, 0.0), Bearings(round, 0.999 * rim, 0.0),
                                                   Bearings(round, 0.5 * rim, 1.0), Bearings(round, rim, 0.0)};
  std::vector<TotalResult> circle(near.size());
  TotalBatch(round, near.data(), near.size(), circle.data());
  EXPECT_EQ(circle[0].status, TotalStatus::kOnCircle);
  EXPECT_EQ(circle[3].status, TotalStatus::kOnCircle);
  for (size_t i = 0; i < near.size(); ++i) EXPECT_TRUE(same(circle[i], Total(round, near[i]))) << i;
  // beacon sets the lanes never see: coincident beacons, a NaN coordinate.
  for (const Beacons& b : {Beacons{kEurobot[0], kEurobot[0], kEurobot[2]},
                           Beacons{kEurobot[0], Eigen::Vector2d(NAN, 1.0), kEurobot[2]}}) {
    std::vector<TotalResult> few(5);
    TotalBatch(b, sets.data(), few.size(), few.data());
    for (size_t i = 0; i < few.size(); ++i) EXPECT_TRUE(same(few[i], Total(b, sets[i]))) << i;
  }
}

TEST(Total, OptionsAreValidated) {
  std::string why;
  EXPECT_TRUE(TotalOptions{}.Validate(&why));
  EXPECT_NEAR(TotalOptions{}.max_residual_rad, DegToRad(1.0), 1e-15);
  TotalOptions bad;
  bad.max_residual_rad = 0.0;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_NE(why.find("max_residual_rad"), std::string::npos);
  bad.max_residual_rad = 4.0;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_STREQ(ToString(TotalStatus::kInconsistent), "inconsistent");
}

}  // namespace
}  // namespace beams
