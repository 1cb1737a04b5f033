#pragma once
/// @file
/// Slip: the rotation point K and the minimum friction coefficient f (paper eqs. 12-16, 20;
/// docs/model.md "Slip").
///
/// Method. The paper's three equations (15), (16), (20) in (x_K, y_K, f) are the stationarity
/// conditions of a convex problem in the twist xi = (vx, vy, omega) (the lip integrals of
/// src/model/friction_integrals.h):
///   minimise D(xi) = \int p |v(P)| dl  subject to  xi . L = 1,  L = (Fx, Fy, Tz),
/// whose minimiser satisfies G(xi) = D L, i.e. L = f G(xi) with f = 1 / D (limit-surface theory:
/// Goyal, Ruina and Papadopoulos 1991). Working on the plane xi . L = 1 rather than in
/// (x_K, y_K) keeps both senses of rotation and K at infinity (omega = 0) in one smooth chart.
/// Newton's method on that plane uses the analytic Hessian of D (the Jacobian of eqs. 15, 16,
/// 20 in this chart), starts from xi = L / |L|^2 (twist along the load: no random restarts) and
/// is safeguarded by an Armijo backtracking on D, which, D being convex, makes it converge from
/// any start. The result is checked against eqs. 15, 16, 20 in the gripper frame and reported
/// as not converged when the residual stays above the tolerance.

#include <Eigen/Core>
#include <string>

#include "holdfast/model/gripper.h"

namespace holdfast {

struct FrictionOptions {
  /// Relative residual of eqs. 15, 16, 20 at which Newton stops (|L - f G| / |L|, with Tz
  /// measured in N times the lip extent).
  double tolerance = 1e-11;
  /// Residual above which a result is reported as kNotConverged rather than accepted when
  /// Newton stalls at the limit of floating point.
  double accept_tolerance = 1e-8;
  int max_iterations = 100;
  /// Says which field is wrong and why.
  bool IsValid(std::string* why) const;
};

enum class FrictionStatus {
  kSolved,            ///< f, K (or translation) found
  kNoTangentialLoad,  ///< Fx = Fy = Tz = 0: f = 0, no K
  kLipsUnloaded,      ///< some lip pressure is negative: the cup detaches, f is undefined
  kNotConverged,      ///< Newton did not reach the tolerance: the message says how far it got
};
std::string_view ToString(FrictionStatus s);

struct FrictionSolution {
  FrictionStatus status = FrictionStatus::kNotConverged;
  std::string message;
  /// Minimum static friction coefficient that holds the load (dimensionless).
  double f_min = 0.0;
  /// True when the incipient motion is a pure translation (K at infinity).
  bool translation = false;
  /// Rotation point K, m, gripper frame (meaningful when status is kSolved and !translation).
  Eigen::Vector2d k = Eigen::Vector2d::Zero();
  /// +1 when the part turns counter-clockwise about K relative to the gripper, -1 clockwise,
  /// 0 for a translation or no load.
  int sense = 0;
  /// Unit direction of the twist (vx, vy, omega * extent) in the gripper frame; for a
  /// translation, (vx, vy) is the sliding direction.
  Eigen::Vector3d twist = Eigen::Vector3d::Zero();
  double residual = 0.0;  ///< final relative residual of eqs. 15, 16, 20
  int iterations = 0;
  [[nodiscard]] bool ok() const {
    return status == FrictionStatus::kSolved || status == FrictionStatus::kNoTangentialLoad;
  }
  /// True when K is a finite point.
  [[nodiscard]] bool has_k() const { return status == FrictionStatus::kSolved && !translation; }
};

/// Solve for f_min and K under `load` with the normal pressure `field` (which must keep p >= 0
/// on every lip, else kLipsUnloaded).
FrictionSolution SolveFriction(const Gripper& gripper, const PressureField& field,
                               const Wrench& load, const FrictionOptions& options = {});

/// Residual of eqs. 15, 16, 20 for a given solution, recomputed in the gripper frame:
/// |L - f G(xi)| / |L| with L = (Fx, Fy, Tz / extent). For checks and tests.
double FrictionResidual(const Gripper& gripper, const PressureField& field, const Wrench& load,
                        const FrictionSolution& solution);

/// Unit direction t(P) of the friction on the part at lip point P (m) at incipient slip
/// (docs/model.md "Slip"): s (P - K)^perp / |P - K| with (u, v)^perp = (v, -u) about K, or against
/// the sliding direction for a translation. Zero when `friction` has no slip solution (not
/// kSolved) or P is K.
Eigen::Vector2d FrictionDirection(const FrictionSolution& friction, const Eigen::Vector2d& point);

}  // namespace holdfast
