#pragma once
// Canonical problems shared by the tests (one header every back end reuses).
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "holdfast/model/evaluate.h"

namespace holdfast::testing {

/// The paper's example (section 3, docs/model.md "Reproducing the paper"): square cup L = 0.2 m at
/// O, G = (0.162, 0, -0.424) m, Mg = 333 N, p_atm = 97 500 Pa, vl = 0.64, tilt about X.
struct PaperExample {
  static constexpr double kSide = 0.2;
  static constexpr double kWeight = 333.0;  // N
  static constexpr double kG = 9.81;
  static constexpr double kPatm = 97500.0;
  static constexpr double kVl = 0.64;
  static constexpr double kXg = 0.162, kZg = -0.424;

  static Gripper MakeGripper() {
    return Gripper({Cup{Lip::Square(kSide, {0, 0}, 0), 1.0, "paper"}}, kPatm);
  }
  static PartProperties Part() {
    PartProperties p;
    p.mass = kWeight / kG;
    p.com = Eigen::Vector3d(kXg, 0.0, kZg);
    return p;
  }
  /// The load at tilt beta (deg).
  static LoadCase Tilt(double beta_deg) {
    PoseSpec pose;
    pose.angle_deg = beta_deg;
    return MakePoseCase("tilt", Part(), pose, kG);
  }
  /// Eq. 33 with docs/model.md's reading: vl_min = (Mg/L^2)[3(|z_G sin b| + |x_G cos b|)/L + |cos
  /// b|] / p_atm.
  static double Eq33(double beta_deg) {
    const double b = beta_deg * std::numbers::pi / 180.0, L = kSide;
    return kWeight / (L * L) *
           (3.0 * (std::abs(kZg * std::sin(b)) + std::abs(kXg * std::cos(b))) / L +
            std::abs(std::cos(b))) /
           kPatm;
  }
};

/// A random lip of any shape, of size about `size` (m), centred near `center`.
inline Lip RandomLip(std::mt19937& rng, double size, const Eigen::Vector2d& center) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double angle = 2 * std::numbers::pi * u(rng);
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0:
      return Lip::Circle(size * (0.3 + 0.7 * u(rng)), center);
    case 1:
      return Lip::Square(size * (0.5 + u(rng)), center, angle);
    case 2:
      return Lip::Rectangle(size * Eigen::Vector2d(0.4 + u(rng), 0.4 + u(rng)), center, angle);
    case 3: {
      const Eigen::Vector2d s = size * Eigen::Vector2d(0.4 + u(rng), 0.4 + u(rng));
      return Lip::RoundedRectangle(s, 0.5 * s.minCoeff() * u(rng), center, angle);
    }
    case 4: {
      const Eigen::Vector2d s = size * Eigen::Vector2d(0.6 + u(rng), 0.3 + 0.3 * u(rng));
      return Lip::RoundedRectangle(s, 0.5 * s.minCoeff(), center, angle);  // slot
    }
    default: {
      // Star-shaped polygon (simple, possibly non-convex): radii jittered around the centre.
      const int n = std::uniform_int_distribution<int>(3, 9)(rng);
      std::vector<Eigen::Vector2d> v;
      for (int i = 0; i < n; ++i) {
        const double t = 2 * std::numbers::pi * (i + 0.3 * u(rng)) / n;
        const double r = size * (0.4 + 0.6 * u(rng));
        v.emplace_back(r * std::cos(t), r * std::sin(t));
      }
      return Lip::Polygon(v, center, angle);
    }
  }
}

/// A random wrench with force scale `force` (N) and moments scaled by `arm` (m); the mix of
/// components varies so that torsion-dominated and translation-dominated cases both occur.
inline Wrench RandomWrench(std::mt19937& rng, double force, double arm) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double ft = std::pow(10.0, -2.0 + 2.5 * u(rng)), tz = std::pow(10.0, -2.0 + 2.5 * u(rng));
  Wrench w;
  w.force = force * Eigen::Vector3d(ft * n(rng), ft * n(rng), n(rng));
  w.torque = force * arm * Eigen::Vector3d(0.3 * n(rng), 0.3 * n(rng), tz * n(rng));
  return w;
}

}  // namespace holdfast::testing
