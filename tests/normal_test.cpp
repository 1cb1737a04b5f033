// Normal model and detachment: the paper's numbers, eq. 33, the circle closed form, and a direct
// check of p >= 0 on a fine sampling of the lips.
#include <gtest/gtest.h>

#include <random>

#include "canonical_problems.h"
#include "holdfast/model/detachment.h"
#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

using testing::PaperExample;

TEST(NormalTest, PaperTable1AtNinetyDegrees) {
  // docs/model.md's checked numbers (paper Table 1): p0 = 3120 N/m, a = 0, b = -26 474 N/m^2 (0.2
  // %), corner pressures 5767 and 473 N/m (0.5 %).
  const Gripper g = PaperExample::MakeGripper();
  const PressureField f = g.Solve(PaperExample::Tilt(90).wrench, PaperExample::kVl);
  EXPECT_NEAR(f.p0, 3120.0, 0.5);
  EXPECT_NEAR(f.a, 0.0, 1e-9);
  EXPECT_NEAR(f.b, -26474.0, 0.002 * 26474.0);
  EXPECT_NEAR(f.At({0.1, -0.1}), 5767.0, 0.005 * 5767.0);
  EXPECT_NEAR(f.At({0.1, 0.1}), 473.0, 0.005 * 473.0);
  EXPECT_NEAR(MinimumPressure(g, f).value, 473.0, 0.005 * 473.0);
  // Pressure is higher at y = -0.1 m (paper: 5773 N/m at y = -0.1): the sign of eq. 30.
  EXPECT_GT(f.At({0.0, -0.1}), f.At({0.0, 0.1}));
  // Exact closed form of eqs. 21-23: b = 3 Tx / (2 L^3), p0 = (Fz + F_V) / (4 L).
  const Wrench w = PaperExample::Tilt(90).wrench;
  EXPECT_NEAR(f.b, 3 * w.torque.x() / (2 * 0.008), 1e-9);
  EXPECT_NEAR(f.p0, (w.force.z() + 0.64 * 97500 * 0.04) / 0.8, 1e-9);
}

TEST(NormalTest, PaperP0AtZeroDegrees) {
  // Paper: p0 = 2710 N/m at beta = 0; the model with Mg = 333 N: 2704 N/m (docs/model.md).
  const Gripper g = PaperExample::MakeGripper();
  EXPECT_NEAR(g.Solve(PaperExample::Tilt(0).wrench, PaperExample::kVl).p0, 2704.0, 0.5);
}

TEST(NormalTest, GravityWrenchSigns) {
  // docs/model.md: F = (0, -Mg sin b, -Mg cos b), T = (Mg z_G sin b, Mg x_G cos b, -Mg x_G sin b);
  // the paper's printed eq. 30 has the opposite sign of T_X.
  const double b = 0.7;
  PoseSpec pose;
  pose.angle_deg = b * 180 / std::numbers::pi;
  const Wrench w = MakePoseCase("t", PaperExample::Part(), pose, 9.81).wrench;
  const double mg = 333.0;
  EXPECT_NEAR(w.force.x(), 0.0, 1e-12);
  EXPECT_NEAR(w.force.y(), -mg * std::sin(b), 1e-9);
  EXPECT_NEAR(w.force.z(), -mg * std::cos(b), 1e-9);
  EXPECT_NEAR(w.torque.x(), mg * PaperExample::kZg * std::sin(b), 1e-9);
  EXPECT_NEAR(w.torque.y(), mg * PaperExample::kXg * std::cos(b), 1e-9);
  EXPECT_NEAR(w.torque.z(), -mg * PaperExample::kXg * std::sin(b), 1e-9);
}

TEST(NormalTest, VlMinEqualsEq33AtEveryAngle) {
  // Eq. 33 (docs/model.md's reading) at every degree, 1e-9 relative; peak 61.6 % near 61.7 deg, and
  // 61.2 % at the paper's 69 deg.
  const Gripper g = PaperExample::MakeGripper();
  double best = 0, best_beta = 0;
  for (double beta = 0; beta <= 90.0; beta += 0.1) {
    const double vl = MinimumVacuum(g, PaperExample::Tilt(beta).wrench).vl_min;
    EXPECT_NEAR(vl, PaperExample::Eq33(beta), 1e-9 * PaperExample::Eq33(beta)) << beta;
    if (vl > best) {
      best = vl;
      best_beta = beta;
    }
  }
  // Closed-form peak of eq. 33 on [0, 90]: (Mg / (L^2 p_atm)) |(3 z_G / L, 3 x_G / L + 1)| =
  // 0.61698 at tan(beta) = 3 |z_G| / (3 x_G + L) (61.66 deg). docs/model.md's "61.6 %" is this
  // value truncated; to the nearest tenth it is 61.7 %.
  const double L = PaperExample::kSide;
  const double peak = PaperExample::kWeight / (L * L * PaperExample::kPatm) *
                      std::hypot(3 * PaperExample::kZg / L, 3 * PaperExample::kXg / L + 1);
  EXPECT_NEAR(best, peak, 1e-5);  // the 0.1 deg grid misses the peak by less than this
  EXPECT_NEAR(best, 0.616, 0.001);
  EXPECT_NEAR(best_beta, 61.7, 0.15);
  EXPECT_NEAR(std::atan(3 * std::abs(PaperExample::kZg) / (3 * PaperExample::kXg + L)) * 180 /
                  std::numbers::pi,
              61.66, 0.01);
  EXPECT_NEAR(MinimumVacuum(g, PaperExample::Tilt(69).wrench).vl_min, 0.612, 0.0005);
}

TEST(NormalTest, CircleMinimumPressureClosedForm) {
  // docs/model.md: over a circle of radius r at c the minimum is k (p0 + a c_x + b c_y - r |(a,
  // b)|).
  const double r = 0.04, k = 1.7;
  const Eigen::Vector2d c(0.03, -0.02);
  const Gripper g({Cup{Lip::Circle(r, c), k, ""}}, 1e5);
  const PressureField f{2000.0, -15000.0, 9000.0};
  const PressureMinimum m = MinimumPressure(g, f);
  EXPECT_NEAR(m.value, k * (f.p0 + f.a * c.x() + f.b * c.y() - r * std::hypot(f.a, f.b)), 1e-9);
}

// The lowest pressure on a dense sampling of every lip (2001 evenly spaced points per piece,
// ends included): the direct check of p >= 0.
double SampledMinimum(const Gripper& g, const PressureField& f) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& cup : g.cups())
    for (const auto& piece : cup.lip.pieces())
      for (int i = 0; i <= 2000; ++i)
        m = std::min(m, f.At(piece.PointAt(i / 2000.0), cup.stiffness));
  return m;
}

TEST(NormalTest, VlMinAgreesWithSampledPressureOnRandomCups) {
  // For random lips and loads: at vl_min the sampled minimum pressure is ~0 (>= -1e-9 of the
  // pressure scale, and <= the sampling resolution), and 1 % below vl_min it is negative.
  std::mt19937 rng(12345);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Lip lip = testing::RandomLip(rng, 0.05, Eigen::Vector2d(0.01, -0.02));
    const Gripper g({Cup{lip, 1.0, ""}}, 101325.0);
    const Wrench w = testing::RandomWrench(rng, 100.0, 0.05);
    const Detachment d = MinimumVacuum(g, w);
    ASSERT_TRUE(std::isfinite(d.vl_min));
    const PressureField at = g.Solve(w, d.vl_min);
    const double scale = std::abs(at.p0) + lip.Radius() * std::hypot(at.a, at.b) + 1.0;
    const double sampled = SampledMinimum(g, at);
    EXPECT_GE(sampled, -1e-9 * scale);
    EXPECT_LE(sampled,
              1e-5 * scale);  // the exact minimum is 0; between samples on an arc it can hide
    EXPECT_NEAR(MinimumPressure(g, at).value, 0.0, 1e-9 * scale);
    const double below = d.vl_min - 0.01 * std::max(std::abs(d.vl_min), 0.01);
    EXPECT_LT(SampledMinimum(g, g.Solve(w, below)), 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 300);
}

TEST(NormalTest, EquilibriumOfTheNormalSystem) {
  // The solved field balances eqs. 17-19: integrate p, p x, p y by quadrature on random cups.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Cup> cups;
    const int n = 1 + trial % 4;
    for (int i = 0; i < n; ++i)
      cups.push_back({testing::RandomLip(rng, 0.04, Eigen::Vector2d(0.2 * i, 0.05 * (i % 2))),
                      0.5 + i * 0.3, ""});
    const Gripper g(cups, 1e5);
    const Wrench w = testing::RandomWrench(rng, 50.0, 0.1);
    const double vl = 0.6;
    const PressureField f = g.Solve(w, vl);
    Eigen::Vector3d sum(w.force.z(), w.torque.x(), w.torque.y());
    for (size_t i = 0; i < cups.size(); ++i) {
      const double fv = g.VacuumForce(static_cast<int>(i), vl);
      const Eigen::Vector2d c = cups[i].lip.AreaCentroid();
      sum += Eigen::Vector3d(fv, fv * c.y(), -fv * c.x());
      for (const auto& s : SampleLip(cups[i].lip, 8, 8)) {
        const double p = f.At(s.point, cups[i].stiffness) * s.weight;
        sum -= Eigen::Vector3d(p, p * s.point.y(), -p * s.point.x());
      }
    }
    EXPECT_LT(sum.norm(), 1e-9 * (w.force.norm() + w.torque.norm() + 1e5 * 0.01));
  }
}

}  // namespace
}  // namespace holdfast
