// The gripper model (issue 3): one cup against the single-cup model and the square's closed
// forms; random grippers against the convex friction check (an independent method) and a direct
// check of p >= 0 on a fine sampling of the lips; invariance under rigid motions of the plane;
// equal shares of a symmetric lift; per-cup vacuum against superposition and quadrature of
// eqs. 17-19; the vacuum against slip against eq. 8; EvaluateCases independent of the threads.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "canonical_problems.h"
#include "holdfast/model/detachment.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/friction_solve.h"
#include "holdfast/model/vacuum_needed.h"
#include "model/friction_convex.h"

namespace holdfast {
namespace {

using testing::PaperExample;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Matrix2d Rotation(double theta) { return Eigen::Rotation2Dd(theta).toRotationMatrix(); }

// The gripper moved rigidly by x -> q x + t: every lip mapped, stiffness and circuits kept.
Gripper Moved(const Gripper& g, const Eigen::Matrix2d& q, const Eigen::Vector2d& t) {
  std::vector<Cup> cups = g.cups();
  for (Cup& c : cups) c.lip = c.lip.Transformed(q, t);
  return Gripper(std::move(cups), g.p_atm());
}

// A pressure field seen after the move: p'(q x + t) = p(x), so (a', b') = q (a, b) and
// p0' = p0 - (a', b') . t.
PressureField MovedField(const PressureField& f, const Eigen::Matrix2d& q,
                         const Eigen::Vector2d& t) {
  const Eigen::Vector2d grad = q * Eigen::Vector2d(f.a, f.b);
  return {f.p0 - grad.dot(t), grad.x(), grad.y()};
}

// Everything the model says about one load at one level.
struct Outcome {
  PressureField field;
  PressureMinimum p_min;
  Detachment detachment;
  FrictionSolution friction;
  std::vector<double> line_loads;  // Gripper::CupLineLoad, N
  // The scales rounding errors are relative to. Pressures (N/m): the field is the load's plus
  // vl times the vacuum's, and may be much smaller than either, so |load field| + |vl| |vacuum
  // field|, each |p0| + extent |(a, b)|. vl_min = -p_load / p_vac at the lip point that lifts
  // first: (|load field| + |vl_min| |vacuum field|) / p_vac there.
  double p_scale = 0.0;
  double vl_scale = 0.0;
};

double FieldScale(const PressureField& f, double extent) {
  return std::abs(f.p0) + extent * std::hypot(f.a, f.b);
}

Outcome Analyse(const Gripper& g, const Wrench& w, double vl) {
  Outcome o;
  o.field = g.Solve(w, vl);
  o.p_min = MinimumPressure(g, o.field);
  o.detachment = MinimumVacuum(g, w);
  o.friction = SolveFriction(g, o.field, w);
  for (int i = 0; i < static_cast<int>(g.cups().size()); ++i)
    o.line_loads.push_back(g.CupLineLoad(i, o.field));
  const double load_scale = FieldScale(g.LoadField(w), g.Extent());
  const double vacuum_scale = FieldScale(g.VacuumField(), g.Extent());
  o.p_scale = load_scale + std::abs(vl) * vacuum_scale;
  const Detachment& d = o.detachment;
  o.vl_scale = (load_scale + std::abs(d.vl_min) * vacuum_scale) /
               g.VacuumField().At(d.point, g.cups().at(d.cup).stiffness);
  return o;
}

// The twist of a FrictionSolution ((vx, vy, omega * extent) at O, unit) re-expressed about the
// lip centroid c and normalised: the part of it that does not depend on where O is.
Eigen::Vector3d TwistAbout(const Eigen::Vector3d& twist, double extent, const Eigen::Vector2d& c) {
  const double omega = twist.z() / extent;
  return Eigen::Vector3d(twist.x() - omega * c.y(), twist.y() + omega * c.x(), twist.z())
      .normalized();
}

// Condition number of the normal system (eqs. 17-19) of `g` as Gripper forms it, from the lip
// moments about O, with (a, b) in units of P / extent and the moment rows divided by the
// extent: the factor by which the solve can amplify the rounding of the lip coordinates.
double NormalConditioning(const Gripper& g) {
  const LipMoments& m = g.moments();
  const double ext = g.Extent();
  Eigen::Matrix3d mat;
  mat << m.m0, m.mx, m.my, m.my, m.mxy, m.myy, m.mx, m.mxx, m.mxy;
  const Eigen::Vector3d columns(1.0, ext, ext);
  mat = columns.cwiseInverse().asDiagonal() * mat * columns.asDiagonal();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(mat).singularValues();
  return sv(0) / sv(2);
}

// The rounding of the move, amplified by the normal solve by up to its condition number
// kappa: 1e-12 or 4 eps kappa if larger. Over 600 random grippers within a few extents of O
// the largest disagreement of the field, vl_min and f_min was 1.8 eps kappa; 1e-12 alone was
// exceeded by up to 5 times where kappa ~ 1e4.
double MotionTolerance(const Gripper& g, const Gripper& moved) {
  return std::max(1e-12, 4 * std::numeric_limits<double>::epsilon() *
                             std::max(NormalConditioning(g), NormalConditioning(moved)));
}

// Expects `moved` (the model of `g` and its load moved by x -> q x + t) to be `base` seen from
// the moved frame: vl_min, f_min, p_min and the line loads unchanged, the field and K mapped.
// To `tol` of the natural scales (Outcome): P = Outcome::p_scale for pressures (a, b in
// P / extent; p0 in P (1 + |t| / extent), the reduction point having moved by t), the lip
// extent for K, Outcome::vl_scale for vl_min. Both sides are computed in floating point from
// their own coordinates, which differ by the rounding of the move (MotionTolerance).
void ExpectMovedOutcome(const Gripper& g, const Outcome& base, const Outcome& moved,
                        const Eigen::Matrix2d& q, const Eigen::Vector2d& t, double tol,
                        const std::string& label) {
  SCOPED_TRACE(label);
  const double ext = g.Extent();
  const double p_scale = base.p_scale;
  const PressureField want = MovedField(base.field, q, t);
  EXPECT_NEAR(moved.field.p0, want.p0, tol * p_scale * (1.0 + t.norm() / ext));
  EXPECT_NEAR(moved.field.a, want.a, tol * p_scale / ext);
  EXPECT_NEAR(moved.field.b, want.b, tol * p_scale / ext);
  EXPECT_NEAR(moved.p_min.value, base.p_min.value, tol * p_scale);
  EXPECT_EQ(moved.p_min.cup, base.p_min.cup);
  EXPECT_NEAR(moved.detachment.vl_min, base.detachment.vl_min, tol * base.vl_scale);
  if (std::isfinite(base.detachment.vl_max))
    EXPECT_NEAR(moved.detachment.vl_max, base.detachment.vl_max,
                tol * std::max(1.0, std::abs(base.detachment.vl_max)));
  else
    EXPECT_EQ(moved.detachment.vl_max, kInf);
  ASSERT_EQ(moved.line_loads.size(), base.line_loads.size());
  for (size_t i = 0; i < base.line_loads.size(); ++i)
    EXPECT_NEAR(moved.line_loads[i], base.line_loads[i],
                tol * p_scale * g.cups()[i].stiffness * g.cups()[i].lip.Length())
        << "cup " << i;
  ASSERT_EQ(moved.friction.status, base.friction.status) << moved.friction.message;
  EXPECT_NEAR(moved.friction.f_min, base.friction.f_min, tol * base.friction.f_min);
  if (base.friction.status != FrictionStatus::kSolved) return;
  ASSERT_EQ(moved.friction.translation, base.friction.translation);
  // A reflection reverses the sense of rotation.
  EXPECT_EQ(moved.friction.sense, base.friction.sense * (q.determinant() > 0 ? 1 : -1));
  const Eigen::Vector2d c = g.LipCentroid();
  if (base.friction.has_k() && (base.friction.k - c).norm() < 3.0 * ext) {
    EXPECT_LT((moved.friction.k - (q * base.friction.k + t)).norm(), tol * ext)
        << "K " << base.friction.k.transpose() << " moved to " << moved.friction.k.transpose();
  } else {
    // K far from the lips is ill-conditioned, the twist about the centroid is not: its
    // velocity part turns with q, its turning part with det(q).
    const Eigen::Vector3d b = TwistAbout(base.friction.twist, ext, c);
    const Eigen::Vector2d v = q * b.head<2>();
    const Eigen::Vector3d want_twist(v.x(), v.y(), q.determinant() * b.z());
    EXPECT_LT((TwistAbout(moved.friction.twist, ext, q * c + t) - want_twist).norm(), tol)
        << "twist " << moved.friction.twist.transpose();
  }
}

// --- (a) One cup: the gripper model against the single-cup model and the square's closed forms.

TEST(GripperTest, OneCupAnywhereEqualsTheSingleCupModel) {
  // The paper's frame has O at the cup centre. The same cup placed at c, turned by theta, in a
  // gripper whose tool origin is elsewhere, under the same load (PlanarTransformed), must give
  // the same model to rounding (1e-12 of each quantity's scale): p0, a, b mapped, p_min,
  // vl_min and f_min unchanged, K mapped. Every shape, at the paper's tilts and random loads.
  const Eigen::Vector2d c(0.31, -0.17);
  const double theta = 0.7;
  const Eigen::Matrix2d q = Rotation(theta);
  const std::vector<Lip> at_origin = {
      Lip::Square(PaperExample::kSide, {0, 0}, 0), Lip::Circle(0.125, {0, 0}),
      Lip::Rectangle({0.25, 0.15}, {0, 0}, 0), Lip::RoundedRectangle({0.3, 0.2}, 0.05, {0, 0}, 0),
      Lip::Polygon({{0.1, 0}, {0.05, 0.12}, {-0.1, 0.08}, {-0.04, -0.02}, {-0.08, -0.1}}, {0, 0},
                   0)};
  const std::vector<Lip> placed = {Lip::Square(PaperExample::kSide, c, theta),
                                   Lip::Circle(0.125, c), Lip::Rectangle({0.25, 0.15}, c, theta),
                                   Lip::RoundedRectangle({0.3, 0.2}, 0.05, c, theta),
                                   at_origin[4].Transformed(q, c)};
  std::mt19937 rng(3);
  std::vector<Wrench> loads;
  for (double beta : {0.0, 30.0, 61.7, 90.0}) loads.push_back(PaperExample::Tilt(beta).wrench);
  for (int i = 0; i < 6; ++i) loads.push_back(testing::RandomWrench(rng, 100.0, 0.1));
  for (size_t s = 0; s < placed.size(); ++s) {
    const Gripper single({Cup{at_origin[s], 1.3, ""}}, PaperExample::kPatm);
    const Gripper gripper({Cup{placed[s], 1.3, ""}}, PaperExample::kPatm);
    for (size_t l = 0; l < loads.size(); ++l) {
      const Wrench& w = loads[l];
      // Above vl_min, so that the K solve has a pressed lip.
      const double vl = std::max(MinimumVacuum(single, w).vl_min, 0.0) + 0.2;
      ExpectMovedOutcome(single, Analyse(single, w, vl),
                         Analyse(gripper, w.PlanarTransformed(q, c), vl), q, c, 1e-12,
                         std::string(ToString(placed[s].shape())) + " load " + std::to_string(l));
    }
  }
}

TEST(GripperTest, OneSquareCupClosedForms) {
  // docs/model.md "Normal pressure" and "Detachment" for one square cup of side L centred at O: the
  // lips' wrench on the part is F_Z = -4 p0 L, T_X = -(2/3) b L^3, T_Y = (2/3) a L^3, which
  // under the load alone (vl = 0) balances it: p0 = Fz / (4 L), b = 3 Tx / (2 L^3),
  // a = -3 Ty / (2 L^3). The vacuum adds vl p_atm L^2 / (4 L) to p0 (eq. 17), and
  // vl_min = (3 (|Tx| + |Ty|) / L^3 - Fz / L^2) / p_atm (eq. 26). The same square placed at c,
  // turned by theta, gives the mapped field and the same vl_min. 1e-12 relative: each side is
  // a few roundings.
  const double side = PaperExample::kSide, p_atm = PaperExample::kPatm, vl = 0.64;
  const Eigen::Vector2d c(-0.12, 0.4);
  const Eigen::Matrix2d q = Rotation(-2.1);
  const Gripper single = PaperExample::MakeGripper();
  const Gripper gripper({Cup{Lip::Square(side, c, -2.1), 1.0, ""}}, p_atm);
  std::mt19937 rng(33);
  std::vector<Wrench> loads;
  for (double beta : {0.0, 45.0, 61.7, 90.0}) loads.push_back(PaperExample::Tilt(beta).wrench);
  for (int i = 0; i < 6; ++i) loads.push_back(testing::RandomWrench(rng, 300.0, 0.2));
  for (const Wrench& w : loads) {
    const double fz = w.force.z(), tx = w.torque.x(), ty = w.torque.y();
    const PressureField load_field{fz / (4 * side), -3 * ty / (2 * std::pow(side, 3)),
                                   3 * tx / (2 * std::pow(side, 3))};
    const PressureField want = load_field + PressureField{p_atm * side / 4, 0.0, 0.0} * vl;
    const double p_scale = std::abs(want.p0) + side * std::hypot(want.a, want.b);
    const double vl_min =
        (3 * (std::abs(tx) + std::abs(ty)) / std::pow(side, 3) - fz / (side * side)) / p_atm;
    for (const bool moved : {false, true}) {
      SCOPED_TRACE(moved ? "placed at c" : "at O");
      const Gripper& g = moved ? gripper : single;
      const Wrench wg = moved ? w.PlanarTransformed(q, c) : w;
      const PressureField f = g.Solve(wg, vl);
      const PressureField expect = moved ? MovedField(want, q, c) : want;
      EXPECT_NEAR(f.p0, expect.p0, 1e-12 * p_scale * (1 + c.norm() / side));
      EXPECT_NEAR(f.a, expect.a, 1e-12 * p_scale / side);
      EXPECT_NEAR(f.b, expect.b, 1e-12 * p_scale / side);
      EXPECT_NEAR(MinimumVacuum(g, wg).vl_min, vl_min, 1e-12 * std::max(1.0, std::abs(vl_min)));
    }
  }
}

// --- Random grippers.

// A random gripper and a load it holds.
struct RandomCase {
  Gripper gripper;
  Wrench load;
  double vl;  // an operating level in [max(vl_min, 0), vl_max]: every lip pressed
  std::string what;
};

// n cups of mixed shapes (testing::RandomLip) of about 1 to 5 cm, relative stiffness in
// [0.5, 2], on a jittered grid of three columns with a pitch of 2.5 sizes (no two lips
// overlap), the grid's corner within 0.2 m of O. With `own_circuits` every cup has a vacuum
// ratio of 0 (no vacuum), 1 or in [0.3, 1.5]. The load (testing::RandomWrench about the lips'
// centroid, reduced to O) and the level are drawn again until some level keeps every lip
// pressed.
RandomCase DrawCase(std::mt19937& rng, int n, bool own_circuits) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p_atm = 101325.0;
  for (;;) {
    const double size = 0.02 + 0.03 * u(rng);
    const Eigen::Vector2d corner(0.4 * u(rng) - 0.2, 0.4 * u(rng) - 0.2);
    std::vector<Cup> cups;
    std::ostringstream what;
    what.precision(17);
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d centre = corner + 2.5 * size * Eigen::Vector2d(i % 3, i / 3) +
                                     0.2 * size * Eigen::Vector2d(u(rng), u(rng));
      Cup cup{testing::RandomLip(rng, 0.5 * size, centre), 0.5 + 1.5 * u(rng), ""};
      if (own_circuits) {
        const double pick = u(rng);
        cup.vacuum_ratio = pick < 0.2 ? 0.0 : pick < 0.5 ? 1.0 : 0.3 + 1.2 * u(rng);
      }
      area += cup.lip.Area();
      what << "[" << ToString(cup.lip.shape()) << " at (" << centre.transpose() << ") k "
           << cup.stiffness << " ratio " << cup.vacuum_ratio << "] ";
      cups.push_back(std::move(cup));
    }
    Gripper g(std::move(cups), p_atm);
    const Eigen::Vector2d cen = g.LipCentroid();
    Wrench w = testing::RandomWrench(rng, 0.3 * p_atm * area, g.Extent());
    w.torque += Eigen::Vector3d(cen.x(), cen.y(), 0.0).cross(w.force);
    const Detachment d = MinimumVacuum(g, w);
    const double lo = std::max(d.vl_min, 0.0), hi = std::min(d.vl_max, lo + 1.0);
    if (!(std::isfinite(lo) && lo < hi)) continue;
    const double vl = lo + (hi - lo) * std::pow(10.0, -3.0 + 3.0 * u(rng));
    what << "wrench [";
    for (double x : w.ToArray()) what << x << " ";
    what << "] vl " << vl;
    return {std::move(g), w, vl, what.str()};
  }
}

// --- (b) Random grippers against independent methods.

// The K solve (SolveFriction) against the SOCP on sampled lips (SolveFrictionConvex), to the
// tolerances of friction_convex_test, where both methods are shown to be far more accurate
// (~1e-8 in f, ~3e-5 extents in K in the worst case of K on a lip): f to 1e-4 relative; K to
// 1e-3 extents when it lies within 3 extents of the lips' centroid, otherwise the twist about
// the centroid to 1e-3 (K far away is ill-conditioned, the twist is not).
void ExpectConvexAgreement(const RandomCase& rc, double* worst_f) {
  const Gripper& g = rc.gripper;
  const PressureField field = g.Solve(rc.load, rc.vl);
  const FrictionSolution k = SolveFriction(g, field, rc.load);
  ASSERT_EQ(k.status, FrictionStatus::kSolved) << k.message;
  const ConvexFrictionResult c = SolveFrictionConvex(g, field, rc.load);
  ASSERT_EQ(c.status, ConvexFrictionStatus::kSolved) << c.message;
  const double df = std::abs(c.f_min - k.f_min) / k.f_min;
  *worst_f = std::max(*worst_f, df);
  EXPECT_LT(df, 1e-4) << "f: convex " << c.f_min << ", K solve " << k.f_min;
  const double ext = g.Extent();
  const Eigen::Vector2d cen = g.LipCentroid();
  if (k.has_k() && (k.k - cen).norm() < 3.0 * ext) {
    const Eigen::Vector2d k_convex = ext * Eigen::Vector2d(-c.twist.y(), c.twist.x()) / c.twist.z();
    EXPECT_LT((k_convex - k.k).norm(), 1e-3 * ext)
        << "K: convex " << k_convex.transpose() << ", K solve " << k.k.transpose();
  } else {
    EXPECT_LT((TwistAbout(c.twist, ext, cen) - TwistAbout(k.twist, ext, cen)).norm(), 1e-3)
        << "twist: convex " << c.twist.transpose() << ", K solve " << k.twist.transpose();
  }
}

// Every lip sampled at kSamples + 1 evenly spaced points per piece, ends included: every vertex,
// where the minimum of an affine pressure over a straight piece lies, is a sample.
constexpr int kSamples = 20000;
struct Sample {
  Eigen::Vector2d point;
  double k;
};
std::vector<Sample> SampleLips(const Gripper& g) {
  std::vector<Sample> out;
  for (const Cup& cup : g.cups())
    for (const LipPiece& piece : cup.lip.pieces())
      for (int i = 0; i <= kSamples; ++i)
        out.push_back({piece.PointAt(double(i) / kSamples), cup.stiffness});
  return out;
}

// How far above the true minimum of p over the lips the sampled minimum can be: on an arc of
// radius r, p = c + R cos(theta - phi) with R = k r |(a, b)|, and the nearest sample lies
// within half the angular step delta of the minimum, where p exceeds it by at most
// R (1 - cos(delta / 2)) <= R delta^2 / 8. Straight pieces add nothing (their vertices are
// samples).
double SamplingBound(const Gripper& g, const PressureField& f) {
  double bound = 0.0;
  for (const Cup& cup : g.cups())
    for (const LipPiece& piece : cup.lip.pieces())
      if (piece.kind == LipPiece::Kind::kArc) {
        const double delta = std::abs(piece.sweep) / kSamples;
        bound = std::max(bound,
                         cup.stiffness * piece.radius * std::hypot(f.a, f.b) * delta * delta / 8);
      }
  return bound;
}

double SampledMinimum(const std::vector<Sample>& samples, const PressureField& f) {
  double m = kInf;
  for (const Sample& s : samples) m = std::min(m, f.At(s.point, s.k));
  return m;
}

// The direct check of vl_min (and vl_max) on the samples: p = p_load + vl p_vac at each, so the
// sampled vl_min is the largest -p_load / p_vac where p_vac > 0. It is <= vl_min and within
// the sampling bound of it; at vl_min the sampled pressure is >= 0 (to rounding, 1e-12 of the
// pressure scale) and within the sampling bound of 0; 1e-6 below vl_min some sample is
// negative. Likewise above vl_max when the vacuum alone lifts some lip point.
void ExpectSampledDetachment(const RandomCase& rc) {
  const Gripper& g = rc.gripper;
  const Detachment d = MinimumVacuum(g, rc.load);
  ASSERT_TRUE(d.possible());
  const std::vector<Sample> samples = SampleLips(g);
  const PressureField fl = g.LoadField(rc.load), fv = g.VacuumField();
  double sampled_vl_min = -kInf, sampled_vl_max = kInf;
  for (const Sample& s : samples) {
    const double pl = fl.At(s.point, s.k), pv = fv.At(s.point, s.k);
    if (pv > 0) sampled_vl_min = std::max(sampled_vl_min, -pl / pv);
    if (pv < 0) sampled_vl_max = std::min(sampled_vl_max, -pl / pv);
  }
  const double eps = 1e-6 * std::max(1.0, std::abs(d.vl_min));
  EXPECT_LE(sampled_vl_min, d.vl_min + 1e-12 * std::max(1.0, std::abs(d.vl_min)));
  EXPECT_GE(sampled_vl_min, d.vl_min - eps);
  const PressureField at = g.Solve(rc.load, d.vl_min);
  const double p_scale =
      std::abs(at.p0) + (g.Extent() + g.LipCentroid().norm()) * std::hypot(at.a, at.b);
  const double at_min = SampledMinimum(samples, at);
  EXPECT_GE(at_min, -1e-12 * p_scale);
  EXPECT_LE(at_min, SamplingBound(g, at) + 1e-12 * p_scale);
  EXPECT_LT(SampledMinimum(samples, g.Solve(rc.load, d.vl_min - eps)), 0.0);
  if (std::isfinite(d.vl_max)) {
    const double eps_max = 1e-6 * std::max(1.0, std::abs(d.vl_max));
    EXPECT_GE(sampled_vl_max, d.vl_max - 1e-12 * std::max(1.0, std::abs(d.vl_max)));
    EXPECT_LE(sampled_vl_max, d.vl_max + eps_max);
    EXPECT_LT(SampledMinimum(samples, g.Solve(rc.load, d.vl_max + eps_max)), 0.0);
  } else {
    EXPECT_EQ(sampled_vl_max, kInf);  // p_vac >= 0 on every sample
  }
}

TEST(GripperTest, RandomGrippersAgainstConvexCheckAndSampledPressure) {
  // 2 to 8 cups of mixed shapes and stiffness, a third of them with cups on their own circuits
  // (vacuum ratio 0, 1 or in [0.3, 1.5]): f_min and K from the K solve against the SOCP, vl_min
  // against the sampled lips.
  std::mt19937 rng(2007);
  double worst_f = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 30; ++i) {
    const RandomCase rc = DrawCase(rng, 2 + i % 7, i % 3 == 2);
    SCOPED_TRACE("gripper " + std::to_string(i) + ": " + rc.what);
    ExpectConvexAgreement(rc, &worst_f);
    ExpectSampledDetachment(rc);
  }
  std::printf("[random grippers] worst |df|/f %.2e, %.1f s\n", worst_f,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

// --- (c) Rigid motions of the plane.

TEST(GripperTest, RigidMotionChangesOnlyTheFrame) {
  // Moving every cup and the load by x -> q x + t (rotations, and every fourth a reflection)
  // is a change of frame: vl_min, f_min, p_min and each cup's line load stay, the field and K
  // move with it (ExpectMovedOutcome, to MotionTolerance of each scale). The normal system
  // is formed with the lip moments about O, whose condition number grows like
  // (|c| / extent)^2 with c the lips' centroid: the drawn gripper is first moved to within 3
  // extents of O, and t is at most 3 extents (a cup of 2 cm 0.7 m from O loses 3e-12 in f and
  // 5e-12 in vl_min, measured).
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 24; ++i) {
    const RandomCase drawn = DrawCase(rng, 1 + i % 6, i % 2 == 1);
    const double ext = drawn.gripper.Extent();
    const Eigen::Vector2d near = 3 * ext * Eigen::Vector2d(u(rng), u(rng)) / std::sqrt(2.0);
    const Eigen::Vector2d to_near = near - drawn.gripper.LipCentroid();
    const Eigen::Matrix2d id = Eigen::Matrix2d::Identity();
    const Gripper g = Moved(drawn.gripper, id, to_near);
    const Wrench w = drawn.load.PlanarTransformed(id, to_near);
    Eigen::Matrix2d q = Rotation(2 * kPi * u(rng));
    if (i % 4 == 3) q.col(0) *= -1.0;
    const Eigen::Vector2d t =
        3 * ext * Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5) * std::sqrt(2.0);
    const Gripper moved = Moved(g, q, t);
    ExpectMovedOutcome(
        g, Analyse(g, w, drawn.vl), Analyse(moved, w.PlanarTransformed(q, t), drawn.vl), q, t,
        MotionTolerance(g, moved), "gripper " + std::to_string(i) + ": " + drawn.what);
  }
}

// --- (d) A symmetric lift.

TEST(GripperTest, SymmetricCupsShareAVerticalLiftEqually) {
  // Two identical cups placed symmetrically about the part's centre of mass G (one the image
  // of the other by a half turn about G, or by a mirror through G), the part hanging under the
  // gripper (weight along -Z, G under the cups' midpoint): by symmetry each lip carries half
  // the normal load, and together Fz + sum F_V,i (eq. 17; Fz = -Mg < 0 takes from the vacuum's
  // pull). With the half turn the field is uniform, p0 = (Fz + sum F_V) / (sum k L_i)
  // (a linear field invariant under a point reflection is constant). 1e-12 relative.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p_atm = 101325.0, vl = 0.6;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d com(0.3 * u(rng) - 0.15, 0.3 * u(rng) - 0.15, -0.1 - 0.3 * u(rng));
    const Eigen::Vector2d gxy = com.head<2>();
    const Eigen::Vector2d offset = 0.08 * Eigen::Vector2d(std::cos(7.0 * i), std::sin(7.0 * i));
    const Lip a = testing::RandomLip(rng, 0.03, gxy + offset);
    const bool half_turn = i % 2 == 0;
    // Half turn about G: x -> 2 G - x. Mirror across the line through G normal to `offset`.
    const Eigen::Vector2d n = offset.normalized();
    const Eigen::Matrix2d q =
        half_turn ? Eigen::Matrix2d(-Eigen::Matrix2d::Identity())
                  : Eigen::Matrix2d(Eigen::Matrix2d::Identity() - 2 * n * n.transpose());
    const Eigen::Vector2d t = gxy - q * gxy;
    const double k = 0.5 + u(rng);
    const Gripper g({Cup{a, k, ""}, Cup{a.Transformed(q, t), k, ""}}, p_atm);
    const double mass = 0.5 + 2 * u(rng);
    const Wrench w = GravityWrench(mass, com, Eigen::Matrix3d::Identity(), {0, 0, -9.81});
    const PressureField f = g.Solve(w, vl);
    const double l0 = g.CupLineLoad(0, f), l1 = g.CupLineLoad(1, f);
    const double total = w.force.z() + 2 * vl * p_atm * a.Area();
    SCOPED_TRACE(std::string(ToString(a.shape())) + (half_turn ? " half turn" : " mirror"));
    EXPECT_NEAR(l0, l1, 1e-12 * std::abs(l0));
    EXPECT_NEAR(l0 + l1, total, 1e-12 * std::abs(total));
    if (half_turn) {
      const double p0 = total / (2 * k * a.Length());
      EXPECT_NEAR(f.At(gxy), p0, 1e-12 * std::abs(p0));
      EXPECT_NEAR(std::hypot(f.a, f.b) * g.Extent(), 0.0, 1e-12 * std::abs(p0));
    }
  }
}

// --- (e) Per-cup vacuum.

TEST(GripperTest, VacuumForceOfACupOnItsOwnCircuit) {
  // F_V,i = r_i vl p_atm A_i with the closed-form areas of a circle, a square, a rectangle and a
  // rounded rectangle (sx sy - (4 - pi) rc^2); 1e-14 relative (a few roundings).
  const double p_atm = 97500.0, vl = 0.55;
  std::vector<Cup> cups = {
      Cup{Lip::Circle(0.02, {0, 0}), 1.0, ""}, Cup{Lip::Square(0.05, {0.1, 0}, 0.3), 2.0, ""},
      Cup{Lip::Rectangle({0.06, 0.03}, {0, 0.1}, 1.1), 1.0, ""},
      Cup{Lip::RoundedRectangle({0.08, 0.04}, 0.01, {0.1, 0.1}, -0.4), 1.0, ""}};
  const double areas[] = {kPi * 0.02 * 0.02, 0.05 * 0.05, 0.06 * 0.03,
                          0.08 * 0.04 - (4 - kPi) * 0.01 * 0.01};
  const double ratios[] = {0.0, 0.35, 1.0, 1.4};
  for (size_t i = 0; i < cups.size(); ++i) cups[i].vacuum_ratio = ratios[i];
  const Gripper g(cups, p_atm);
  double total = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double want = ratios[i] * vl * p_atm * areas[i];
    EXPECT_NEAR(g.VacuumForce(i, vl), want, 1e-14 * vl * p_atm * areas[i]) << "cup " << i;
    total += want;
  }
  EXPECT_NEAR(g.TotalVacuumForce(vl), total, 1e-14 * total);
  EXPECT_EQ(g.VacuumForce(0, vl), 0.0);
}

TEST(GripperTest, CupsOnOwnCircuitsBalanceTheLoad) {
  // Two checks of the normal field of random grippers whose cups are on their own circuits
  // (one of them with no vacuum at all), at a random level:
  // - superposition: a cup at r_i vl is a cup at vl plus the external force -(1 - r_i) vl
  //   p_atm A_i (in -Z) at its area centroid, so the gripper with every ratio 1 under that
  //   changed load must give the same field (1e-12 of the pressure scale) and f_min (1e-12);
  // - eqs. 17-19 by quadrature: sum of the load, the vacuum forces r_i vl p_atm A_i at the area
  //   centroids and the lip pressures integrated by SampleLip (8 panels of 8 Gauss points a
  //   piece: exact on segments, spectrally accurate on arcs) vanishes to 1e-11 of the force
  //   scale.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const RandomCase rc = DrawCase(rng, 2 + i % 5, true);
    std::vector<Cup> cups = rc.gripper.cups();
    cups[i % cups.size()].vacuum_ratio = 0.0;
    const Gripper g(cups, rc.gripper.p_atm());
    const double vl = 0.2 + 0.6 * u(rng);
    const double p_atm = g.p_atm();
    Wrench shared_load = rc.load;
    for (Cup& c : cups) {
      const double missing = (1.0 - c.vacuum_ratio) * vl * p_atm * c.lip.Area();
      const Eigen::Vector2d at = c.lip.AreaCentroid();
      shared_load.force.z() -= missing;
      shared_load.torque +=
          Eigen::Vector3d(at.x(), at.y(), 0.0).cross(Eigen::Vector3d(0, 0, -missing));
      c.vacuum_ratio = 1.0;
    }
    const Gripper shared(cups, p_atm);
    SCOPED_TRACE("gripper " + std::to_string(i) + ": " + rc.what);
    const PressureField f = g.Solve(rc.load, vl), fs = shared.Solve(shared_load, vl);
    const double p_scale =
        std::abs(f.p0) + (g.Extent() + g.LipCentroid().norm()) * std::hypot(f.a, f.b);
    EXPECT_NEAR(fs.p0, f.p0, 1e-12 * p_scale);
    EXPECT_NEAR(fs.a * g.Extent(), f.a * g.Extent(), 1e-12 * p_scale);
    EXPECT_NEAR(fs.b * g.Extent(), f.b * g.Extent(), 1e-12 * p_scale);
    if (MinimumPressure(g, f).value > 0.0) {
      const FrictionSolution s = SolveFriction(g, f, rc.load),
                             ss = SolveFriction(shared, fs, shared_load);
      ASSERT_EQ(s.status, ss.status);
      EXPECT_NEAR(ss.f_min, s.f_min, 1e-12 * s.f_min);
    }
    Eigen::Vector3d residual(rc.load.force.z(), rc.load.torque.x(), rc.load.torque.y());
    double force_scale = rc.load.force.norm() + rc.load.torque.norm() / g.Extent();
    for (const Cup& c : g.cups()) {
      const double fv = c.vacuum_ratio * vl * p_atm * c.lip.Area();
      const Eigen::Vector2d at = c.lip.AreaCentroid();
      residual += Eigen::Vector3d(fv, fv * at.y(), -fv * at.x());
      force_scale += vl * p_atm * c.lip.Area();
      for (const LipSample& s : SampleLip(c.lip, 8, 8)) {
        const double dp = f.At(s.point, c.stiffness) * s.weight;
        residual -= Eigen::Vector3d(dp, dp * s.point.y(), -dp * s.point.x());
      }
    }
    const double arm = g.Extent() + g.LipCentroid().norm();
    EXPECT_LT(std::abs(residual(0)), 1e-11 * force_scale);
    EXPECT_LT(residual.tail<2>().norm(), 1e-11 * force_scale * arm);
  }
}

// --- (f) The vacuum against slip.

// One square (and one circular) cup centred at O under a tangential force through its centre
// and a pull Fz: the pressure is uniform, the part slides along the force and
// f_min = |Ft| / (Fz + vl p_atm A) (eq. 8, total line load by eq. 17), so
// f_min(vl) = f_allow at vl = (|Ft| / f_allow - Fz) / (p_atm A); at vl_min = -Fz / (p_atm A)
// the pressure is 0 on the whole lip.
struct PullThroughCentre {
  Lip lip;
  Wrench load = Wrench::FromArray({30.0, -45.0, -20.0, 0.0, 0.0, 0.0});
  double p_atm = 97500.0;
  [[nodiscard]] double Ft() const { return std::hypot(load.force.x(), load.force.y()); }
  [[nodiscard]] double VlMin() const { return -load.force.z() / (p_atm * lip.Area()); }
  [[nodiscard]] double VlAgainstSlip(double f_allow) const {
    return (Ft() / f_allow - load.force.z()) / (p_atm * lip.Area());
  }
};
const PullThroughCentre kPulls[] = {{Lip::Square(0.1, {0, 0}, 0.0)}, {Lip::Circle(0.04, {0, 0})}};

TEST(GripperTest, VacuumAgainstSlipClosedFormOfEq8) {
  // PullThroughCentre: 1 / f_min is affine in vl, Newton is exact in one step and the level is
  // found to rounding (1e-12). From vl_low just above vl_min (at vl_min itself see
  // VacuumNeededUnderAPullThroughTheCentre).
  for (const PullThroughCentre& pull : kPulls) {
    SCOPED_TRACE(std::string(ToString(pull.lip.shape())));
    const Gripper g({Cup{pull.lip, 1.0, ""}}, pull.p_atm);
    const Wrench& w = pull.load;
    const double vl_min = MinimumVacuum(g, w).vl_min;
    EXPECT_NEAR(vl_min, pull.VlMin(), 1e-14);  // p0 = 0 at vl_min, a = b = 0
    const double vl_low = vl_min + 0.01;
    for (double f_allow : {0.3, 0.5, 0.8}) {
      const double want = pull.VlAgainstSlip(f_allow);
      const SlipVacuum s = VacuumAgainstSlip(g, w, f_allow, vl_low, 1000.0);
      ASSERT_EQ(s.status, SlipVacuumStatus::kSolved) << s.message;
      EXPECT_NEAR(s.vl, want, 1e-12 * want) << "f_allow " << f_allow;
      EXPECT_NEAR(SolveFriction(g, g.Solve(w, s.vl), w).f_min, f_allow, 1e-12 * f_allow);
    }
    // Not binding: f_min(vl_low) = |Ft| / (Fz + vl_low p_atm A) <= f_allow already.
    const double f_low = pull.Ft() / (w.force.z() + vl_low * pull.p_atm * pull.lip.Area());
    const SlipVacuum nb = VacuumAgainstSlip(g, w, 1.01 * f_low, vl_low, 1000.0);
    EXPECT_EQ(nb.status, SlipVacuumStatus::kNotBinding);
    EXPECT_EQ(nb.vl, vl_low);
    // Unreachable: the level eq. 8 needs lies above vl_high; and with no friction at all.
    const SlipVacuum un = VacuumAgainstSlip(g, w, 0.5, vl_low, 0.9 * pull.VlAgainstSlip(0.5));
    EXPECT_EQ(un.status, SlipVacuumStatus::kUnreachable) << un.message;
    EXPECT_EQ(un.vl, kInf);
    EXPECT_EQ(VacuumAgainstSlip(g, w, 0.0, vl_low, 1000.0).status, SlipVacuumStatus::kUnreachable);
    // No tangential load: nothing to hold against slip.
    Wrench lift;
    lift.force.z() = w.force.z();
    const SlipVacuum none = VacuumAgainstSlip(g, lift, 0.1, vl_low, 1000.0);
    EXPECT_EQ(none.status, SlipVacuumStatus::kNotBinding);
    EXPECT_EQ(none.vl, vl_low);
  }
}

TEST(GripperTest, VacuumNeededUnderAPullThroughTheCentre) {
  // EvaluateCase searches the vacuum against slip from vl_low = max(vl_min, 0), the level at
  // which, under PullThroughCentre, the pressure is 0 on the whole lip (f_min = +infinity:
  // 1 / f_min = 0). The level it needs is still eq. 8's, and the case is held at vl = 0.64
  // (f_min = 0.09 and 0.18 < mu = 0.5): the evaluation must succeed, with the closed form to
  // 1e-12. A thin sheet held at its centre, pulled sideways in its plane, is such a case.
  for (const PullThroughCentre& pull : kPulls) {
    SCOPED_TRACE(std::string(ToString(pull.lip.shape())));
    const Gripper g({Cup{pull.lip, 1.0, ""}}, pull.p_atm);
    HoldCriteria hold;
    hold.vacuum_level = 0.64;
    hold.friction = 0.5;
    LoadCase load;
    load.name = "pull";
    load.wrench = pull.load;
    const CaseResult r = EvaluateCase(g, load, hold);
    EXPECT_TRUE(r.solved()) << r.failure();
    EXPECT_TRUE(r.holds());
    const double f_eq8 = pull.Ft() / (pull.load.force.z() + 0.64 * pull.p_atm * pull.lip.Area());
    EXPECT_NEAR(r.friction.f_min, f_eq8, 1e-12 * f_eq8);
    ASSERT_TRUE(r.needed.slip.has_value());
    EXPECT_EQ(r.needed.slip->status, SlipVacuumStatus::kSolved) << r.needed.slip->message;
    EXPECT_NEAR(r.needed.slip->vl, pull.VlAgainstSlip(0.5), 1e-12 * pull.VlAgainstSlip(0.5));
    EXPECT_EQ(r.needed.governs, "slip");
  }
}

TEST(GripperTest, VacuumAgainstSlipIsTheSmallestLevelThatHolds) {
  // Random grippers (some cups on their own circuits): with f_allow = f_min at a random level
  // vl_a above vl_low = max(vl_min, 0), the returned vl has f_min(vl) = f_allow to 1e-8 (the
  // stopping test is 1e-10 on 1 / f), lies at or below vl_a, and is the smallest such level:
  // f_min(vl (1 - 1e-6)) > f_allow. (The set where f_min <= f_allow is an interval, 1 / f_min
  // being concave in vl: vl_a is in it.)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int solved = 0;
  for (int i = 0; i < 30; ++i) {
    const RandomCase rc = DrawCase(rng, 1 + i % 6, i % 3 == 0);
    const Gripper& g = rc.gripper;
    SCOPED_TRACE("gripper " + std::to_string(i) + ": " + rc.what);
    const Detachment d = MinimumVacuum(g, rc.load);
    const double vl_low = std::max(d.vl_min, 0.0), vl_high = std::min(d.vl_max, 1000.0);
    const double vl_a =
        vl_low + (std::min(vl_high, vl_low + 2.0) - vl_low) * (0.05 + 0.95 * u(rng));
    auto f_at = [&](double vl) {
      const FrictionSolution s = SolveFriction(g, g.Solve(rc.load, vl), rc.load);
      EXPECT_EQ(s.status, FrictionStatus::kSolved) << "vl " << vl << ": " << s.message;
      return s.f_min;
    };
    const double f_allow = f_at(vl_a);
    const SlipVacuum s = VacuumAgainstSlip(g, rc.load, f_allow, vl_low, vl_high);
    if (s.status == SlipVacuumStatus::kNotBinding) {
      // Only when f_min has risen from vl_low to vl_a.
      EXPECT_LE(f_at(vl_low), f_allow);
      EXPECT_EQ(s.vl, vl_low);
      continue;
    }
    ASSERT_EQ(s.status, SlipVacuumStatus::kSolved) << s.message;
    EXPECT_NEAR(f_at(s.vl), f_allow, 1e-8 * f_allow) << "vl " << s.vl << " vl_a " << vl_a;
    EXPECT_LE(s.vl, vl_a * (1 + 1e-8));
    const double below = s.vl * (1 - 1e-6);
    if (below >= vl_low) {
      EXPECT_GT(f_at(below), f_allow) << "vl " << s.vl;
    }
    ++solved;
  }
  EXPECT_GE(solved, 25);
}

// --- (g) Threads.

bool SameBits(double x, double y) {
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

TEST(GripperTest, EvaluateCasesDoesNotDependOnTheThreads) {
  // Each case is computed by the same code on its own: results for 1, 2 and 3 threads must be
  // bitwise equal (f_min, K, vl_min, field, vacuum needed), on 50 load cases of a four-cup
  // gripper: a tilt sweep of a scaled version of the paper's part.
  const Gripper g(
      {Cup{Lip::Circle(0.025, {-0.05, -0.05}), 1.0, ""},
       Cup{Lip::Square(0.05, {0.05, -0.05}, 0.2), 1.2, ""},
       Cup{Lip::RoundedRectangle({0.07, 0.04}, 0.02, {0.05, 0.05}, 0.5), 0.8, ""},
       Cup{Lip::Polygon({{0.03, 0}, {0, 0.03}, {-0.03, 0}, {0, -0.02}}, {-0.05, 0.05}, 0), 1.0,
           ""}},
      101325.0);
  PartProperties part;
  part.mass = 4.0;
  part.com = Eigen::Vector3d(0.03, -0.01, -0.1);
  PoseSpec pose;
  pose.axis = Eigen::Vector3d(1.0, 0.4, 0.0).normalized();
  const std::vector<LoadCase> loads = ExpandSweep("tilt", part, pose, 0.0, 98.0, 2.0, 9.81);
  ASSERT_EQ(loads.size(), 50u);
  HoldCriteria hold;
  hold.vacuum_level = 0.6;
  hold.friction = 0.5;
  EvaluateOptions options;
  options.threads = 1;
  const std::vector<CaseResult> one = EvaluateCases(g, loads, hold, options);
  int slip_solved = 0;
  for (const CaseResult& r : one) {
    ASSERT_TRUE(r.solved()) << r.name << ": " << r.failure();
    slip_solved += r.needed.slip && r.needed.slip->status == SlipVacuumStatus::kSolved;
  }
  EXPECT_GT(slip_solved, 0);  // the vacuum against slip is exercised too
  for (int threads : {2, 3}) {
    options.threads = threads;
    const std::vector<CaseResult> many = EvaluateCases(g, loads, hold, options);
    ASSERT_EQ(many.size(), one.size());
    for (size_t i = 0; i < one.size(); ++i) {
      SCOPED_TRACE(one[i].name + ", " + std::to_string(threads) + " threads");
      EXPECT_EQ(many[i].name, one[i].name);
      EXPECT_TRUE(SameBits(many[i].friction.f_min, one[i].friction.f_min));
      EXPECT_TRUE(SameBits(many[i].friction.k.x(), one[i].friction.k.x()));
      EXPECT_TRUE(SameBits(many[i].friction.k.y(), one[i].friction.k.y()));
      EXPECT_TRUE(SameBits(many[i].detachment.vl_min, one[i].detachment.vl_min));
      EXPECT_TRUE(SameBits(many[i].field.p0, one[i].field.p0));
      EXPECT_TRUE(SameBits(many[i].field.a, one[i].field.a));
      EXPECT_TRUE(SameBits(many[i].field.b, one[i].field.b));
      EXPECT_TRUE(SameBits(many[i].needed.required, one[i].needed.required));
      EXPECT_EQ(many[i].friction.status, one[i].friction.status);
    }
  }
}

}  // namespace
}  // namespace holdfast
