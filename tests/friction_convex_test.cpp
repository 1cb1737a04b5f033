// The convex check of f_min (SOCP by Ipopt): against the paper's example, the closed forms of
// eqs. 8 and 9, loads built from a prescribed twist, and the K solve (SolveFriction) on random
// single cups and multi-cup grippers.
#include "model/friction_convex.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "canonical_problems.h"
#include "holdfast/model/detachment.h"
#include "holdfast/model/friction_solve.h"

namespace holdfast {
namespace {

using testing::PaperExample;
constexpr double kPi = std::numbers::pi;

// The unit twist (vx, vy, omega * extent) of either solver re-expressed about the lip centroid C,
// (v(C), omega * extent) normalised: in the gripper frame a cup far from O has |v(O)| >> |v(C)|,
// which would make an angle between raw twists blind to errors in the turning part.
Eigen::Vector3d TwistAboutCentroid(const Gripper& g, const Eigen::Vector3d& twist) {
  const double ext = g.Extent();
  const Eigen::Vector2d& c = g.LipCentroid();
  const double omega = twist.z() / ext;
  const Eigen::Vector3d about_c(twist.x() - omega * c.y(), twist.y() + omega * c.x(), twist.z());
  return about_c.normalized();
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// K = (-vy / omega, vx / omega) from a unit twist (vx, vy, omega * extent), m.
Eigen::Vector2d RotationPoint(const Gripper& g, const Eigen::Vector3d& twist) {
  return g.Extent() * Eigen::Vector2d(-twist.y(), twist.x()) / twist.z();
}

// Worst disagreements over a set of cases, printed at the end of a test for the record.
struct Agreement {
  int cases = 0;
  int with_k = 0;
  double worst_f = 0.0;      // |f_convex - f_K| / f_K
  double worst_angle = 0.0;  // rad, between the twists about C
  double worst_k = 0.0;      // |K_convex - K_K| / extent, K within kNearK extents of C
  int max_iterations = 0;    // Ipopt's
  void Print(const char* what) const {
    std::printf(
        "[%s] %d cases (%d with K near the lips): worst |df|/f %.2e, twist angle %.2e rad, "
        "|dK|/extent %.2e; Ipopt iterations <= %d\n",
        what, cases, with_k, worst_f, worst_angle, worst_k, max_iterations);
  }
};

constexpr double kNearK = 3.0;  // extents: K is compared as a point within this distance of C

// The K solve and the SOCP on one problem, to the brief's tolerances: 1e-4 relative in f,
// 1e-3 rad between the twists about C, 1e-3 extents in K. Both methods are far more accurate
// than that (the SOCP's f to ~1e-8 with its refinement near K, its K to ~3e-5 extents in the
// worst case of K on a lip; the K solve's residual is 1e-11): observed worst differences are
// ~1e-8 in f and ~1e-7 in the twist. A miss is a real disagreement, not noise.
void ExpectAgreement(const Gripper& g, const PressureField& field, const Wrench& w,
                     const std::string& label, Agreement* agg) {
  const FrictionSolution k = SolveFriction(g, field, w);
  ASSERT_EQ(k.status, FrictionStatus::kSolved) << label << ": " << k.message;
  const ConvexFrictionResult c = SolveFrictionConvex(g, field, w);
  ASSERT_EQ(c.status, ConvexFrictionStatus::kSolved) << label << ": " << c.message;
  const double df = std::abs(c.f_min - k.f_min) / k.f_min;
  const double angle = AngleBetween(TwistAboutCentroid(g, c.twist), TwistAboutCentroid(g, k.twist));
  EXPECT_LT(df, 1e-4) << label << ": f convex " << c.f_min << " K solve " << k.f_min
                      << " (K-solve residual " << FrictionResidual(g, field, w, k) << ")";
  EXPECT_LT(angle, 1e-3) << label << ": twist convex " << c.twist.transpose() << " K solve "
                         << k.twist.transpose();
  agg->cases++;
  agg->worst_f = std::max(agg->worst_f, df);
  agg->worst_angle = std::max(agg->worst_angle, angle);
  agg->max_iterations = std::max(agg->max_iterations, c.iterations);
  if (k.has_k() && (k.k - g.LipCentroid()).norm() < kNearK * g.Extent()) {
    const double dk = (RotationPoint(g, c.twist) - k.k).norm() / g.Extent();
    EXPECT_LT(dk, 1e-3) << label << ": K convex " << RotationPoint(g, c.twist).transpose()
                        << " K solve " << k.k.transpose();
    agg->with_k++;
    agg->worst_k = std::max(agg->worst_k, dk);
  }
}

std::string Describe(const Lip& lip, const Wrench& w, double vl) {
  std::ostringstream os;
  os.precision(17);
  os << "lip " << ToString(lip.shape()) << " centre (" << lip.center().transpose()
     << ") vertices [";
  for (const auto& v : lip.Vertices()) os << "(" << v.transpose() << ") ";
  os << "] radius " << lip.Radius() << " wrench [";
  for (double x : w.ToArray()) os << x << " ";
  os << "] vl " << vl;
  return os.str();
}

TEST(FrictionConvexTest, PaperExampleAtNinetyDegrees) {
  // docs/model.md "Reproducing the paper": with Mg = 333 N the model gives f = 0.290 and
  // K = (-0.080, -0.072) m at beta = 90, vl = 0.64 (the paper's 0.306 and (-0.078, -0.074)
  // correspond to Mg of about 347 N); and the K solve to 1e-4 relative.
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(90).wrench;
  const PressureField field = g.Solve(w, PaperExample::kVl);
  const ConvexFrictionResult c = SolveFrictionConvex(g, field, w);
  ASSERT_EQ(c.status, ConvexFrictionStatus::kSolved) << c.message;
  EXPECT_TRUE(c.ok());
  EXPECT_NEAR(c.f_min, 0.290, 0.0005);
  const Eigen::Vector2d k = RotationPoint(g, c.twist);
  EXPECT_NEAR(k.x(), -0.080, 0.001);
  EXPECT_NEAR(k.y(), -0.072, 0.001);
  EXPECT_LT(c.twist.z(), 0.0);  // Tz = -Mg x_G < 0: the part turns clockwise
  const FrictionSolution s = SolveFriction(g, field, w);
  ASSERT_EQ(s.status, FrictionStatus::kSolved) << s.message;
  EXPECT_NEAR(c.f_min, s.f_min, 1e-4 * s.f_min);
  EXPECT_NEAR((k - s.k).norm(), 0.0, 1e-5);
}

TEST(FrictionConvexTest, Eq8TangentialForceThroughCentre) {
  // Eq. 8: a tangential force through the centre of a point-symmetric cup with uniform pressure
  // (Tx = Ty = 0) slides it along the force with f = |F_t| / \int p dl, \int p dl = Fz + F_V.
  // Translation makes the discrete dissipation exact (sum of weights = lip length), so only
  // Ipopt's tolerance is left: 1e-8.
  const double p_atm = 1e5, vl = 0.6;
  for (const Lip& lip :
       {Lip::Circle(0.05, {0, 0}), Lip::Square(0.2, {0, 0}, 0.0), Lip::Square(0.1, {0, 0}, 0.4)}) {
    const Gripper g({Cup{lip, 1.0, ""}}, p_atm);
    Wrench w;
    w.force = Eigen::Vector3d(30.0, -45.0, 12.0);
    const PressureField field = g.Solve(w, vl);
    ASSERT_NEAR(field.a, 0.0, 1e-9);
    ASSERT_NEAR(field.b, 0.0, 1e-9);
    const double normal = w.force.z() + vl * p_atm * lip.Area();
    const ConvexFrictionResult c = SolveFrictionConvex(g, field, w);
    ASSERT_EQ(c.status, ConvexFrictionStatus::kSolved) << c.message;
    EXPECT_NEAR(c.f_min, std::hypot(30.0, 45.0) / normal, 1e-8 * c.f_min) << ToString(lip.shape());
    EXPECT_NEAR(c.twist.z(), 0.0, 1e-6);
    // Sliding along the force: friction on the part opposes it.
    EXPECT_NEAR(c.twist.head<2>().normalized().dot(Eigen::Vector2d(30, -45).normalized()), 1.0,
                1e-10);
  }
}

TEST(FrictionConvexTest, Eq9PureTorsionOnSquare) {
  // Eq. 9: pure torsion on a centred square with uniform pressure turns it about its centre with
  // Tz = c L f F_V, c = \int_{-1/2}^{1/2} sqrt(l^2 + 1/4) dl = sqrt(2)/4 + asinh(1)/4. |v| is
  // smooth on the lip, so the discretisation error is far below the 1e-8 asked here.
  const double c = std::sqrt(2.0) / 4 + std::asinh(1.0) / 4;
  const double side = 0.2, p_atm = 97500.0, vl = 0.5;
  const Gripper g({Cup{Lip::Square(side, {0, 0}, 0), 1.0, ""}}, p_atm);
  for (double tz : {25.0, -40.0}) {
    Wrench w;
    w.torque.z() = tz;
    const ConvexFrictionResult r = SolveFrictionConvex(g, g.Solve(w, vl), w);
    ASSERT_EQ(r.status, ConvexFrictionStatus::kSolved) << r.message;
    const double fv = vl * p_atm * side * side;
    EXPECT_NEAR(std::abs(tz) / (side * fv * r.f_min), c, 1e-8 * c);
    EXPECT_NEAR(r.twist.head<2>().norm(), 0.0, 1e-6);  // K at the centre
    EXPECT_EQ(r.twist.z() > 0, tz > 0);                // the part turns with the torque
  }
}

// The friction wrench per unit f, G(xi) = \int p J^T v/|v| dl (friction_integrals.h), computed
// here independently: composite 16-point Gauss-Legendre on every piece, cut at the lip point
// where v = 0 when K lies on the piece, so that no panel straddles the kink of |v| (on each side
// v/|v| is smooth, on an arc |P - K| = 2 r |sin((theta - phi) / 2)|): exact to rounding.
Eigen::Vector3d FrictionWrenchPerUnitF(const Gripper& g, const PressureField& field,
                                       const Eigen::Vector3d& xi) {
  std::vector<double> x, w;
  GaussLegendre01(16, &x, &w);
  const Eigen::Vector2d k(-xi.y() / xi.z(), xi.x() / xi.z());
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const Cup& cup : g.cups())
    for (const LipPiece& piece : cup.lip.pieces()) {
      // Parameter of K on the piece, if it lies on it.
      double t_k = -1.0;
      if (piece.kind == LipPiece::Kind::kSegment) {
        const Eigen::Vector2d d = piece.end - piece.start;
        const double t = (k - piece.start).dot(d) / d.squaredNorm();
        if ((piece.start + t * d - k).norm() < 1e-12 * d.norm()) t_k = t;
      } else if (std::abs((k - piece.center).norm() - piece.radius) < 1e-12 * piece.radius) {
        const double phi = std::atan2(k.y() - piece.center.y(), k.x() - piece.center.x());
        double d = std::fmod(phi - piece.theta0, 2 * kPi);  // turn in the sweep's direction
        if (piece.sweep > 0 && d < 0) d += 2 * kPi;
        if (piece.sweep < 0 && d > 0) d -= 2 * kPi;
        t_k = d / piece.sweep;
      }
      std::vector<double> cuts = {0.0, 1.0};
      if (t_k > 0.0 && t_k < 1.0) cuts.insert(cuts.begin() + 1, t_k);
      const double len = piece.Length();
      constexpr int kPanels = 32;
      for (size_t c = 0; c + 1 < cuts.size(); ++c)
        for (int j = 0; j < kPanels; ++j)
          for (size_t i = 0; i < x.size(); ++i) {
            const double h = (cuts[c + 1] - cuts[c]) / kPanels;
            const Eigen::Vector2d p = piece.PointAt(cuts[c] + (j + x[i]) * h);
            const Eigen::Vector2d v(xi.x() - xi.z() * p.y(), xi.y() + xi.z() * p.x());
            const Eigen::Vector2d vh = v.normalized();
            total += field.At(p, cup.stiffness) * w[i] * h * len *
                     Eigen::Vector3d(vh.x(), vh.y(), p.x() * vh.y() - p.y() * vh.x());
          }
    }
  return total;
}

TEST(FrictionConvexTest, LoadFromPrescribedTwist) {
  // For any twist xi the load L = G(xi) is held with f = 1 exactly, turning about xi's K: G is
  // the gradient of the convex, 1-homogeneous dissipation D, so xi is optimal for it and
  // f = 1 / D(xi / D(xi)) = 1. K on a lip (corner, edge, circle) puts the kink of |v| on the
  // lip, the worst case of the Gauss sampling: without refinement f is then only O(h^2) and K
  // O(h) accurate (measured: 3e-6 and 1e-3 extents); the refinement near K restores 1e-7 in f
  // (Ipopt's tol times the sample count, about 1e-8, plus the sampling) and 1e-4 extents in K.
  // Away from the lips the first sampling is already spectrally accurate.
  const Gripper g({Cup{Lip::Square(0.1, {0.05, -0.02}, 0.3), 1.0, ""},
                   Cup{Lip::Circle(0.03, {-0.1, 0.04}), 1.5, ""}},
                  101325.0);
  Wrench hold;
  hold.force.z() = -20.0;
  hold.torque = Eigen::Vector3d(1.0, -0.5, 0.0);
  const PressureField field = g.Solve(hold, MinimumVacuum(g, hold).vl_min + 0.2);
  ASSERT_GT(MinimumPressure(g, field).value, 0.0);
  const Lip& square = g.cups()[0].lip;
  struct Prescribed {
    Eigen::Vector2d k;
    bool on_lip;
  };
  const std::vector<Prescribed> cases = {
      {square.Vertices()[1], true},                                 // a corner
      {0.5 * (square.Vertices()[2] + square.Vertices()[3]), true},  // mid-edge
      {square.pieces()[0].PointAt(0.37), true},                     // on an edge
      {Eigen::Vector2d(-0.1, 0.04) + 0.03 * Eigen::Vector2d(std::cos(0.7), std::sin(0.7)), true},
      {square.center(), false},               // inside a cup
      {Eigen::Vector2d(-0.02, 0.01), false},  // between the cups
      {Eigen::Vector2d(0.4, 0.3), false}};    // outside
  ConvexFrictionOptions unrefined;
  unrefined.refine_levels = 0;
  double worst_unrefined_f = 0.0, worst_unrefined_k = 0.0;
  for (const Prescribed& pc : cases)
    for (double omega : {2.0, -0.7}) {
      const Eigen::Vector3d xi(omega * pc.k.y(), -omega * pc.k.x(), omega);  // K = (-vy, vx)/omega
      const Eigen::Vector3d l = FrictionWrenchPerUnitF(g, field, xi);
      Wrench w;
      w.force.head<2>() = l.head<2>();
      w.torque.z() = l.z();
      const ConvexFrictionResult c = SolveFrictionConvex(g, field, w);
      ASSERT_EQ(c.status, ConvexFrictionStatus::kSolved) << c.message;
      EXPECT_NEAR(c.f_min, 1.0, 1e-7) << "K " << pc.k.transpose();
      EXPECT_LT((RotationPoint(g, c.twist) - pc.k).norm() / g.Extent(), pc.on_lip ? 1e-4 : 1e-6)
          << "K " << pc.k.transpose();
      EXPECT_EQ(c.twist.z() > 0, omega > 0);
      if (pc.on_lip && omega > 0) {
        const ConvexFrictionResult r = SolveFrictionConvex(g, field, w, unrefined);
        ASSERT_EQ(r.status, ConvexFrictionStatus::kSolved) << r.message;
        worst_unrefined_f = std::max(worst_unrefined_f, std::abs(r.f_min - 1.0));
        worst_unrefined_k =
            std::max(worst_unrefined_k, (RotationPoint(g, r.twist) - pc.k).norm() / g.Extent());
      }
    }
  std::printf(
      "[prescribed twist] without refinement, K on a lip: |f - 1| <= %.2e, "
      "|dK|/extent <= %.2e\n",
      worst_unrefined_f, worst_unrefined_k);
  // Refinement is what makes K accurate on the lips: without it K misses the 1e-4 extents
  // asserted above, while f stays well within the 1e-4 of the comparison with the K solve.
  EXPECT_LT(worst_unrefined_f, 1e-5);
  EXPECT_GT(worst_unrefined_k, 1e-4);
}

// A random simple polygon of about `size` (m) around the origin: convex (vertices in convex
// position on an ellipse) or star-shaped with alternating radii (non-convex for n >= 4).
std::vector<Eigen::Vector2d> RandomPolygon(std::mt19937& rng, double size, bool convex) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = std::uniform_int_distribution<int>(convex ? 3 : 4, convex ? 9 : 12)(rng);
  const double ax = size * (0.5 + 0.5 * u(rng)), ay = size * (0.3 + 0.7 * u(rng));
  std::vector<Eigen::Vector2d> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * (i + 0.7 * u(rng)) / n;
    const double r = convex ? 1.0 : (i % 2 == 0 ? 1.0 : 0.3 + 0.5 * u(rng));
    v.emplace_back(r * ax * std::cos(t), r * ay * std::sin(t));
  }
  return v;
}

// Every lip shape, of about `size` (m) (largest half-diagonal below 0.95 size), centred at
// `c` with a random angle: `kind` picks the shape, so that cycling it makes all occur.
Lip RandomShape(std::mt19937& rng, int kind, double size, const Eigen::Vector2d& c) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double angle = 2 * kPi * u(rng);
  const Eigen::Vector2d s = size * Eigen::Vector2d(0.3 + u(rng), 0.3 + u(rng));
  switch (kind % 8) {
    case 0:
      return Lip::Circle(0.5 * size, c);
    case 1:
      return Lip::Square(size, c, angle);
    case 2:
      return Lip::Rectangle(s, c, angle);
    case 3: {
      // Corner radius: sharp, tiny, a random fraction, or the full oval (slot cup).
      const double fractions[] = {0.0, 1e-3, u(rng), 1.0};
      const double fr = fractions[std::uniform_int_distribution<int>(0, 3)(rng)];
      return Lip::RoundedRectangle(s, 0.5 * s.minCoeff() * fr, c, angle);
    }
    case 4:
      return Lip::RoundedRectangle(s, 0.5 * s.minCoeff() * u(rng), c, angle);
    case 5:
    case 6:
      return Lip::Polygon(RandomPolygon(rng, 0.5 * size, true), c, angle);
    default:
      return Lip::Polygon(RandomPolygon(rng, 0.5 * size, false), c, angle);
  }
}

// A random load on a gripper whose lips have centroid `c`, area `area` (m^2) and extent `arm`
// (m): drawn about c, with a tangential force and a torsion of independent orders of magnitude
// (or one of them exactly zero) so that translation- and torsion-dominated slips both occur,
// then reduced to O (T_O = T_c + c x F).
Wrench RandomLoad(std::mt19937& rng, double p_atm, double area, double arm,
                  const Eigen::Vector2d& c) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double force = p_atm * area;  // N: the vacuum force at vl = 1
  double ft = std::pow(10.0, -4.0 + 3.5 * u(rng)), tz = std::pow(10.0, -4.0 + 3.5 * u(rng));
  switch (std::uniform_int_distribution<int>(0, 9)(rng)) {
    case 0:
      ft = 0.0;
      break;  // pure torsion about c
    case 1:
      tz = 0.0;
      break;  // force through c
    default:
      break;
  }
  const double th = 2 * kPi * u(rng);
  Wrench w;
  w.force = force * Eigen::Vector3d(ft * std::cos(th), ft * std::sin(th), 0.3 * n(rng));
  const Eigen::Vector3d t_c =
      force * arm * Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), tz * (u(rng) < 0.5 ? -1 : 1));
  w.torque = t_c + Eigen::Vector3d(c.x(), c.y(), 0.0).cross(w.force);
  return w;
}

// vl above vl_min by a margin from 1e-3 (a lip point nearly lifted) to 0.5.
double RandomVacuum(std::mt19937& rng, const Gripper& g, const Wrench& w) {
  const Detachment d = MinimumVacuum(g, w);
  return d.vl_min + std::pow(10.0, -3.0 + 2.7 * std::uniform_real_distribution<double>()(rng));
}

TEST(FrictionConvexTest, AgreesWithKSolveOnRandomSingleCups) {
  // The independent method: SolveFriction (Newton on the twist, adaptive quadrature) and the
  // SOCP agree on f (1e-4 relative) and the twist (1e-3 rad about C; K to 1e-3 extent when
  // within 3 extents) for every lip shape, pose, load and vacuum level.
  std::mt19937 rng(20070101);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p_atm = 101325.0;
  Agreement agg;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 200; ++i) {
    // 1 cm to 30 cm, anywhere within 0.3 m of O.
    const double size = std::pow(10.0, -2.0 + 1.5 * u(rng));
    const Lip lip =
        RandomShape(rng, i, size, Eigen::Vector2d(0.6 * u(rng) - 0.3, 0.6 * u(rng) - 0.3));
    const Gripper g({Cup{lip, 1.0, ""}}, p_atm);
    const Wrench w = RandomLoad(rng, p_atm, lip.Area(), g.Extent(), g.LipCentroid());
    const double vl = RandomVacuum(rng, g, w);
    const PressureField field = g.Solve(w, vl);
    ASSERT_GE(MinimumPressure(g, field).value, 0.0) << i;
    ExpectAgreement(g, field, w, "case " + std::to_string(i) + ": " + Describe(lip, w, vl), &agg);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  agg.Print("single cups");
  std::printf("[single cups] %.1f s\n", seconds);
}

TEST(FrictionConvexTest, AgreesWithKSolveOnMultiCupGrippers) {
  // As above, for 2 to 4 cups of mixed shapes and lip stiffness sharing one K and one f.
  std::mt19937 rng(347);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p_atm = 101325.0;
  Agreement agg;
  for (int i = 0; i < 20; ++i) {
    const int n_cups = 2 + i % 3;
    const double size = 0.03 + 0.05 * u(rng);
    std::vector<Cup> cups;
    std::ostringstream what;
    what.precision(17);
    double area = 0.0;
    for (int c = 0; c < n_cups; ++c) {
      // Cups on a 2x2 grid of pitch 2.5 sizes, jittered: they never overlap.
      const Eigen::Vector2d centre =
          2.5 * size * Eigen::Vector2d(c % 2, c / 2) + 0.2 * size * Eigen::Vector2d(u(rng), u(rng));
      // Alternately the shared canonical generator and this file's (convex polygons, special
      // corner radii).
      const Lip lip = c % 2 == 0 ? testing::RandomLip(rng, 0.5 * size, centre)
                                 : RandomShape(rng, std::uniform_int_distribution<int>(0, 7)(rng),
                                               size, centre);
      const double k = 0.5 + 1.5 * u(rng);
      cups.push_back(Cup{lip, k, ""});
      area += lip.Area();
      what << "[" << k << " " << ToString(lip.shape()) << " (" << lip.center().transpose() << ")] ";
    }
    const Gripper g(cups, p_atm);
    const Wrench w = RandomLoad(rng, p_atm, area, g.Extent(), g.LipCentroid());
    const double vl = RandomVacuum(rng, g, w);
    const PressureField field = g.Solve(w, vl);
    ASSERT_GE(MinimumPressure(g, field).value, 0.0) << i;
    ExpectAgreement(g, field, w, "gripper " + std::to_string(i) + ": " + what.str(), &agg);
  }
  agg.Print("multi-cup grippers");
}

TEST(FrictionConvexTest, NoTangentialLoad) {
  // Fx = Fy = Tz = 0: f = 0 without calling Ipopt (docs/model.md "Known cases").
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(0).wrench;
  const ConvexFrictionResult c = SolveFrictionConvex(g, g.Solve(w, PaperExample::kVl), w);
  EXPECT_EQ(c.status, ConvexFrictionStatus::kNoTangentialLoad);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.f_min, 0.0);
  EXPECT_EQ(c.twist, Eigen::Vector3d::Zero());
}

TEST(FrictionConvexTest, DetachedLipIsReported) {
  // Below vl_min (61.6 % near beta = 60, eq. 33) a lip point has negative pressure.
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(60).wrench;
  const ConvexFrictionResult c = SolveFrictionConvex(g, g.Solve(w, 0.3), w);
  EXPECT_EQ(c.status, ConvexFrictionStatus::kLipsUnloaded);
  EXPECT_FALSE(c.ok());
}

TEST(FrictionConvexTest, IpoptFailureIsReported) {
  // One iteration cannot reach the tolerance: kFailed, with Ipopt's status in the message.
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(90).wrench;
  ConvexFrictionOptions o;
  o.max_iterations = 1;
  const ConvexFrictionResult c = SolveFrictionConvex(g, g.Solve(w, PaperExample::kVl), w, o);
  EXPECT_EQ(c.status, ConvexFrictionStatus::kFailed);
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.message.find("MAXITER_EXCEEDED"), std::string::npos) << c.message;
}

TEST(FrictionConvexTest, InvalidOptionsThrow) {
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(90).wrench;
  const PressureField field = g.Solve(w, PaperExample::kVl);
  ConvexFrictionOptions o;
  o.order = 17;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("order"), std::string::npos);
  EXPECT_THROW(SolveFrictionConvex(g, field, w, o), std::invalid_argument);
  o = {};
  o.tolerance = 0.0;
  EXPECT_THROW(SolveFrictionConvex(g, field, w, o), std::invalid_argument);
  EXPECT_EQ(ToString(ConvexFrictionStatus::kLipsUnloaded), "lips_unloaded");
}

}  // namespace
}  // namespace holdfast
