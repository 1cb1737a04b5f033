// The K solve: the paper's closed forms (eqs. 8, 9), the paper's example, both senses of
// rotation, translation, zero load, equilibrium residuals, and invariance under plane motions.
#include "holdfast/model/friction_solve.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <random>

#include "canonical_problems.h"
#include "holdfast/model/detachment.h"

namespace holdfast {
namespace {

using testing::PaperExample;

TEST(FrictionSolveTest, Eq9PureTorsionOnSquare) {
  // Eq. 9: uniform pressure on a centred square under pure torsion: K at the centre and
  // Tz = c L f F_V with c = int_{-1/2}^{1/2} sqrt(l^2 + 1/4) dl = sqrt(2)/4 + asinh(1)/4.
  const double c = std::sqrt(2.0) / 4 + std::asinh(1.0) / 4;
  EXPECT_NEAR(c, 0.5739, 1e-4);
  const double L = 0.2;
  const Gripper g({Cup{Lip::Square(L, {0, 0}, 0), 1.0, ""}}, 97500.0);
  for (double tz : {25.0, -40.0}) {
    Wrench w;
    w.torque.z() = tz;
    const PressureField f = g.Solve(w, 0.5);
    const double fv = 0.5 * 97500.0 * L * L;  // total normal load = F_V (Fz = 0)
    const FrictionSolution s = SolveFriction(g, f, w);
    ASSERT_EQ(s.status, FrictionStatus::kSolved) << s.message;
    EXPECT_NEAR(std::abs(tz) / (L * s.f_min * fv), c, 1e-10);
    EXPECT_LT(s.k.norm(), 1e-10);
    EXPECT_EQ(s.sense, tz > 0 ? 1 : -1);  // the part turns with the applied torque
  }
}

TEST(FrictionSolveTest, Eq8TangentialForceThroughCentre) {
  // Eq. 8: a tangential force through the centre of a symmetric cup with uniform pressure:
  // pure translation along the force, f = |F_t| / int p dl.
  const std::vector<Lip> lips = {Lip::Square(0.1, {0, 0}, 0.4), Lip::Circle(0.05, {0, 0}),
                                 Lip::RoundedRectangle({0.12, 0.05}, 0.02, {0, 0}, 0.0)};
  for (const auto& lip : lips) {
    const Gripper g({Cup{lip, 1.0, ""}}, 1e5);
    Wrench w;
    w.force = Eigen::Vector3d(30.0, -45.0, 0.0);
    const PressureField f = g.Solve(w, 0.6);
    const double n = 0.6 * 1e5 * lip.Area();
    const FrictionSolution s = SolveFriction(g, f, w);
    ASSERT_EQ(s.status, FrictionStatus::kSolved) << s.message;
    EXPECT_NEAR(s.f_min, std::hypot(30.0, 45.0) / n, 1e-10 * s.f_min);
    EXPECT_TRUE(s.translation);
    EXPECT_FALSE(s.has_k());
    // Sliding along the force.
    EXPECT_NEAR(s.twist.head<2>().normalized().dot(Eigen::Vector2d(30, -45).normalized()), 1.0,
                1e-10);
  }
}

TEST(FrictionSolveTest, NoTangentialLoad) {
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(0).wrench;  // Fx = Fy = Tz = 0
  const FrictionSolution s = SolveFriction(g, g.Solve(w, 0.64), w);
  EXPECT_EQ(s.status, FrictionStatus::kNoTangentialLoad);
  EXPECT_EQ(s.f_min, 0.0);
  EXPECT_FALSE(s.has_k());
}

TEST(FrictionSolveTest, DetachedLipIsReported) {
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(60).wrench;
  const FrictionSolution s = SolveFriction(g, g.Solve(w, 0.3), w);  // vl_min(60) = 61.6 %
  EXPECT_EQ(s.status, FrictionStatus::kLipsUnloaded);
  EXPECT_FALSE(s.ok());
}

TEST(FrictionSolveTest, PaperExampleAtNinetyDegrees) {
  // docs/model.md: f = 0.290 and K = (-0.080, -0.072) m (1 mm) with Mg = 333 N; the paper prints
  // 0.306 and (-0.078, -0.074), which correspond to Mg of about 347 N (see README).
  const Gripper g = PaperExample::MakeGripper();
  const Wrench w = PaperExample::Tilt(90).wrench;
  const FrictionSolution s = SolveFriction(g, g.Solve(w, 0.64), w);
  ASSERT_EQ(s.status, FrictionStatus::kSolved) << s.message;
  EXPECT_NEAR(s.f_min, 0.290, 0.0005);
  EXPECT_NEAR(s.k.x(), -0.080, 0.001);
  EXPECT_NEAR(s.k.y(), -0.072, 0.001);
  EXPECT_EQ(s.sense, -1);  // Tz = -Mg x_G < 0: the part turns clockwise
  EXPECT_LT(FrictionResidual(g, g.Solve(w, 0.64), w, s), 1e-10);
}

// The dissipation of a twist by 80 000 plain Gauss points: independent of the solver's closed
// forms. Any twist xi gives the lower bound f_min >= xi . L / D(xi) (the dual of docs/model.md's
// convex statement), with equality at the optimum.
double DenseLowerBound(const Gripper& g, const PressureField& f, const Wrench& w,
                       const Eigen::Vector3d& xi) {
  double d = 0.0;
  for (const auto& cup : g.cups())
    for (const auto& s : SampleLip(cup.lip, 5000, 4)) {
      const Eigen::Vector2d v(xi.x() - xi.z() * s.point.y(), xi.y() + xi.z() * s.point.x());
      d += s.weight * f.At(s.point, cup.stiffness) * v.norm();
    }
  return (xi.x() * w.force.x() + xi.y() * w.force.y() + xi.z() * w.torque.z()) / d;
}

TEST(FrictionSolveTest, PaperSweepShapeAndItsMaximum) {
  // Fig. 14: x_K < 0 and y_K != 0 although Fx = 0 (the pressure is not uniform). Fig. 15: f
  // rises from 0 at beta = 0. The model's f peaks at 0.3002 near 77 deg and is 0.2903 at 90 deg:
  // the paper's Fig. 15 puts the maximum at 90 deg. The model's value at every angle is pinned
  // by the dual lower bound from an independent quadrature (equal to 1e-9), so the peak before
  // 90 deg is the model's, not a solver artefact.
  const Gripper g = PaperExample::MakeGripper();
  double prev = -1.0, best = 0.0;
  int best_beta = 0;
  for (int beta = 1; beta <= 90; ++beta) {
    const Wrench w = PaperExample::Tilt(beta).wrench;
    const PressureField f = g.Solve(w, 0.64);
    const FrictionSolution s = SolveFriction(g, f, w);
    ASSERT_EQ(s.status, FrictionStatus::kSolved) << beta << " " << s.message;
    if (beta <= 70) {
      EXPECT_GT(s.f_min, prev) << beta;
    }
    prev = s.f_min;
    if (s.f_min > best) {
      best = s.f_min;
      best_beta = beta;
    }
    EXPECT_LT(s.k.x(), 0.0);
    EXPECT_LT(s.k.y(), 0.0);
    const Eigen::Vector3d xi(s.twist.x(), s.twist.y(), s.twist.z() / g.Extent());
    EXPECT_NEAR(DenseLowerBound(g, f, w, xi), s.f_min, 1e-9 * s.f_min) << beta;
  }
  EXPECT_EQ(best_beta, 77);
  EXPECT_NEAR(best, 0.3002, 0.0001);
}

TEST(FrictionSolveTest, EquilibriumResidualOnRandomCups) {
  // Eqs. 15, 16, 20 hold at the solution for random lips, loads and vacuum levels above vl_min,
  // recomputed independently of the solver's chart.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Lip lip = testing::RandomLip(rng, 0.05, Eigen::Vector2d(0.3 * u(rng), -0.2 * u(rng)));
    const Gripper g({Cup{lip, 1.0, ""}}, 101325.0);
    const Wrench w = testing::RandomWrench(rng, 100.0, 0.05);
    const Detachment d = MinimumVacuum(g, w);
    const double vl = d.vl_min + (0.02 + u(rng)) * std::max(0.05, std::abs(d.vl_min));
    const PressureField f = g.Solve(w, vl);
    const FrictionSolution s = SolveFriction(g, f, w);
    ASSERT_EQ(s.status, FrictionStatus::kSolved) << trial << " " << s.message;
    EXPECT_LT(FrictionResidual(g, f, w, s), 1e-9) << trial;
    EXPECT_GT(s.f_min, 0.0);
  }
}

// Solve the same problem with the lip and the load moved by x -> Q x + t.
struct Moved {
  double vl_min, f_min;
  FrictionSolution s;
};
Moved SolveMoved(const Lip& lip, const Wrench& w, double vl, const Eigen::Matrix2d& q,
                 const Eigen::Vector2d& t) {
  const Gripper g({Cup{lip.Transformed(q, t), 1.0, ""}}, 101325.0);
  const Wrench wm = w.PlanarTransformed(q, t);
  Moved m;
  m.vl_min = MinimumVacuum(g, wm).vl_min;
  m.s = SolveFriction(g, g.Solve(wm, vl), wm);
  m.f_min = m.s.f_min;
  return m;
}

TEST(FrictionSolveTest, InvariantUnderRotationTranslationAndMirroring) {
  // Turning the whole problem about Z (lip and wrench), shifting it, or mirroring it leaves
  // vl_min and f_min unchanged and maps K with it.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const Lip lip = testing::RandomLip(rng, 0.05, Eigen::Vector2d(0.02, 0.01));
    const Wrench w = testing::RandomWrench(rng, 100.0, 0.05);
    const Gripper g0({Cup{lip, 1.0, ""}}, 101325.0);
    const double vl = MinimumVacuum(g0, w).vl_min + 0.1;
    const Moved base = SolveMoved(lip, w, vl, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
    ASSERT_EQ(base.s.status, FrictionStatus::kSolved);
    Eigen::Matrix2d mirror;
    mirror << -1, 0, 0, 1;
    const Eigen::Matrix2d rot =
        Eigen::Rotation2Dd(2 * std::numbers::pi * u(rng)).toRotationMatrix();
    for (const Eigen::Matrix2d& q : {rot, mirror, Eigen::Matrix2d(rot * mirror)}) {
      const Eigen::Vector2d t(0.5 * u(rng) - 0.25, 0.5 * u(rng) - 0.25);
      const Moved m = SolveMoved(lip, w, vl, q, t);
      ASSERT_EQ(m.s.status, FrictionStatus::kSolved);
      EXPECT_NEAR(m.vl_min, base.vl_min, 1e-10 * std::abs(base.vl_min) + 1e-13) << trial;
      EXPECT_NEAR(m.f_min, base.f_min, 1e-9 * base.f_min) << trial;
      EXPECT_EQ(m.s.translation, base.s.translation);
      if (base.s.has_k() && base.s.k.norm() < 10.0) {
        EXPECT_NEAR((m.s.k - (q * base.s.k + t)).norm(), 0.0, 1e-7) << trial;
        EXPECT_EQ(m.s.sense, q.determinant() > 0 ? base.s.sense : -base.s.sense);
      }
    }
  }
}

}  // namespace
}  // namespace holdfast
