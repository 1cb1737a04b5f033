// Region queries (geometry/region_query.h): the signed distance and the convex piece of free
// space grown about a point, checked against closed forms on regions whose geometry is known,
// and against an independent brute-force test (sampled points of the piece lie in the region).
#include "geometry/region_query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace holdfast {
namespace {

Ring Square(double lo, double hi, bool clockwise = false) {
  Ring r = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
  if (clockwise) std::reverse(r.begin(), r.end());
  return r;
}

Ring Circle(const Eigen::Vector2d& c, double r, int n, bool clockwise) {
  Ring ring;
  for (int k = 0; k < n; ++k) {
    const double t = (clockwise ? -1.0 : 1.0) * 2.0 * std::numbers::pi * k / n;
    ring.push_back(c + r * Eigen::Vector2d(std::cos(t), std::sin(t)));
  }
  return ring;
}

// A region of one component: the outline counter-clockwise, holes clockwise (as CGAL gives).
PlacementRegion Region(Ring outer, std::vector<Ring> holes = {}) {
  PlacementRegion r;
  r.components.push_back({std::move(outer), std::move(holes)});
  return r;
}

TEST(RegionQueryTest, SignedDistanceInAndOutOfASquareIsTheClosedForm) {
  // The unit square: inside, the distance to the nearest side; outside, to the nearest point.
  const RegionBoundary b(Region(Square(0, 1)));
  EXPECT_NEAR(b.SignedDistance({0.5, 0.5}), 0.5, 1e-15);
  EXPECT_NEAR(b.SignedDistance({0.2, 0.7}), 0.2, 1e-15);
  EXPECT_NEAR(b.SignedDistance({1.3, 0.5}), -0.3, 1e-15);
  EXPECT_NEAR(b.SignedDistance({1.3, 1.4}), -0.5, 1e-15);  // to the corner: hypot(0.3, 0.4)
  EXPECT_EQ(b.ComponentOf({0.5, 0.5}), 0);
  EXPECT_EQ(b.ComponentOf({1.5, 0.5}), -1);
}

TEST(RegionQueryTest, AHoleIsOutside) {
  const RegionBoundary b(Region(Square(0, 1), {Square(0.4, 0.6, true)}));
  EXPECT_EQ(b.ComponentOf({0.5, 0.5}), -1);
  EXPECT_NEAR(b.SignedDistance({0.5, 0.5}), -0.1, 1e-15);
  EXPECT_NEAR(b.SignedDistance({0.3, 0.5}), 0.1, 1e-15);
}

TEST(RegionQueryTest, TheGrownPieceOfAConvexRegionIsTheRegion) {
  // In a convex region every edge is a wall: the piece is the square itself, whatever the seed.
  const RegionBoundary b(Region(Square(0, 1)));
  const GrownPiece g = GrowConvexPiece(b, {0.3, 0.8});
  ASSERT_FALSE(g.empty());
  EXPECT_NEAR(g.piece.area, 1.0, 1e-12);
  EXPECT_EQ(g.piece.vertices.size(), 4u);
}

TEST(RegionQueryTest, ARoundHoleCostsOneRowTangentAtItsNearestPoint) {
  // A 64-gon hole of radius 0.1 about (0.5, 0.5) in the unit square, seed at (0.2, 0.5): the
  // hole's nearest point is its vertex (0.4, 0.5), so the piece is the square cut by x <= 0.4,
  // area 0.4, five rows at most (four sides and one tangent), the tangent touching (0.4, 0.5).
  const RegionBoundary b(Region(Square(0, 1), {Circle({0.5, 0.5}, 0.1, 64, true)}));
  const GrownPiece g = GrowConvexPiece(b, {0.2, 0.5});
  ASSERT_FALSE(g.empty());
  EXPECT_NEAR(g.piece.area, 0.4, 1e-12);
  EXPECT_LE(g.piece.b.size(), 5);
  bool touches = false;
  for (const auto& t : g.touch) touches = touches || (t - Eigen::Vector2d(0.4, 0.5)).norm() < 1e-12;
  EXPECT_TRUE(touches);
}

TEST(RegionQueryTest, EveryPointOfAGrownPieceLiesInTheRegionAndItHoldsTheClearanceDisc) {
  // An L with a square hole in its corner block, seeds at random: sampled points of each piece
  // are inside the region (the signed distance, an independent test, is >= 0 up to rounding),
  // and the disc of the seed's clearance lies in the piece.
  const Ring l = {{0, 0}, {1, 0}, {1, 0.3}, {0.3, 0.3}, {0.3, 1}, {0, 1}};
  const RegionBoundary b(Region(l, {Square(0.1, 0.2, true)}));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int seeds = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d seed(u(rng), u(rng));
    const double clearance = b.SignedDistance(seed);
    if (clearance <= 1e-6) continue;
    ++seeds;
    const GrownPiece g = GrowConvexPiece(b, seed);
    ASSERT_FALSE(g.empty());
    const auto& v = g.piece.vertices;
    for (int s = 0; s < 50; ++s) {  // random convex combinations of the vertices
      double w[3] = {u(rng), u(rng), u(rng)};
      const double sum = w[0] + w[1] + w[2];
      const std::size_t i = static_cast<std::size_t>(u(rng) * v.size()) % v.size();
      const Eigen::Vector2d p =
          (w[0] * v[i] + w[1] * v[(i + 1) % v.size()] + w[2] * v[(i + 2) % v.size()]) / sum;
      EXPECT_GE(b.SignedDistance(p), -1e-12) << "piece point outside the region";
    }
    EXPECT_LE(g.piece.Violation(seed), -clearance * (1 - 1e-9));
  }
  EXPECT_GT(seeds, 100);
}

}  // namespace
}  // namespace holdfast
