// The outlines of lips and footprints as curved rings, against closed forms: a circle's two
// half arcs, and the area of each ring (shoelace plus circular segments) against Steiner's
// formula for the convex lips grown by the rim.
#include "holdfast/geometry/footprint_outline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

// Signed area of a curved ring, m^2: the polygon of its points plus, per arc of sweep
// 4 atan(b) on a chord c, the circular segment r^2 / 2 (|t| - sin |t|), r = c / (2 sin(|t| / 2)),
// on the right of the chord for b > 0 (it adds to a counter-clockwise ring).
double CurvedArea(const CurvedRing& ring) {
  double area = 0.0;
  const std::size_t n = ring.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = ring.points[i];
    const Eigen::Vector2d& q = ring.points[(i + 1) % n];
    area += 0.5 * (p.x() * q.y() - p.y() * q.x());
    if (ring.bulges[i] != 0.0) {
      const double t = 4.0 * std::atan(std::abs(ring.bulges[i]));
      const double r = (q - p).norm() / (2.0 * std::sin(t / 2.0));
      area += std::copysign(0.5 * r * r * (t - std::sin(t)), ring.bulges[i]);
    }
  }
  return area;
}

TEST(FootprintOutline, CircleIsTwoHalfArcsOfTheGrownRadius) {
  const Lip lip = Lip::Circle(0.02, {0.1, -0.3});
  for (const double rim : {0.0, 0.004}) {
    const CurvedRing ring = FootprintOutline(lip, rim);
    ASSERT_EQ(ring.points.size(), 2U);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(ring.bulges[i], 1.0, 1e-15);  // tan(pi / 4): half a turn each
      EXPECT_NEAR((ring.points[i] - Eigen::Vector2d(0.1, -0.3)).norm(), 0.02 + rim, 1e-15);
    }
    EXPECT_NEAR(CurvedArea(ring), kPi * (0.02 + rim) * (0.02 + rim), 1e-15);
  }
}

TEST(FootprintOutline, ConvexLipsGrowBySteinersFormula) {
  // A + P rho + pi rho^2 for a convex region grown by rho.
  const double rho = 0.003;
  for (const Lip& lip :
       {Lip::RoundedRectangle({0.04, 0.02}, 0.01, {0.02, 0.01}, 0.3),
        Lip::Rectangle({0.05, 0.03}, {-0.1, 0.2}, 1.0), Lip::Square(0.02, {0.0, 0.0}, 0.0)}) {
    EXPECT_NEAR(CurvedArea(LipOutline(lip)), lip.Area(), 1e-15);
    const double grown = lip.Area() + lip.Length() * rho + kPi * rho * rho;
    EXPECT_NEAR(CurvedArea(FootprintOutline(lip, rho)), grown, 1e-14);
  }
}

}  // namespace
}  // namespace holdfast
