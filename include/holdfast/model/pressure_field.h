#pragma once
/// @file
/// The linear normal line pressure of the lips (paper eq. 1, docs/model.md "Normal pressure").

#include <Eigen/Core>

namespace holdfast {

/// p(x, y) = k (p0 + a x + b y): line pressure in N/m at a lip point of a cup of stiffness k.
struct PressureField {
  double p0 = 0.0;  ///< N/m
  double a = 0.0;   ///< N/m^2
  double b = 0.0;   ///< N/m^2

  /// Line pressure at point (x, y) (m) of a lip of stiffness k, N/m.
  [[nodiscard]] double At(const Eigen::Vector2d& point, double k = 1.0) const {
    return k * (p0 + a * point.x() + b * point.y());
  }
  [[nodiscard]] PressureField operator+(const PressureField& o) const {
    return {p0 + o.p0, a + o.a, b + o.b};
  }
  [[nodiscard]] PressureField operator*(double s) const { return {p0 * s, a * s, b * s}; }
};

}  // namespace holdfast
