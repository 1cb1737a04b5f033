// The friction integrals: the closed forms on segments and full circles against quadrature, the
// arc rules against a dense fixed rule and a graded one, and G and H against finite differences
// of D and G.
#include "model/friction_integrals.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "holdfast/geometry/lip.h"

namespace holdfast {
namespace {

LipPiece Segment(Eigen::Vector2d a, Eigen::Vector2d b) {
  LipPiece p;
  p.kind = LipPiece::Kind::kSegment;
  p.start = a;
  p.end = b;
  return p;
}

TEST(FrictionIntegralsTest, SegmentClosedFormMatchesQuadrature) {
  // Independent method: composite Gauss-Legendre with 400 panels of order 8 (the integrands of
  // R and W are smooth off the segment, so this is exact to rounding for K away from it).
  const LipPiece seg = Segment({-0.03, 0.01}, {0.05, 0.04});
  const AffineLinePressure pr{1500.0, {-8000.0, 12000.0}};
  const std::vector<Eigen::Vector2d> ks = {{0.0, 0.0},  {0.01, 0.03},   {0.2, -0.1},
                                           {-0.5, 0.7}, {0.01, 0.0226}, {0.09, 0.055}};
  for (const auto& k : ks) {
    const PointIntegrals cf = SegmentIntegralsAboutPoint(seg, pr, k, true);
    const PointIntegrals qd = QuadratureIntegralsAboutPoint(seg, pr, k, 400, 8);
    const double scale = std::abs(cf.r) + 1e-3;
    EXPECT_NEAR(cf.r, qd.r, 1e-12 * scale) << k.transpose();
    EXPECT_NEAR((cf.w - qd.w).norm(), 0.0, 1e-11 * cf.w.norm()) << k.transpose();
    EXPECT_NEAR((cf.s - qd.s).norm(), 0.0, 1e-9 * cf.s.norm()) << k.transpose();
  }
}

TEST(FrictionIntegralsTest, SegmentThroughK) {
  // K on the segment: R and W stay finite and continuous; compare with K just off the line
  // (the integrands are bounded, so the integrals are continuous in K). W's normal part is
  // h int p / r ds ~ 2 p h ln(1/h): about 2.5e-10 at h = 1e-14 with p ~ 1150 N/m.
  const LipPiece seg = Segment({0.0, 0.0}, {0.1, 0.0});
  const AffineLinePressure pr{1000.0, {5000.0, 0.0}};
  const PointIntegrals on = SegmentIntegralsAboutPoint(seg, pr, {0.03, 0.0}, false);
  const PointIntegrals off = SegmentIntegralsAboutPoint(seg, pr, {0.03, 1e-14}, false);
  EXPECT_NEAR(on.r, off.r, 1e-12);
  EXPECT_NEAR((on.w - off.w).norm(), 0.0, 1e-9);
  // And the closed form just off the line against its own asymptote h (asinh(b/h) + asinh(a/h)).
  const double h = 1e-10;
  const PointIntegrals near = SegmentIntegralsAboutPoint(seg, pr, {0.03, h}, false);
  // With p = p_K + p' s along the piece (p_K = 1150 N/m, p' = 5000 N/m^2, s from -0.03 to 0.07):
  // W_n = h int (p_K + p' s) / r ds, exactly -(h p_K (asinh(0.07/h) + asinh(0.03/h)) + h p' (r2 -
  // r1)) (n points to -y here, so h = -1e-10 along n).
  const double wn = -h * (1150.0 * (std::asinh(0.07 / h) + std::asinh(0.03 / h)) +
                          5000.0 * (std::hypot(0.07, h) - std::hypot(0.03, h)));
  EXPECT_NEAR(near.w.y(), wn, 1e-9 * std::abs(wn));
  // Closed form on the line: R = int p |x - 0.03| dx, W_x = int p sign(x - 0.03) dx.
  auto p = [](double x) { return 1000.0 + 5000.0 * x; };
  auto P = [](double x) { return 1000.0 * x + 2500.0 * x * x; };                  // int p
  auto Q = [](double x) { return 1000.0 * x * x / 2 + 5000.0 * x * x * x / 3; };  // int p x
  (void)p;
  const double k = 0.03;
  const double r = (k * (P(k) - P(0)) - (Q(k) - Q(0))) + ((Q(0.1) - Q(k)) - k * (P(0.1) - P(k)));
  const double wx = (P(0.1) - P(k)) - (P(k) - P(0));
  EXPECT_NEAR(on.r, r, 1e-12);
  EXPECT_NEAR(on.w.x(), wx, 1e-10);
  EXPECT_NEAR(on.w.y(), 0.0, 1e-12);
}

// Dense fixed quadrature of D and G for a twist, straight from the definitions.
TwistIntegrals DenseTwist(const LipPiece& piece, const AffineLinePressure& pr,
                          const Eigen::Vector3d& xi) {
  TwistIntegrals t;
  std::vector<double> x, w;
  GaussLegendre01(8, &x, &w);
  const int panels = 20000;
  const double len = piece.Length();
  for (int j = 0; j < panels; ++j)
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector2d p = piece.PointAt((j + x[i]) / panels);
      const double dl = w[i] * len / panels * pr.At(p);
      const Eigen::Vector2d v(xi.x() - xi.z() * p.y(), xi.y() + xi.z() * p.x());
      const double n = v.norm();
      t.d += dl * n;
      if (n > 0)
        t.g += dl * Eigen::Vector3d(v.x() / n, v.y() / n, (p.x() * v.y() - p.y() * v.x()) / n);
    }
  return t;
}

TEST(FrictionIntegralsTest, CircleMatchesDenseQuadrature) {
  // A full circle (closed form or periodic trapezoidal rule) against 160 000 fixed Gauss points,
  // for K inside, near, on and far from the lip, and for a translation.
  const Lip circle = Lip::Circle(0.05, {0.01, -0.02});
  const LipPiece& arc = circle.pieces()[0];
  const AffineLinePressure pr{2000.0, {-9000.0, 4000.0}};
  const std::vector<Eigen::Vector3d> xis = {
      {0.0, 0.0, 1.0},       // K = origin (inside)
      {-0.02, 0.04, 1.0},    // K = (-0.04, -0.02): on the circle
      {0.02, -0.041, -1.0},  // K = (-0.041, -0.02): 1 mm outside
      {1.0, 0.3, 0.0},       // translation
      {0.5, 0.2, 1e-3},      // K far away
  };
  for (const auto& xi : xis) {
    const TwistIntegrals a = IntegrateTwist(arc, pr, xi, false);
    const TwistIntegrals d = DenseTwist(arc, pr, xi);
    EXPECT_NEAR(a.d, d.d, 1e-10 * std::abs(d.d)) << xi.transpose();
    EXPECT_NEAR((a.g - d.g).norm(), 0.0, 1e-9 * d.g.norm()) << xi.transpose();
  }
}

// G = dD/dxi and H = dG/dxi of the sum over `pieces` against central differences (step 1e-6
// relative) of D and G.
void ExpectDerivativesMatchFiniteDifferences(const std::vector<LipPiece>& pieces,
                                             const AffineLinePressure& pr,
                                             const Eigen::Vector3d& xi) {
  auto total = [&](const Eigen::Vector3d& x, bool h) {
    TwistIntegrals t;
    for (const auto& p : pieces) t += IntegrateTwist(p, pr, x, h);
    return t;
  };
  const TwistIntegrals t = total(xi, true);
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(c) = 1e-6 * xi.norm();
    const TwistIntegrals tp = total(xi + e, false), tm = total(xi - e, false);
    const double dd = (tp.d - tm.d) / (2 * e(c));
    EXPECT_NEAR(t.g(c), dd, 1e-5 * t.g.norm()) << xi.transpose() << " " << c;
    const Eigen::Vector3d dg = (tp.g - tm.g) / (2 * e(c));
    EXPECT_NEAR((t.h.col(c) - dg).norm(), 0.0, 1e-4 * t.h.norm()) << xi.transpose() << " " << c;
  }
}

TEST(FrictionIntegralsTest, GradientAndHessianMatchFiniteDifferences) {
  // On a square made of segments (closed form) and a circle (closed form or trapezoidal rule),
  // for random twists.
  std::vector<LipPiece> pieces = Lip::Square(0.1, {0.02, 0.0}, 0.3).pieces();
  pieces.push_back(Lip::Circle(0.04, {0.2, 0.05}).pieces()[0]);
  const AffineLinePressure pr{1500.0, {3000.0, -2000.0}};
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial)
    ExpectDerivativesMatchFiniteDifferences(pieces, pr,
                                            Eigen::Vector3d(n(rng), n(rng), 10.0 * n(rng)));
}

TEST(FrictionIntegralsTest, CircleDerivativesMatchFiniteDifferencesInEveryRegime) {
  // A full circle with K at the centre, inside and outside the closed form's range (trapezoidal
  // rule), near the lip on both sides (closed form), and a translation.
  const Lip circle = Lip::Circle(0.04, {0.01, 0.02});
  const LipPiece& arc = circle.pieces()[0];
  const AffineLinePressure pr{2500.0, {-12000.0, 7000.0}};
  for (double rel : {0.0, 0.05, 0.5, 0.95, 1.05, 3.0, 300.0}) {
    const Eigen::Vector2d k =
        arc.center + rel * arc.radius * Eigen::Vector2d(std::cos(1.0), std::sin(1.0));
    const double omega = -2.0;
    ExpectDerivativesMatchFiniteDifferences({arc}, pr,
                                            Eigen::Vector3d(omega * k.y(), -omega * k.x(), omega));
  }
  ExpectDerivativesMatchFiniteDifferences({arc}, pr, Eigen::Vector3d(0.7, -0.4, 0.0));
}

}  // namespace
}  // namespace holdfast

namespace holdfast {
namespace {

// Reference for arcs near K: 16-point Gauss on a mesh graded geometrically (ratio 1/2, down to
// 2^-50 of the interval, and one panel on the rest) towards the arc point nearest K, where the
// integrand has its kink or near-kink. Independent of the library's sinh transformation and
// closed forms.
struct GradedNode {
  double th;      // angle on the arc, rad
  double t;       // th minus the angle th_k of K about the centre, formed without cancellation
  double weight;  // m of lip length
};

std::vector<GradedNode> GradedArcNodes(const LipPiece& arc, const Eigen::Vector2d& k) {
  std::vector<double> x, w;
  GaussLegendre01(16, &x, &w);
  double lo = arc.sweep >= 0 ? arc.theta0 : arc.theta0 + arc.sweep;
  const double span = std::abs(arc.sweep);
  double th_k = std::atan2(k.y() - arc.center.y(), k.x() - arc.center.x());
  while (th_k < lo) th_k += 2 * std::numbers::pi;
  while (th_k > lo + span) th_k -= 2 * std::numbers::pi;
  std::vector<std::pair<double, double>> sides;  // (singular end, other end)
  if (span >= 2 * std::numbers::pi) {
    sides = {{th_k, th_k - std::numbers::pi}, {th_k, th_k + std::numbers::pi}};  // periodic
  } else if (th_k >= lo && th_k <= lo + span) {
    sides = {{th_k, lo}, {th_k, lo + span}};
  } else {
    sides = {{lo, lo + span}};
  }
  std::vector<GradedNode> nodes;
  for (const auto& [a, b] : sides) {
    if (a == b) continue;
    // The panel [v0, v1] in units of the side, from its singular end a.
    auto panel = [&](double v0, double v1) {
      for (int i = 0; i < 16; ++i) {
        const double off = (b - a) * (v0 + (v1 - v0) * x[i]);
        nodes.push_back(
            {a + off, (a - th_k) + off, arc.radius * std::abs(b - a) * (v1 - v0) * w[i]});
      }
    };
    for (int j = 0; j <= 50; ++j) {
      const double u0 = j == 50 ? 0.0 : std::ldexp(1.0, -j - 1), u1 = std::ldexp(1.0, -j);
      const int sub = j == 0 ? 16 : 1;
      for (int q = 0; q < sub; ++q) panel(u0 + (u1 - u0) * q / sub, u0 + (u1 - u0) * (q + 1) / sub);
    }
  }
  return nodes;
}

// D and G of a rotation about a finite point by the graded rule.
TwistIntegrals GradedArcReference(const LipPiece& arc, const AffineLinePressure& pr,
                                  const Eigen::Vector3d& xi) {
  const Eigen::Vector2d k(-xi.y() / xi.z(), xi.x() / xi.z());
  TwistIntegrals t;
  for (const GradedNode& node : GradedArcNodes(arc, k)) {
    const Eigen::Vector2d p =
        arc.center + arc.radius * Eigen::Vector2d(std::cos(node.th), std::sin(node.th));
    const double dl = node.weight * pr.At(p);
    const Eigen::Vector2d v(xi.x() - xi.z() * p.y(), xi.y() + xi.z() * p.x());
    const double n = v.norm();
    t.d += dl * n;
    if (n > 0)
      t.g += dl * Eigen::Vector3d(v.x() / n, v.y() / n, (p.x() * v.y() - p.y() * v.x()) / n);
  }
  return t;
}

// R, W and S about K by the graded rule, from their definitions. P - K is formed in polar
// coordinates about the centre (rho, e: K), as ((r - rho) - 2 r sin^2(t/2)) e + r sin t n, so
// that it keeps its digits 1e-6 r from K, where S takes much of its value.
PointIntegrals GradedPointReference(const LipPiece& arc, const AffineLinePressure& pr,
                                    const Eigen::Vector2d& k) {
  const Eigen::Vector2d dc = k - arc.center;
  const double rho = dc.norm();
  const Eigen::Vector2d e = dc / rho, n(-e.y(), e.x());
  PointIntegrals out;
  for (const GradedNode& node : GradedArcNodes(arc, k)) {
    const Eigen::Vector2d p =
        arc.center + arc.radius * Eigen::Vector2d(std::cos(node.th), std::sin(node.th));
    const double dl = node.weight * pr.At(p);
    const double half = std::sin(0.5 * node.t);
    const Eigen::Vector2d dk =
        ((arc.radius - rho) - 2 * arc.radius * half * half) * e + arc.radius * std::sin(node.t) * n;
    const double r = dk.norm();
    out.r += dl * r;
    if (r > 0) {
      out.w += dl * dk / r;
      out.s += dl * dk * dk.transpose() / (r * r * r);
    }
  }
  return out;
}

TEST(FrictionIntegralsTest, CircleClosedFormMatchesGradedReference) {
  // The elliptic-integral closed form of R, W, S on a full circle against the graded
  // quadrature above, over the range where IntegrateTwist uses it (0.2 r to 100 r from the
  // centre), through the lip and 1e-6 r from it, with a pressure that varies by +-25 % round
  // the lip. Scales: |W| <= \int p dl and |S| <= trace S = \int p / |P - K| dl (p > 0 here).
  // Tolerances: the worst errors seen are 4e-15 at 0.2 r and 100 r, where the closed form
  // loses digits to its division by B^3, and 1.3e-14 on the lip, where E comes from K ~ 21 and
  // the mean's sum; the reference sums 3 000 terms rounded at 1e-16. S is log-infinite on the
  // lip (the closed form bounds it there): it is compared off it.
  const Lip circle = Lip::Circle(0.04, {0.01, 0.02});
  const LipPiece& arc = circle.pieces()[0];
  const AffineLinePressure pr{2500.0, {-12000.0, 7000.0}};
  const double load = 2.0 * std::numbers::pi * arc.radius * pr.At(arc.center);  // \int p dl
  for (double rel :
       {0.2, 0.35, 0.6, 0.9, 0.99, 0.999999, 1.0, 1.000001, 1.01, 1.2, 2.0, 7.0, 30.0, 100.0})
    for (double ang : {0.0, 1.1, 2.5, 4.0, 5.9}) {
      const Eigen::Vector2d k =
          arc.center + rel * arc.radius * Eigen::Vector2d(std::cos(ang), std::sin(ang));
      const PointIntegrals cf = CircleIntegralsAboutPoint(arc, pr, k, true);
      const PointIntegrals ref = GradedPointReference(arc, pr, k);
      EXPECT_NEAR(cf.r, ref.r, 1e-13 * ref.r) << rel << " " << ang;
      EXPECT_NEAR((cf.w - ref.w).norm(), 0.0, 1e-13 * load) << rel << " " << ang;
      if (rel != 1.0) {
        EXPECT_NEAR((cf.s - ref.s).norm(), 0.0, 1e-12 * ref.s.trace()) << rel << " " << ang;
      }
    }
}

TEST(FrictionIntegralsTest, ArcRulesMatchGradedReference) {
  // The arc rules against the graded reference, for K swept from the centre through the lip (on
  // it exactly, and 1e-4 r off it) to far outside: on a full circle (closed form or periodic
  // trapezoidal rule), on the quarter arcs of a slot cup and on a clockwise three-quarter arc
  // (plain and sinh-transformed Gauss).
  const AffineLinePressure pr{2500.0, {-12000.0, 7000.0}};
  std::vector<LipPiece> arcs = {Lip::Circle(0.04, {0.01, 0.02}).pieces()[0]};
  LipPiece three_quarters = arcs[0];
  three_quarters.theta0 = 0.7;
  three_quarters.sweep = -1.5 * std::numbers::pi;
  arcs.push_back(three_quarters);
  const Lip slot = Lip::RoundedRectangle({0.1, 0.05}, 0.02, {0.0, 0.0}, 0.4);
  for (const auto& p : slot.pieces())
    if (p.kind == LipPiece::Kind::kArc) arcs.push_back(p);
  for (const auto& arc : arcs)
    for (double rel : {0.0, 0.05, 0.3, 0.6, 0.9, 0.95, 0.999, 1.0, 1.0001, 1.05, 1.2, 1.7, 3.0,
                       20.0, 150.0, 1000.0})
      for (double ang : {0.3, 2.0, 4.4}) {
        const Eigen::Vector2d k =
            arc.center + rel * arc.radius * Eigen::Vector2d(std::cos(ang), std::sin(ang));
        const double omega = 1.3;
        const Eigen::Vector3d xi(omega * k.y(), -omega * k.x(), omega);  // rotation about k
        const TwistIntegrals a = IntegrateTwist(arc, pr, xi, false);
        const TwistIntegrals b = GradedArcReference(arc, pr, xi);
        EXPECT_NEAR(a.d, b.d, 1e-12 * std::abs(b.d)) << rel << " " << ang;
        EXPECT_NEAR((a.g - b.g).norm(), 0.0, 1e-11 * b.g.norm()) << rel << " " << ang;
      }
}

}  // namespace
}  // namespace holdfast
