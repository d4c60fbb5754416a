// geometry.h: composing a pose with a body-frame increment and the polygon tests, by hand.
#include "engine/onboard/geometry.h"

#include <gtest/gtest.h>

#include "engine/onboard/units.h"

namespace beams {
namespace {

constexpr double kTolerance = 1e-12;

TEST(Geometry, ComposeMovesInTheBodyFrame) {
  const Pose2 p = Compose(Pose2{{1.0, 1.0}, kPi / 2}, Eigen::Vector3d(2.0, 1.0, 0.25));
  EXPECT_NEAR(p.pos_m.x(), 0.0, 1e-15);
  EXPECT_NEAR(p.pos_m.y(), 3.0, 1e-15);
  EXPECT_NEAR(p.heading_rad, kPi / 2 + 0.25, 1e-15);
}

TEST(Geometry, PolygonHelpers) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR(PolygonArea(square), 4.0, kTolerance);
  EXPECT_TRUE(PolygonIsSimple(square));
  EXPECT_TRUE(PointInPolygon(square, {1, 1}));
  EXPECT_TRUE(PointInPolygon(square, {2, 1}));  // boundary
  EXPECT_FALSE(PointInPolygon(square, {3, 1}));
  const std::vector<Eigen::Vector2d> bowtie = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  EXPECT_FALSE(PolygonIsSimple(bowtie));
  EXPECT_NEAR(PolygonArea(bowtie), 0.0, kTolerance);
}

}  // namespace
}  // namespace beams
