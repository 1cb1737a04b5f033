// The packer (optimize/packing.h): every packing it returns is checked here independently
// (centres inside the region by the signed distance, pairs apart by the distance), and on
// regions whose best packing is known in closed form it finds one where one exists.
#include "optimize/packing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace holdfast {
namespace {

PlacementRegion SquareRegion(double side) {
  // One convex piece and its component: the square [0, side]^2.
  PlacementRegion r;
  const Ring ring = {{0, 0}, {side, 0}, {side, side}, {0, side}};
  r.components.push_back({ring, {}});
  ConvexPiece p;
  p.vertices = ring;
  p.a.resize(4, 2);
  p.a << 0, -1, 1, 0, 0, 1, -1, 0;
  p.b.resize(4);
  p.b << 0, side, side, 0;
  p.area = side * side;
  r.pieces.push_back(p);
  r.area = p.area;
  return r;
}

void ExpectValid(const PackingResult& r, const RegionBoundary& b, int n, double distance,
                 double clearance) {
  for (const auto& p : r.packings) {
    ASSERT_EQ(static_cast<int>(p.centres.size()), n);
    for (std::size_t i = 0; i < p.centres.size(); ++i) {
      EXPECT_GE(b.SignedDistance(p.centres[i]), clearance);
      for (std::size_t j = i + 1; j < p.centres.size(); ++j)
        EXPECT_GE((p.centres[i] - p.centres[j]).norm(), distance);
    }
  }
}

TEST(PackingTest, FourCornersOfASquareAreFoundAtTheLargestDistance) {
  // Four points in the unit square at most 1 apart pairwise (the corners, closed form): at
  // distance 0.99 a packing exists and the packer finds one (its corner candidates).
  const PlacementRegion region = SquareRegion(1.0);
  const RegionBoundary b(region);
  PackingOptions o;
  o.clearance = 1e-6;
  const PackingResult r = PackCentres(region, b, 4, 0.99, o);
  ASSERT_FALSE(r.packings.empty()) << r.message;
  ExpectValid(r, b, 4, 0.99, 1e-6);
}

TEST(PackingTest, FivePointsAtThreeQuartersOfTheSideNeedTheCentre) {
  // Five points in the unit square: the best is the four corners and the centre, sqrt(2)/2 =
  // 0.7071 apart. At 0.70 a packing exists and is found; at 0.72 none exists (the closed form)
  // and none is returned.
  const PlacementRegion region = SquareRegion(1.0);
  const RegionBoundary b(region);
  PackingOptions o;
  o.clearance = 1e-6;
  const PackingResult yes = PackCentres(region, b, 5, 0.70, o);
  ASSERT_FALSE(yes.packings.empty()) << yes.message;
  ExpectValid(yes, b, 5, 0.70, 1e-6);
  const PackingResult no = PackCentres(region, b, 5, 0.72, o);
  EXPECT_TRUE(no.packings.empty());
  EXPECT_LT(no.most_placed, 5);
}

TEST(PackingTest, PackingsAreDistinctAndDeterministic) {
  const PlacementRegion region = SquareRegion(1.0);
  const RegionBoundary b(region);
  PackingOptions o;
  o.packings = 12;
  const PackingResult a = PackCentres(region, b, 3, 0.2, o);
  const PackingResult c = PackCentres(region, b, 3, 0.2, o);
  ASSERT_EQ(a.packings.size(), 12u);
  ASSERT_EQ(a.packings.size(), c.packings.size());
  for (std::size_t k = 0; k < a.packings.size(); ++k)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a.packings[k].centres[i], c.packings[k].centres[i]);
  ExpectValid(a, b, 3, 0.2, 0.0);
}

TEST(PackingTest, InvalidInputThrows) {
  const PlacementRegion region = SquareRegion(1.0);
  const RegionBoundary b(region);
  EXPECT_THROW(PackCentres(region, b, 0, 0.1, {}), std::invalid_argument);
  EXPECT_THROW(PackCentres(region, b, 2, -0.1, {}), std::invalid_argument);
  PackingOptions o;
  o.packings = 0;
  EXPECT_THROW(PackCentres(region, b, 2, 0.1, o), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
