#pragma once
/// @file
/// Detachment: the minimum of the lip pressure and the minimum vacuum level (paper eqs. 24-26,
/// docs/model.md "Detachment").

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "holdfast/model/gripper.h"

namespace holdfast {

/// Where on the lips the pressure is lowest.
struct PressureMinimum {
  double value = 0.0;                               ///< N/m
  int cup = -1;                                     ///< index into Gripper::cups()
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< m
};

/// Exact minimum of k (p0 + a x + b y) over every lip: at a vertex of a straight piece, or at
/// the arc point facing -(a, b) (k (p0 + a c_x + b c_y - r sqrt(a^2 + b^2)) on a full circle).
PressureMinimum MinimumPressure(const Gripper& gripper, const PressureField& field);
/// The same over the lip of cup `cup` alone.
PressureMinimum MinimumPressureOnCup(const Gripper& gripper, int cup, const PressureField& field);

/// The reason, in a sentence, why there is no friction problem to solve under `field`: some lip
/// pressure is negative (beyond rounding, 1e-12 of the pressure scale) or the lips carry no
/// normal load. Empty when every lip is pressed.
std::string LipsUnloadedReason(const Gripper& gripper, const PressureField& field);

/// The smallest vacuum level that keeps p >= 0 on every lip under `load`.
struct Detachment {
  /// vl_min as a fraction of p_atm, never clipped: > 1 means no vacuum holds; +infinity means no
  /// level at all holds (some lip point loses contact whatever the vacuum); it may be negative
  /// when the load itself presses the lips everywhere.
  double vl_min = 0.0;
  /// The largest level that keeps p >= 0 (+infinity unless the vacuum alone lifts some lip
  /// point, which can happen only with several cups of different stiffness or placement).
  double vl_max = std::numeric_limits<double>::infinity();
  int cup = -1;                                     ///< the cup that lifts first as vl falls
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  ///< the lip point that lifts first, m
  int upper_cup = -1;  ///< the cup the vacuum itself lifts first as vl rises past vl_max
  Eigen::Vector2d upper_point = Eigen::Vector2d::Zero();  ///< where on its lip, m
  /// Some level keeps every lip pressed: vl_min <= vl_max.
  [[nodiscard]] bool possible() const { return vl_min <= vl_max; }
  /// The window [vl_min, vl_max] is one level, to within rounding (the two ends at most 1e-9
  /// of the level apart, in either order: rounding may leave vl_min just above vl_max): at that
  /// level the lips carry (next to) no load anywhere.
  [[nodiscard]] bool single_level() const {
    return std::isfinite(vl_min) && std::isfinite(vl_max) &&
           std::abs(vl_max - vl_min) <=
               kWindowRounding * std::max(std::abs(vl_min), std::abs(vl_max));
  }
  /// The relative width below which a window counts as one level.
  static constexpr double kWindowRounding = 1e-9;
};

/// p is affine in vl (p = p_load + vl p_vac), so vl_min = max over lip points of
/// -p_load / p_vac where p_vac > 0 (eq. 26 for one square: (3 (|Tx|+|Ty|)/L^3 - Fz/L^2)/p_atm).
Detachment MinimumVacuum(const Gripper& gripper, const Wrench& load);

}  // namespace holdfast
