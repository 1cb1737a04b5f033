// Lip geometry: moments, areas and centroids against closed forms and independent quadrature.
#include "holdfast/geometry/lip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holdfast/geometry/lip_moments.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

// Moments by composite Gauss-Legendre sampling: an independent route through PointAt.
LipMoments SampledMoments(const Lip& lip) {
  LipMoments m;
  for (const auto& s : SampleLip(lip, 16, 8)) {
    const double x = s.point.x(), y = s.point.y(), w = s.weight;
    m.m0 += w;
    m.mx += w * x;
    m.my += w * y;
    m.mxx += w * x * x;
    m.mxy += w * x * y;
    m.myy += w * y * y;
  }
  return m;
}

void ExpectMomentsNear(const LipMoments& a, const LipMoments& b, double tol) {
  EXPECT_NEAR(a.m0, b.m0, tol);
  EXPECT_NEAR(a.mx, b.mx, tol);
  EXPECT_NEAR(a.my, b.my, tol);
  EXPECT_NEAR(a.mxx, b.mxx, tol);
  EXPECT_NEAR(a.mxy, b.mxy, tol);
  EXPECT_NEAR(a.myy, b.myy, tol);
}

TEST(LipTest, SquareMomentsMatchPaperEqs21To23) {
  // Paper eqs. 21-23: int dl = 4L, int x^2 dl = int y^2 dl = 2 L^3 / 3, mixed terms zero.
  const double L = 0.2;
  const LipMoments m = ComputeMoments(Lip::Square(L, {0, 0}, 0));
  EXPECT_NEAR(m.m0, 4 * L, 1e-15);
  EXPECT_NEAR(m.mxx, 2 * L * L * L / 3, 1e-15);
  EXPECT_NEAR(m.myy, 2 * L * L * L / 3, 1e-15);
  EXPECT_NEAR(m.mxy, 0.0, 1e-16);
  EXPECT_NEAR(m.mx, 0.0, 1e-16);
}

TEST(LipTest, CircleClosedForms) {
  // Circle of radius r at c: length 2 pi r, int x^2 dl = 2 pi r (c_x^2 + r^2/2), area pi r^2.
  const double r = 0.03;
  const Eigen::Vector2d c(0.1, -0.2);
  const Lip lip = Lip::Circle(r, c);
  const LipMoments m = ComputeMoments(lip);
  EXPECT_NEAR(m.m0, 2 * kPi * r, 1e-15);
  EXPECT_NEAR(m.mxx, 2 * kPi * r * (c.x() * c.x() + r * r / 2), 1e-15);
  EXPECT_NEAR(m.mxy, 2 * kPi * r * c.x() * c.y(), 1e-15);
  EXPECT_NEAR(lip.Area(), kPi * r * r, 1e-15);
  EXPECT_NEAR((lip.AreaCentroid() - c).norm(), 0.0, 1e-15);
  EXPECT_NEAR(lip.Length(), 2 * kPi * r, 1e-15);
}

TEST(LipTest, RoundedRectangleAreaAndLength) {
  // Area w h - (4 - pi) r^2 and length 2 (w + h) - (8 - 2 pi) r: closed forms of the shape.
  const double w = 0.08, h = 0.03, r = 0.01, angle = 0.7;
  const Eigen::Vector2d c(-0.05, 0.02);
  const Lip lip = Lip::RoundedRectangle({w, h}, r, c, angle);
  EXPECT_NEAR(lip.Area(), w * h - (4 - kPi) * r * r, 1e-16);
  EXPECT_NEAR(lip.Length(), 2 * (w + h) - (8 - 2 * kPi) * r, 1e-15);
  EXPECT_NEAR((lip.AreaCentroid() - c).norm(), 0.0, 1e-15);
  ExpectMomentsNear(ComputeMoments(lip), SampledMoments(lip), 1e-15);
  // An oval (slot) has no short straight sides.
  const Lip oval = Lip::RoundedRectangle({w, h}, h / 2, c, angle);
  EXPECT_EQ(oval.pieces().size(), 6u);
  EXPECT_NEAR(oval.Area(), (w - h) * h + kPi * h * h / 4, 1e-16);
}

TEST(LipTest, PolygonAreaCentroidAndOrientation) {
  // An L-shaped hexagon given clockwise: area 3 unit squares, centroid by decomposition.
  std::vector<Eigen::Vector2d> v = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};
  const Lip lip = Lip::Polygon(v, {0, 0}, 0);
  EXPECT_NEAR(lip.Area(), 3.0, 1e-14);
  // Squares at (0.5,0.5), (0.5,1.5), (1.5,0.5).
  EXPECT_NEAR(lip.AreaCentroid().x(), 2.5 / 3, 1e-14);
  EXPECT_NEAR(lip.AreaCentroid().y(), 2.5 / 3, 1e-14);
  ExpectMomentsNear(ComputeMoments(lip), SampledMoments(lip), 1e-13);
}

TEST(LipTest, TransformedKeepsShapeAndOrientation) {
  const Lip lip = Lip::RoundedRectangle({0.1, 0.04}, 0.015, {0.02, 0.01}, 0.3);
  Eigen::Matrix2d mirror;
  mirror << 1, 0, 0, -1;
  const Lip m = lip.Transformed(mirror, {0.5, 0.0});
  EXPECT_NEAR(m.Area(), lip.Area(), 1e-16);
  EXPECT_NEAR(m.Length(), lip.Length(), 1e-15);
  const Eigen::Vector2d c = mirror * lip.AreaCentroid() + Eigen::Vector2d(0.5, 0.0);
  EXPECT_NEAR((m.AreaCentroid() - c).norm(), 0.0, 1e-15);
  // Chain stays closed and counter-clockwise.
  for (size_t i = 0; i < m.pieces().size(); ++i)
    EXPECT_NEAR((m.pieces()[i].end - m.pieces()[(i + 1) % m.pieces().size()].start).norm(), 0.0,
                1e-15);
  ExpectMomentsNear(ComputeMoments(m), SampledMoments(m), 1e-15);
}

TEST(LipTest, RejectsDegenerateLips) {
  EXPECT_THROW(Lip::Circle(0.0, {0, 0}), GeometryError);
  EXPECT_THROW(Lip::Circle(std::nan(""), {0, 0}), GeometryError);
  EXPECT_THROW(Lip::Square(-1.0, {0, 0}, 0), GeometryError);
  EXPECT_THROW(Lip::RoundedRectangle({0.1, 0.04}, 0.03, {0, 0}, 0), GeometryError);
  EXPECT_THROW(Lip::Polygon({{0, 0}, {1, 0}}, {0, 0}, 0), GeometryError);
  EXPECT_THROW(Lip::Polygon({{0, 0}, {1, 0}, {2, 0}}, {0, 0}, 0), GeometryError);  // zero area
  EXPECT_THROW(Lip::Polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {0, 0}, 0),
               GeometryError);  // repeated
  EXPECT_THROW(Lip::Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, {0, 0}, 0),
               GeometryError);  // bow tie
  EXPECT_NO_THROW(Lip::Polygon({{0, 0}, {1, 0}, {0, 1}}, {0, 0}, 0));
}

TEST(LipTest, GaussLegendreIsExactForPolynomials) {
  // An order-n rule integrates t^k exactly on [0, 1] for k <= 2n - 1: 1/(k+1).
  for (int n : {1, 2, 4, 8, 16}) {
    std::vector<double> x, w;
    GaussLegendre01(n, &x, &w);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += w[i] * std::pow(x[i], k);
      EXPECT_NEAR(s, 1.0 / (k + 1), 1e-14) << "n=" << n << " k=" << k;
    }
  }
}

}  // namespace
}  // namespace holdfast
