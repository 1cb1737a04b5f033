// The part's face: area and centroid against closed forms, and ValidateFace's verdict on each
// class of fault (the ring at fault, the edges, the point), normalisation and speed.
#include "holdfast/geometry/face.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <numbers>
#include <string>

#include "sanitizer_slowdown.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

Ring Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// Expects ValidateFace to fail on `field` with `substring` in the problem.
void ExpectFault(Face face, const std::string& field, const std::string& substring) {
  const FaceCheck c = ValidateFace(&face);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.field, field) << c.problem;
  EXPECT_NE(c.problem.find(substring), std::string::npos)
      << "'" << c.problem << "' lacks '" << substring << "'";
}

TEST(FaceTest, AreaAndCentroidOfARectangleWithASquareHole) {
  // Closed form: A = 0.6 * 0.4 - 0.05^2; centroid = (A_r c_r - A_h c_h) / A.
  Face face{Rect(-0.3, -0.2, 0.3, 0.2), {Rect(0.0, 0.0, 0.05, 0.05)}, {}, "test", {}, {}, {}};
  ASSERT_TRUE(ValidateFace(&face).ok());
  const double a = 0.24 - 0.0025;
  EXPECT_NEAR(Area(face), a, 1e-15);
  const Eigen::Vector2d c = Centroid(face);
  EXPECT_NEAR(c.x(), -0.0025 * 0.025 / a, 1e-15);
  EXPECT_NEAR(c.y(), -0.0025 * 0.025 / a, 1e-15);
  const Eigen::AlignedBox2d box = BoundingBox(face);
  EXPECT_EQ(box.min(), Eigen::Vector2d(-0.3, -0.2));
  EXPECT_EQ(box.max(), Eigen::Vector2d(0.3, 0.2));
}

TEST(FaceTest, OrientationIsNormalisedOuterCounterClockwiseHolesClockwise) {
  Ring outer = Rect(0, 0, 1, 1), hole = Rect(0.4, 0.4, 0.6, 0.6), keep = Rect(0.9, 0.9, 1.2, 1.2);
  std::reverse(outer.begin(), outer.end());  // given clockwise
  std::reverse(keep.begin(), keep.end());
  Face face{outer, {hole}, {keep}, "test", {}, {}, {}};  // hole given counter-clockwise
  const FaceCheck c = ValidateFace(&face);
  ASSERT_TRUE(c.ok()) << c.problem;
  EXPECT_GT(SignedArea(face.outer), 0);
  EXPECT_LT(SignedArea(face.holes[0]), 0);
  EXPECT_GT(SignedArea(face.keep_outs[0]), 0);  // and it may cross the outline
  EXPECT_TRUE(c.warnings.empty());
}

TEST(FaceTest, RepeatedConsecutiveVerticesAreRemovedWithAWarning) {
  Face face{{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}, {}, {}, "test", {}, {}, {}};
  const FaceCheck c = ValidateFace(&face);
  ASSERT_TRUE(c.ok()) << c.problem;
  EXPECT_EQ(face.outer.size(), 4u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_EQ(c.warnings[0], "outer: 2 repeated consecutive vertices removed (vertex 2, 5)");
}

TEST(FaceTest, TooFewVerticesAndZeroAreaAreRejected) {
  ExpectFault({{{0, 0}, {1, 0}, {0, 0}}, {}, {}, "", {}, {}, {}}, "outer",
              "has 2 distinct vertices");
  ExpectFault({{{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {}, {}, "", {}, {}, {}}, "outer", "has zero area");
  ExpectFault({Rect(0, 0, 1, 1), {{{0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}}}, {}, "", {}, {}, {}},
              "holes[0]", "has zero area");
}

TEST(FaceTest, SelfIntersectionNamesTheEdgesAndThePoint) {
  // A bowtie: edge 1 ((1,0)-(0,1)) and edge 3 ((1,1)-(0,0)) cross at (0.5, 0.5) exactly.
  ExpectFault({{{0, 0}, {1, 0}, {0, 1}, {1, 1}}, {}, {}, "", {}, {}, {}}, "outer",
              "is self-intersecting: edges 1 and 3 cross at (0.5, 0.5)");
  // Two squares sharing the vertex (1, 1): the ring touches itself there.
  ExpectFault(
      {{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {1, 2}, {1, 1}, {0, 1}}, {}, {}, "", {}, {}, {}},
      "outer", "touch at (1, 1)");
  // A spike: (2, 0) -> (3, 0) -> (2.5, 0) folds back along the x axis.
  ExpectFault({{{0, 0}, {2, 0}, {3, 0}, {2.5, 0}, {2, 1}, {0, 1}}, {}, {}, "", {}, {}, {}}, "outer",
              "fold back onto each other at (3, 0)");
  // A self-intersecting keep-out is rejected too.
  ExpectFault({Rect(0, 0, 1, 1), {}, {{{0, 0}, {1, 0}, {0, 1}, {1, 1}}}, "", {}, {}, {}},
              "keep_out[0]", "is self-intersecting");
}

TEST(FaceTest, HolesMustLieInsideTheOutlineAndApart) {
  const Ring outer = Rect(0, 0, 1, 1);
  ExpectFault({outer, {Rect(2, 2, 3, 3)}, {}, "", {}, {}, {}}, "holes[0]",
              "hole lies outside the outline");
  ExpectFault({outer, {Rect(0.8, 0.4, 1.2, 0.6)}, {}, "", {}, {}, {}}, "holes[0]",
              "hole crosses the outline at (1, ");
  ExpectFault({outer, {Rect(0.8, 0.4, 1.0, 0.6)}, {}, "", {}, {}, {}}, "holes[0]",
              "hole touches the outline");
  ExpectFault({outer, {Rect(0.1, 0.1, 0.3, 0.3), Rect(0.2, 0.2, 0.4, 0.4)}, {}, "", {}, {}, {}},
              "holes[1]", "hole crosses holes[0] at (");
  ExpectFault({outer, {Rect(0.1, 0.1, 0.5, 0.5), Rect(0.2, 0.2, 0.3, 0.3)}, {}, "", {}, {}, {}},
              "holes[1]", "hole lies inside holes[0]");
  ExpectFault({outer, {Rect(0.2, 0.2, 0.3, 0.3), Rect(0.1, 0.1, 0.5, 0.5)}, {}, "", {}, {}, {}},
              "holes[1]", "hole contains holes[0]");
  // A keep-out across the outline and over a hole is fine.
  Face ok{outer, {Rect(0.1, 0.1, 0.3, 0.3)}, {Rect(0.2, -0.5, 0.5, 0.5)}, "", {}, {}, {}};
  EXPECT_TRUE(ValidateFace(&ok).ok());
}

TEST(FaceTest, HolesOfAConcaveOutlineAreLocatedByTheRingNotItsBox) {
  // A U of side 3 with a notch from (1, 1) to (2, 3): a hole in the notch lies in the outline's
  // box but outside it; holes in the arms start at y = 1, the height of the notch's bottom edge
  // and two outline vertices, where a ray test must count each crossing once.
  const Ring u = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  ExpectFault({u, {Rect(1.2, 1.5, 1.8, 2)}, {}, "", {}, {}, {}}, "holes[0]",
              "hole lies outside the outline");
  ExpectFault({u, {Rect(0.2, 1, 0.8, 1.5), Rect(1.2, 1.5, 1.8, 2)}, {}, "", {}, {}, {}}, "holes[1]",
              "hole lies outside the outline");
  Face arms{
      u, {Rect(0.2, 1, 0.8, 1.5), Rect(2.2, 1, 2.8, 1.5), Rect(1.2, 0.2, 1.8, 0.8)}, {}, "", {}, {},
      {}};
  EXPECT_TRUE(ValidateFace(&arms).ok());
  // A hole in a hole's box but not in the hole (an L-shaped hole and a square in its corner).
  const Ring l = {{0.5, 0.5}, {2.5, 0.5}, {2.5, 0.7}, {0.7, 0.7}, {0.7, 2.5}, {0.5, 2.5}};
  Face beside{Rect(0, 0, 3, 3), {l, Rect(1.5, 1.5, 2, 2)}, {}, "", {}, {}, {}};
  EXPECT_TRUE(ValidateFace(&beside).ok()) << ValidateFace(&beside).problem;
}

TEST(FaceTest, CoordinatesBeyondTheBoundAndNonFiniteAreRejected) {
  ExpectFault({{{0, 0}, {1e12, 0}, {0, 1}}, {}, {}, "", {}, {}, {}}, "outer",
              "vertex 1 at (1e+12, 0) lies beyond +-1e+06");
  ExpectFault({{{0, 0}, {1, 0}, {0, NAN}}, {}, {}, "", {}, {}, {}}, "outer",
              "vertex 2 is not finite");
  FaceCheckOptions mm;
  mm.message_unit = 0.001;  // messages in millimetres
  Face face{{{0, 0}, {0.001, 0}, {0, 0.001}, {0.001, 0.001}}, {}, {}, "", {}, {}, {}};
  EXPECT_NE(ValidateFace(&face, mm).problem.find("(0.5, 0.5)"), std::string::npos);
}

// A regular n-gon of radius r about c, counter-clockwise.
Ring Circle(int n, double r, Eigen::Vector2d c = {0, 0}) {
  Ring ring(n);
  for (int i = 0; i < n; ++i)
    ring[i] = c + r * Eigen::Vector2d(std::cos(2 * kPi * i / n), std::sin(2 * kPi * i / n));
  return ring;
}

TEST(FaceTest, AMillionVerticesValidateInSeconds) {
  // Not a timed test (the benchmarks are): the bound only catches a quadratic algorithm, which
  // would take hours. Area against the closed form of the regular n-gon, n r^2 sin(2 pi / n) / 2.
  const int n = 1000000;
  Face face{Circle(n, 1.0), {Circle(1000, 0.1, {0.5, 0})}, {}, "", {}, {}, {}};
  // Processor time, not the wall clock (a machine busy with the other tests of ctest -j2 or the
  // sanitizer build must not fail it), with the sanitizers' slowdown allowed, as instance_test.
  const std::clock_t t0 = std::clock();
  const FaceCheck c = ValidateFace(&face);
  const double seconds = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  EXPECT_TRUE(c.ok()) << c.problem;
  EXPECT_LT(seconds, 20.0 * holdfast_test::kSanitizerSlowdown);
  const double outer = 0.5 * n * std::sin(2 * kPi / n),
               hole = 0.5 * 1000 * 0.01 * std::sin(2 * kPi / 1000);
  EXPECT_NEAR(Area(face), outer - hole, 1e-9);
  // One vertex pushed across the ring: found among a million edges.
  Face bad{Circle(n, 1.0), {}, {}, "", {}, {}, {}};
  bad.outer[500000] = {1.5, 0.0};
  const FaceCheck b = ValidateFace(&bad);
  EXPECT_FALSE(b.ok());
  EXPECT_NE(b.problem.find("is self-intersecting"), std::string::npos) << b.problem;
}

// SubtractHoles against areas by hand: a 10 x 10 square less a 4 x 2 hole whose half lies
// outside (area 100 - 2 * 2 = 96), and less a band from edge to edge at 3 <= x <= 5 (pieces of
// 30 and 50: the larger is kept).
TEST(FaceTest, SubtractHolesCutsHolesThatCrossTheOutline) {
  const Ring square = Rect(0, 0, 10, 10);
  const MaterialPieces notch = SubtractHoles(square, {Rect(8, 4, 12, 6)});
  EXPECT_EQ(notch.pieces, 1u);
  EXPECT_NEAR(notch.area, 96.0, 1e-12);
  Face f = notch.largest;
  EXPECT_TRUE(ValidateFace(&f).ok());
  EXPECT_NEAR(Area(f), 96.0, 1e-12);
  EXPECT_TRUE(f.holes.empty());  // the notch is part of the outline now

  const MaterialPieces band = SubtractHoles(square, {Rect(3, -1, 5, 11)});
  EXPECT_EQ(band.pieces, 2u);
  EXPECT_NEAR(band.area, 50.0, 1e-12);
  EXPECT_NEAR(BoundingBox(band.largest.outer).min().x(), 5.0, 1e-12);

  // Nested and overlapping holes inside: the union is cut once (4 x 4 with a 1 x 1 inside it,
  // and a 2 x 2 overlapping its corner by 1 x 1: 16 + 4 - 1 = 19).
  const MaterialPieces nested =
      SubtractHoles(square, {Rect(1, 1, 5, 5), Rect(2, 2, 3, 3), Rect(4, 4, 6, 6)});
  EXPECT_EQ(nested.pieces, 1u);
  EXPECT_NEAR(nested.area, 100.0 - 19.0, 1e-12);
  ASSERT_EQ(nested.largest.holes.size(), 1u);
}

// A triangular hole whose corner is a vertex of the outline is a fault of ValidateFace; once
// SeparatePinches has moved that corner 1e-6 into the hole, the face validates, and the area
// changes by less than the moved triangle can (1e-6 * the hole's size).
TEST(FaceTest, SeparatePinchesPartsRingsMeetingAtAVertex) {
  Face f;
  f.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  f.holes = {{{10, 5}, {8, 4}, {8, 6}}};
  Face drawn = f;
  EXPECT_FALSE(ValidateFace(&drawn).ok());
  f.outer = Rect(0, 0, 10, 10);
  f.outer.insert(f.outer.begin() + 2, Eigen::Vector2d(10, 5));  // the shared vertex
  EXPECT_EQ(SeparatePinches(&f, 1e-6), 1u);
  EXPECT_EQ(f.outer[2], Eigen::Vector2d(10, 5));  // the outline keeps its vertex
  EXPECT_LT((f.holes[0][0] - Eigen::Vector2d(10, 5)).norm(), 1.0000001e-6);
  EXPECT_GT(f.holes[0][0].x(), 10 - 1.1e-6);
  EXPECT_LT(f.holes[0][0].x(), 10.0);
  const FaceCheck check = ValidateFace(&f);
  EXPECT_TRUE(check.ok()) << check.problem;
  EXPECT_NEAR(Area(f), 100.0 - 2.0, 1e-5);
}

// An outline that touches itself at a vertex, drawn two ways (the areas by hand):
// - an hourglass: a square less two triangular notches, from the bottom and the top, whose tips
//   meet at (5, 5) (100 - 2 * 5 = 90). Both visits of (5, 5) are reflex; the second must go up,
//   into its own notch.
// - an L (area 75) less a triangle (5,5), (4.5,8), (3,8) (area 2.25) that meets the L's inner
//   corner: the second visit of (5, 5) has edges at 0 and 124 deg, and the first visit's edges
//   (90 and 100 deg) lie between them, so it must move into its reflex side (towards 242 deg);
//   moving it towards its neighbours' middle (45 deg, outside the L) would make edges cross.
// Each fails ValidateFace as drawn and passes once SeparatePinches has moved one vertex 1e-6.
TEST(FaceTest, SeparatePinchesPartsAnOutlineTouchingItself) {
  struct Case {
    const char* name;
    Ring outer;
    double area;
    Eigen::Vector2d away;  // the direction the second visit must move in
  };
  // The reflex bisector of the L's second visit: minus the sum of its unit edges.
  const Eigen::Vector2d reflex =
      -(Eigen::Vector2d(5, 0).normalized() + Eigen::Vector2d(-2, 3).normalized()).normalized();
  const std::vector<Case> cases = {
      {"hourglass",
       {{0, 0}, {4, 0}, {5, 5}, {6, 0}, {10, 0}, {10, 10}, {6, 10}, {5, 5}, {4, 10}, {0, 10}},
       90.0,
       {0, 1}},
      {"L less a triangle",
       {{4.5, 8}, {5, 5}, {5, 10}, {0, 10}, {0, 0}, {10, 0}, {10, 5}, {5, 5}, {3, 8}},
       72.75,
       reflex},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Face drawn{c.outer, {}, {}, "", {}, {}, {}};
    const FaceCheck before = ValidateFace(&drawn);
    EXPECT_FALSE(before.ok());
    Face f{c.outer, {}, {}, "", {}, {}, {}};
    ASSERT_EQ(SeparatePinches(&f, 1e-6), 1u);
    std::size_t second = 0;
    for (std::size_t i = 0; i < f.outer.size(); ++i)
      if (f.outer[i] != c.outer[i]) second = i;
    const Eigen::Vector2d step = f.outer[second] - c.outer[second];
    EXPECT_NEAR(step.norm(), 1e-6, 1e-12);
    EXPECT_GT(step.normalized().dot(c.away), 0.99) << step.transpose();
    const FaceCheck after = ValidateFace(&f);
    EXPECT_TRUE(after.ok()) << after.problem;
    EXPECT_NEAR(Area(f), c.area, 1e-5);
  }
}

}  // namespace
}  // namespace holdfast
