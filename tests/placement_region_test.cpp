// Placement regions and the exact layout check: closed forms of insets and grown holes, and
// CheckLayout (exact distances) as the independent reference for sampled positions.
#include "holdfast/geometry/placement_region.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "holdfast/model/cup.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

// Axis-aligned rectangle [x0, x1] x [y0, y1], counter-clockwise.
Ring Box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Ring Reversed(Ring r) {
  std::reverse(r.begin(), r.end());
  return r;
}

Face Plate(double w, double h) {
  Face face;
  face.outer = Box(0, 0, w, h);
  face.source = "test plate";
  return face;
}

Cup RoundCup(double lip_radius, double rim) {
  Cup cup(Lip::Circle(lip_radius, {0, 0}));
  cup.rim = rim;
  return cup;
}

// Area excess of the circumscribed regular N-gon of inradius d over the disc.
double NgonExcessArea(double d, int n) { return d * d * (n * std::tan(kPi / n) - kPi); }

TEST(PlacementRegionTest, RectangleWithRoundCupIsTheInsetRectangle) {
  // Closed form: the centre of a disc of radius R + m stays R + m from every side, so the region
  // is (w - 2(R + m)) x (h - 2(R + m)). Exact here: the polygonised disc has edges normal to the
  // axes, touching the disc, so its extent along x and y is the disc's.
  const double w = 0.4, h = 0.3, r = 0.025, rim = 0.005, m = 0.004, d = r + rim + m;
  const PlacementRegion region = ComputePlacementRegion(Plate(w, h), RoundCup(r, rim), 0.0, m);
  ASSERT_FALSE(region.empty()) << region.message;
  EXPECT_NEAR(region.area, (w - 2 * d) * (h - 2 * d), 1e-12);
  ASSERT_EQ(region.components.size(), 1u);
  Eigen::AlignedBox2d box;
  for (const auto& v : region.components[0].outer) box.extend(v);
  EXPECT_NEAR(box.min().x(), d, 1e-12);
  EXPECT_NEAR(box.min().y(), d, 1e-12);
  EXPECT_NEAR(box.max().x(), w - d, 1e-12);
  EXPECT_NEAR(box.max().y(), h - d, 1e-12);
  EXPECT_EQ(region.pieces.size(), 1u) << "a rectangle is one convex piece after merging";
  EXPECT_LE(region.polygon_excess, PlacementOptions{}.tolerance);
  EXPECT_EQ(region.disc_sides % 4, 0);
  // A round cup's angle changes nothing.
  EXPECT_NEAR(ComputePlacementRegion(Plate(w, h), RoundCup(r, rim), 0.7, m).area, region.area,
              1e-15);
}

TEST(PlacementRegionTest, EnvelopeCutsTheRegionToItsOwnInset) {
  // Closed form: with an envelope [ex0, ex1] x [ey0, ey1] that crosses the plate's right edge,
  // the centres keep d = R + m inside both: [max(d, ex0 + d), min(w, ex1) - d] x [ey0 + d,
  // ey1 - d] (all edges axis-parallel: the polygonised disc is exact).
  const double w = 0.4, h = 0.3, r = 0.025, rim = 0.005, m = 0.004, d = r + rim + m;
  Face face = Plate(w, h);
  face.envelope = Box(0.2, 0.05, 0.5, 0.25);
  const PlacementRegion region = ComputePlacementRegion(face, RoundCup(r, rim), 0.0, m);
  ASSERT_FALSE(region.empty()) << region.message;
  EXPECT_NEAR(region.area, ((w - d) - (0.2 + d)) * ((0.25 - d) - (0.05 + d)), 1e-12);
  // The exact check agrees: a cup inside the plate but outside the envelope is named.
  const LayoutCheck out = CheckLayout(face, {PlaceCup(RoundCup(r, rim), {0.1, 0.15}, 0.0)}, m, 0.0);
  ASSERT_FALSE(out.feasible);
  EXPECT_NE(out.violations.front().find("the gripper envelope"), std::string::npos)
      << out.violations.front();
  EXPECT_TRUE(CheckLayout(face, {PlaceCup(RoundCup(r, rim), {0.3, 0.15}, 0.0)}, m, 0.0).feasible);
  // An envelope smaller than the footprint, or off the face, leaves nothing and says why.
  face.envelope = Box(0.0, 0.0, 0.03, 0.03);
  const PlacementRegion small = ComputePlacementRegion(face, RoundCup(r, rim), 0.0, m);
  EXPECT_TRUE(small.empty());
  EXPECT_NE(small.message.find("envelope"), std::string::npos) << small.message;
  face.envelope = Box(1.0, 1.0, 1.5, 1.5);
  const PlacementRegion off = ComputePlacementRegion(face, RoundCup(r, rim), 0.0, m);
  EXPECT_TRUE(off.empty());
  EXPECT_NE(off.message.find("envelope does not overlap"), std::string::npos) << off.message;
}

TEST(PlacementRegionTest, SquareHoleIsGrownIntoARoundedSquare) {
  // Closed form: the inset plate (w - 2d)^2 minus the hole grown by the disc, a rounded square
  // of area (s + 2d)^2 - (4 - pi) d^2. The N-gon grows the hole's corners by N d^2 tan(pi/N)
  // instead of pi d^2 (its edge normals include the axes, so the sides are exact): the computed
  // area is smaller than the true one by exactly NgonExcessArea, which the test checks to 1e-12.
  const double w = 0.4, s = 0.06, r = 0.015, m = 0.005, d = r + m;
  Face face = Plate(w, w);
  face.holes.push_back(Reversed(Box(0.2 - s / 2, 0.2 - s / 2, 0.2 + s / 2, 0.2 + s / 2)));
  const PlacementRegion region = ComputePlacementRegion(face, RoundCup(r, 0.0), 0.0, m);
  ASSERT_FALSE(region.empty()) << region.message;
  const double exact = std::pow(w - 2 * d, 2) - (std::pow(s + 2 * d, 2) - (4 - kPi) * d * d);
  EXPECT_NEAR(region.area, exact - NgonExcessArea(d, region.disc_sides), 1e-12);
  EXPECT_LE(region.area, exact);
  ASSERT_EQ(region.components.size(), 1u);
  EXPECT_EQ(region.components[0].holes.size(), 1u);
  // Orientation does not matter: the same face with every ring turned the other way.
  Face turned = face;
  turned.outer = Reversed(turned.outer);
  turned.holes[0] = Reversed(turned.holes[0]);
  EXPECT_NEAR(ComputePlacementRegion(turned, RoundCup(r, 0.0), 0.0, m).area, region.area, 1e-15);
}

TEST(PlacementRegionTest, LShapedFaceHasAFilletAtTheReflexCorner) {
  // Closed form: the L (a 0.3 square minus its top-right 0.15 square) inset by d is the polygon
  // of the edges moved in by d, area (0.3 - 2d)^2 - 0.15^2, plus the square between its reflex
  // corner and the face's minus a quarter disc about the face's reflex corner:
  // + (1 - pi/4) d^2. The N-gon removes a quarter N-gon instead: (N/4) tan(pi/N) d^2.
  const double a = 0.3, b = 0.15, r = 0.02, m = 0.0, d = r + m;
  Face face;
  face.outer = {{0, 0}, {a, 0}, {a, b}, {b, b}, {b, a}, {0, a}};
  const PlacementRegion region = ComputePlacementRegion(face, RoundCup(r, 0.0), 0.0, m);
  ASSERT_FALSE(region.empty()) << region.message;
  const double base = std::pow(a - 2 * d, 2) - b * b;
  const double exact = base + (1 - kPi / 4) * d * d;
  const int n = region.disc_sides;
  EXPECT_NEAR(region.area, base + d * d - 0.25 * n * std::tan(kPi / n) * d * d, 1e-12);
  EXPECT_LE(region.area, exact);
  EXPECT_GE(region.area, exact - NgonExcessArea(d, n) / 4 - 1e-15);
  // The fillet: just inside the moved-in reflex corner is allowed, the face's corner point
  // pushed diagonally in by d / 2 is within d of the corner and is not.
  EXPECT_TRUE(region.Contains({b - d - 1e-6, b - d - 1e-6}));
  EXPECT_FALSE(region.Contains({b - 0.5 * d, b - 0.5 * d}));
  EXPECT_GE(region.pieces.size(), 2u);
}

TEST(PlacementRegionTest, FaceTooSmallGivesAnEmptyRegionAndSaysWhy) {
  const PlacementRegion small =
      ComputePlacementRegion(Plate(0.045, 0.05), RoundCup(0.02, 0.002), 0.0, 0.002);
  EXPECT_TRUE(small.empty());
  EXPECT_EQ(small.area, 0.0);
  EXPECT_NE(small.message.find("does not fit inside the outline of test plate"), std::string::npos)
      << small.message;
  // The outline leaves room, a keep-out over the whole middle takes it.
  Face face = Plate(0.1, 0.1);
  face.keep_outs.push_back(Box(0.03, 0.03, 0.07, 0.07));
  const PlacementRegion blocked = ComputePlacementRegion(face, RoundCup(0.02, 0.0), 0.0, 0.0);
  EXPECT_TRUE(blocked.empty());
  EXPECT_NE(blocked.message.find("keep-outs"), std::string::npos) << blocked.message;
}

TEST(PlacementRegionTest, RotatedOvalRegionInARectangleByItsSupportFunction) {
  // Closed form for a convex footprint S in [0, w] x [0, h]: the region is the rectangle shrunk
  // by S's extent on each side. The oval's core is a segment of length sx - sy turned by theta,
  // grown by rho = sy/2 + rim + m; the N-gon's extent along an axis is rho cos(pi/N - phi) /
  // cos(pi/N) (its nearest vertex), phi the angle from the axis to the nearest edge normal
  // (theta + 2 pi k / N): this checks the
  // Minkowski sum against the hand formula to 1e-12, and against the true oval (phi = 0) within
  // the stated excess.
  const double w = 0.5, h = 0.4, sx = 0.08, sy = 0.03, rim = 0.004, m = 0.003, theta = 0.37;
  Cup cup(Lip::RoundedRectangle({sx, sy}, sy / 2, {0.0, 0.0}, 0.0));
  cup.rim = rim;
  const PlacementRegion region = ComputePlacementRegion(Plate(w, h), cup, theta, m);
  ASSERT_FALSE(region.empty()) << region.message;
  const int n = region.disc_sides;
  const double rho = sy / 2 + rim + m, half = (sx - sy) / 2, step = 2 * kPi / n;
  auto extent = [&](double axis_angle) {
    double phi = std::fmod(std::abs(axis_angle - theta), step);
    phi = std::min(phi, step - phi);
    return std::abs(std::cos(axis_angle - theta)) * half +
           rho * std::cos(kPi / n - phi) / std::cos(kPi / n);
  };
  const double ex = extent(0.0), ey = extent(kPi / 2);
  EXPECT_NEAR(region.area, (w - 2 * ex) * (h - 2 * ey), 1e-12);
  const double true_ex = std::abs(std::cos(theta)) * half + rho;
  const double true_ey = std::abs(std::sin(theta)) * half + rho;
  EXPECT_LE(ex - true_ex, region.polygon_excess + 1e-15);
  EXPECT_LE(ey - true_ey, region.polygon_excess + 1e-15);
  EXPECT_GE(ex, true_ex - 1e-15);
}

// A plate with a hole and a keep-out, and an oval cup with a rim at an angle: the Monte Carlo
// cases below use it.
struct Scene {
  Face face;
  Cup cup{Lip::RoundedRectangle({0.07, 0.03}, 0.015, {0.0, 0.0}, 0.0)};
  double angle = 0.6, margin = 0.004;
  Scene() {
    face = Plate(0.3, 0.2);
    face.holes.push_back(Reversed({{0.12, 0.06}, {0.18, 0.07}, {0.16, 0.12}, {0.11, 0.1}}));
    face.keep_outs.push_back(Box(0.22, 0.0, 0.3, 0.05));
    cup.rim = 0.003;
  }
};

// Independent reference: CheckLayout's exact distances. Every centre inside the region must pass
// with clearance >= 0; a centre outside must fail, unless it lies in the band the polygonised
// disc gives away (exact clearance below polygon_excess). Half the centres are uniform in `box`,
// half are region vertices moved by up to 3 polygon_excess (the band itself). Returns the
// counts of centres inside and of centres outside that fail.
std::pair<int, int> ExpectRegionAgreesWithCheck(const Face& face, const Cup& cup, double angle,
                                                double margin, const Eigen::AlignedBox2d& box,
                                                int samples, unsigned seed) {
  const PlacementRegion region = ComputePlacementRegion(face, cup, angle, margin);
  EXPECT_FALSE(region.empty()) << region.message;
  std::vector<Eigen::Vector2d> vertices;
  for (const auto& c : region.components) {
    vertices.insert(vertices.end(), c.outer.begin(), c.outer.end());
    for (const auto& h : c.holes) vertices.insert(vertices.end(), h.begin(), h.end());
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), jitter(-3.0, 3.0);
  std::uniform_int_distribution<size_t> pick(0, vertices.size() - 1);
  int inside = 0, outside_failing = 0;
  for (int k = 0; k < samples; ++k) {
    Eigen::Vector2d p;
    if (k % 2 == 0) {
      p = box.min() + Eigen::Vector2d(unit(rng), unit(rng)).cwiseProduct(box.sizes());
    } else {
      p = vertices[pick(rng)] + region.polygon_excess * Eigen::Vector2d(jitter(rng), jitter(rng));
    }
    const LayoutCheck check = CheckLayout(face, {PlaceCup(cup, p, angle)}, margin, 0.0);
    if (region.Contains(p)) {
      ++inside;
      EXPECT_TRUE(check.feasible) << "p = " << p.transpose() << ": " << check.violations[0];
      EXPECT_GE(check.worst_clearance, -1e-15);
    } else {
      if (!check.feasible) ++outside_failing;
      EXPECT_TRUE(!check.feasible || check.worst_clearance <= region.polygon_excess + 1e-15)
          << "p = " << p.transpose() << " passes with clearance " << check.worst_clearance;
    }
  }
  return {inside, outside_failing};
}

TEST(PlacementRegionTest, SampledCentresAgreeWithTheExactCheck) {
  const Scene scene;
  const auto [inside, outside_failing] = ExpectRegionAgreesWithCheck(
      scene.face, scene.cup, scene.angle, scene.margin,
      Eigen::AlignedBox2d(Eigen::Vector2d(-0.01, -0.01), Eigen::Vector2d(0.31, 0.21)), 4000, 4);
  EXPECT_GT(inside, 600);
  EXPECT_GT(outside_failing, 600);
}

TEST(PlacementRegionTest, NonConvexPolygonLipWithARim) {
  // An L-shaped lip (40 mm square minus its top-right 20 mm quadrant) with a 2 mm rim: the
  // footprint's sum with the N-gon goes through CGAL's Minkowski sum of a non-convex polygon.
  // Closed form in a rectangle at angle 0: the region is the rectangle shrunk by the lip's box
  // grown by rim + margin on every side (the N-gon's edges normal to the axes make it exact).
  // Then the Monte Carlo check against CheckLayout on the plate with a hole and a keep-out.
  Cup cup(Lip::Polygon(
      {{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.0}, {0.0, 0.0}, {0.0, 0.02}, {-0.02, 0.02}},
      {0.0, 0.0}, 0.0));
  cup.rim = 0.002;
  const double w = 0.3, h = 0.2, m = 0.003, d = cup.rim + m;
  const PlacementRegion region = ComputePlacementRegion(Plate(w, h), cup, 0.0, m);
  ASSERT_FALSE(region.empty()) << region.message;
  EXPECT_NEAR(region.area, (w - 0.04 - 2 * d) * (h - 0.04 - 2 * d), 1e-12);
  const Scene scene;
  const auto [inside, outside_failing] = ExpectRegionAgreesWithCheck(
      scene.face, cup, 1.1, m,
      Eigen::AlignedBox2d(Eigen::Vector2d(-0.01, -0.01), Eigen::Vector2d(0.31, 0.21)), 2000, 5);
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside_failing, 300);
}

TEST(PlacementRegionTest, WavyFaceOfAThousandVerticesAgreesWithTheExactCheck) {
  // Robustness on a face like the benchmark's: 1000 outline vertices, most of them reflex or
  // convex by turns, a round hole of 64 vertices, a round cup with a rim.
  Face face;
  for (int k = 0; k < 1000; ++k) {
    const double t = 2 * kPi * k / 1000;
    const double r = 0.3 * (1 + 0.05 * std::sin(12 * t) + 0.01 * std::sin(97 * t));
    face.outer.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  Ring hole;
  for (int k = 64; k > 0; --k)
    hole.emplace_back(0.1 + 0.03 * std::cos(2 * kPi * k / 64), 0.03 * std::sin(2 * kPi * k / 64));
  face.holes.push_back(hole);
  const auto [inside, outside_failing] = ExpectRegionAgreesWithCheck(
      face, RoundCup(0.02, 0.003), 0.0, 0.004,
      Eigen::AlignedBox2d(Eigen::Vector2d(-0.35, -0.35), Eigen::Vector2d(0.35, 0.35)), 1000, 9);
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside_failing, 200);
}

TEST(PlacementRegionTest, ConvexPiecesTileTheRegionAndHoldTheirInequalities) {
  // Cover: the pieces' areas sum to the region's (exact areas, rounded once each), and no
  // sampled point lies strictly inside two pieces; each piece satisfies a v <= b at its
  // vertices with equality on its own two edges, rows of unit norm.
  const Scene scene;
  const PlacementRegion region =
      ComputePlacementRegion(scene.face, scene.cup, scene.angle, scene.margin);
  ASSERT_FALSE(region.empty()) << region.message;
  double sum = 0.0;
  for (const auto& piece : region.pieces) {
    sum += piece.area;
    const int k = static_cast<int>(piece.vertices.size());
    ASSERT_GE(k, 3);
    ASSERT_EQ(piece.a.rows(), k);
    for (int e = 0; e < k; ++e) EXPECT_NEAR(piece.a.row(e).norm(), 1.0, 1e-15);
    for (int v = 0; v < k; ++v) {
      const Eigen::VectorXd s = piece.a * piece.vertices[v] - piece.b;
      EXPECT_LE(s.maxCoeff(), 1e-15);
      EXPECT_NEAR(s(v), 0.0, 1e-15);
      EXPECT_NEAR(s((v + k - 1) % k), 0.0, 1e-15);
    }
  }
  EXPECT_NEAR(sum, region.area, 1e-13 * region.area);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.3), uy(0.0, 0.2);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    int strictly = 0;
    for (const auto& piece : region.pieces) strictly += piece.Violation(p) < -1e-12;
    EXPECT_LE(strictly, 1);
  }
  // Merging pays: fewer pieces than the triangles the decomposition starts from.
  PlacementOptions unmerged;
  unmerged.merge_pieces = false;
  const PlacementRegion triangles =
      ComputePlacementRegion(scene.face, scene.cup, scene.angle, scene.margin, unmerged);
  EXPECT_LT(region.pieces.size(), triangles.pieces.size());
  EXPECT_NEAR(triangles.area, region.area, 1e-15);
}

TEST(PlacementRegionTest, KeepOutBlocksLikeAHole) {
  // A keep-out square and a hole of the same square give the same region (both are grown by
  // the footprint and margin), and CheckLayout names the keep-out.
  const double s = 0.06, r = 0.015, m = 0.005;
  Face with_hole = Plate(0.4, 0.4), with_keep_out = Plate(0.4, 0.4);
  with_hole.holes.push_back(Reversed(Box(0.17, 0.17, 0.23, 0.23)));
  with_keep_out.keep_outs.push_back(Box(0.17, 0.17, 0.17 + s, 0.17 + s));
  const PlacementRegion a = ComputePlacementRegion(with_hole, RoundCup(r, 0.0), 0.0, m);
  const PlacementRegion b = ComputePlacementRegion(with_keep_out, RoundCup(r, 0.0), 0.0, m);
  EXPECT_NEAR(a.area, b.area, 1e-14);
  EXPECT_FALSE(b.Contains({0.2, 0.2}));
  EXPECT_TRUE(b.Contains({0.1, 0.1}));
  const LayoutCheck check =
      CheckLayout(with_keep_out, {PlaceCup(RoundCup(r, 0.0), {0.2, 0.247}, 0.0)}, m, 0.0);
  ASSERT_EQ(check.violations.size(), 1u);
  EXPECT_EQ(check.violations[0], "cup 0 comes within 2 mm of keep-out 0 (margin 5 mm)");
}

TEST(PlacementRegionTest, CheckLayoutNamesTheCupsAndTheHole) {
  // Hand distances: cup 1's lip edge is 0.2512 - 0.02 - 0.23 = 1.2 mm from the hole's side;
  // cups 2 and 3 have centres 2 r + 0.8 mm apart.
  Face face = Plate(0.4, 0.4);
  face.holes.push_back(Reversed(Box(0.17, 0.17, 0.23, 0.23)));
  const Cup cup = RoundCup(0.02, 0.0);
  const std::vector<Cup> cups = {PlaceCup(cup, {0.1, 0.1}, 0.0), PlaceCup(cup, {0.2512, 0.2}, 0.0),
                                 PlaceCup(cup, {0.1, 0.3}, 0.0),
                                 PlaceCup(cup, {0.1 + 0.04 + 0.0008, 0.3}, 0.0)};
  const LayoutCheck check = CheckLayout(face, cups, 0.005, 0.005);
  EXPECT_FALSE(check.ok());
  ASSERT_EQ(check.violations.size(), 2u);
  EXPECT_EQ(check.violations[0], "cup 1 comes within 1.2 mm of hole 0 (margin 5 mm)");
  EXPECT_EQ(check.violations[1], "cups 2 and 3 are 0.8 mm apart (gap 5 mm)");
  EXPECT_NEAR(check.worst_clearance, 0.0008 - 0.005, 1e-12);
  EXPECT_NEAR(check.cup_clearance[1], 0.0012 - 0.005, 1e-12);
  EXPECT_GT(check.cup_clearance[0], 0.0);
  // A cup over the hole overlaps it; a cup past the edge leaves the outline.
  const LayoutCheck bad = CheckLayout(
      face, {PlaceCup(cup, {0.2, 0.2}, 0.0), PlaceCup(cup, {0.41, 0.1}, 0.0)}, 0.005, 0.005);
  ASSERT_EQ(bad.violations.size(), 2u);
  EXPECT_EQ(bad.violations[0], "cup 0 overlaps hole 0 (margin 5 mm)");
  EXPECT_EQ(bad.violations[1], "cup 1 crosses or leaves the outline (margin 5 mm)");
}

TEST(PlacementRegionTest, CheckLayoutIsExactAtTheMargin) {
  // Dyadic numbers, so the real distances are the doubles: a lip of radius 1/64 centred 3/128
  // from the edge keeps exactly the margin 1/128 and passes; 2^-50 closer it fails.
  const Cup cup = RoundCup(1.0 / 64, 0.0);
  const Face face = Plate(0.25, 0.25);
  const double m = 1.0 / 128, x = 3.0 / 128;
  EXPECT_TRUE(CheckLayout(face, {PlaceCup(cup, {x, 0.125}, 0.0)}, m, 0.0).feasible);
  const LayoutCheck closer =
      CheckLayout(face, {PlaceCup(cup, {x - std::ldexp(1.0, -50), 0.125}, 0.0)}, m, 0.0);
  EXPECT_FALSE(closer.feasible);
  EXPECT_LT(closer.worst_clearance, 0.0);
}

TEST(PlacementRegionTest, CheckLayoutUsesTheCoresOfOvalsAndPolygons) {
  // Hand distances. Oval 0.06 x 0.02 (corner radius 0.01, rim 0.002): its footprint is the
  // segment between the arc centres, x in [cx - 0.02, cx + 0.02], grown by 0.012. A square lip of
  // side 0.04 turned 45 deg has a corner 0.02 sqrt(2) from its centre.
  Face face = Plate(0.4, 0.4);
  face.holes.push_back(Reversed(Box(0.3, 0.1, 0.35, 0.3)));
  Cup oval(Lip::RoundedRectangle({0.06, 0.02}, 0.01, {0.0, 0.0}, 0.0));
  oval.rim = 0.002;
  const double cx = 0.3 - 0.02 - 0.012 - 0.003;  // 3 mm from the hole
  const Cup square(Lip::Square(0.04, {0.0, 0.0}, 0.0));
  const double sy = 0.4 - 0.02 * std::sqrt(2.0) - 0.001;  // corner 1 mm below the top
  const LayoutCheck check = CheckLayout(
      face, {PlaceCup(oval, {cx, 0.2}, 0.0), PlaceCup(square, {0.1, sy}, kPi / 4)}, 0.005, 0.0);
  ASSERT_EQ(check.violations.size(), 2u);
  EXPECT_EQ(check.violations[0], "cup 0 comes within 3 mm of hole 0 (margin 5 mm)");
  EXPECT_EQ(check.violations[1], "cup 1 comes within 1 mm of the outline (margin 5 mm)");
  EXPECT_NEAR(check.cup_clearance[0], 0.003 - 0.005, 1e-15);
  EXPECT_NEAR(check.cup_clearance[1], 0.001 - 0.005, 1e-15);
  // Bounding radii: the oval's half length plus the rim, the square's half diagonal.
  EXPECT_NEAR(FootprintBoundingRadius(oval), 0.032, 1e-15);
  EXPECT_NEAR(FootprintBoundingRadius(square), 0.02 * std::sqrt(2.0), 1e-15);
}

TEST(PlacementRegionTest, PairExclusionZoneHoldsEveryTooCloseOffset) {
  // Independent reference: CheckLayout's exact pair distance. An oval with a rim and a square
  // turned 45 deg: every offset outside the zone keeps the gap; every offset that breaks it is
  // inside; inside by more than the tolerance breaks it. Two round cups: an N-gon of inradius
  // R_a + R_b + gap (its rows' offsets all equal that sum).
  Cup oval(Lip::RoundedRectangle({0.07, 0.03}, 0.015, {0.0, 0.0}, 0.0));
  oval.rim = 0.003;
  const Cup square(Lip::Square(0.04, {0.0, 0.0}, 0.0));
  const double angle_a = 0.3, angle_b = kPi / 4, gap = 0.005;
  const ConvexPiece zone = PairExclusionZone(oval, angle_a, square, angle_b, gap);
  const Face face = Plate(1.0, 1.0);
  const Eigen::Vector2d cb(0.5, 0.5);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  int outside = 0, too_close = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector2d d(u(rng), u(rng));
    const LayoutCheck check = CheckLayout(
        face, {PlaceCup(oval, cb + d, angle_a), PlaceCup(square, cb, angle_b)}, 0.0, gap);
    const double v = zone.Violation(d);
    if (v > 0.0) {
      ++outside;
      EXPECT_TRUE(check.feasible) << "d = " << d.transpose() << ": " << check.violations[0];
    }
    if (!check.feasible) {
      ++too_close;
      EXPECT_LE(v, 0.0) << "d = " << d.transpose();
    }
    if (v < -PlacementOptions{}.tolerance) {
      EXPECT_FALSE(check.feasible) << "d = " << d.transpose();
    }
  }
  EXPECT_GT(outside, 500);
  EXPECT_GT(too_close, 500);
  const ConvexPiece round =
      PairExclusionZone(RoundCup(0.02, 0.002), 0.0, RoundCup(0.01, 0.0), 1.0, gap);
  EXPECT_NEAR(round.b.minCoeff(), 0.022 + 0.01 + gap, 1e-15);
  EXPECT_NEAR(round.b.maxCoeff(), 0.022 + 0.01 + gap, 1e-15);
}

TEST(PlacementRegionTest, MisuseThrows) {
  PlacementOptions bad;
  bad.tolerance = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("tolerance"), std::string::npos);
  EXPECT_THROW(ComputePlacementRegion(Plate(1, 1), RoundCup(0.1, 0), 0, 0, bad),
               std::invalid_argument);
  EXPECT_THROW(ComputePlacementRegion(Plate(1, 1), RoundCup(0.1, 0), 0, -1e-3),
               std::invalid_argument);
  EXPECT_THROW(CheckLayout(Plate(1, 1), {}, 0.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
