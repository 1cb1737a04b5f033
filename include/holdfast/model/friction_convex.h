#pragma once
/// @file
/// The independent check of f_min: MODEL.md's convex statement ("Slip") solved as a
/// second-order cone program with Ipopt on a fine sampling of the lips,
///   min f  s.t.  sum_j tau_j = -(Fx, Fy),  sum_j P_j x tau_j = -Tz,
///                |tau_j| <= f p_j w_j,  f >= 0,
/// with tau_j the tangential force on the part at sample P_j (N), p_j = k_i (p0 + a x + b y) the
/// line pressure there (N/m) and w_j its quadrature weight (m): the friction forces on the part
/// balance the external load L = (Fx, Fy, Tz), as in SolveFriction's L = f G. The samples are
/// SampleLip's composite Gauss-Legendre points, so the discrete optimum is f = 1 / min D_h over
/// xi . L = 1, with D_h the quadrature of the dissipation of friction_integrals.h.
///
/// Nothing is shared with friction_solve.h but the lip sampling: a different formulation (the
/// primal), a different solver and a different discretisation. The twist comes from the
/// multipliers of the three equilibrium rows, which are proportional to (vx, vy, omega).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "holdfast/model/gripper.h"

namespace holdfast {

struct ConvexFrictionOptions {
  /// Gauss-Legendre panels on each lip piece (arcs: per quarter turn). The SOCP has one cone per
  /// sample, 2 variables each; the default keeps the relative discretisation error of f near
  /// 1e-7 even with K on a lip (where |v| has a kink and Gauss converges only as h^2).
  int panels_per_piece = 32;
  int order = 4;              ///< points per panel, 1..16
  double tolerance = 1e-10;   ///< Ipopt's tol (on the SOCP scaled so that f is O(1))
  int max_iterations = 500;   ///< Ipopt's max_iter
  /// Says which field is wrong and why.
  bool IsValid(std::string* why) const;
};

enum class ConvexFrictionStatus {
  kSolved,            ///< Ipopt converged (SUCCESS) to `tolerance`
  kNoTangentialLoad,  ///< Fx = Fy = Tz = 0: f = 0, no twist
  kLipsUnloaded,      ///< some lip pressure is negative: the cup detaches, f is undefined
  kFailed,            ///< Ipopt stopped otherwise: the message names its SolverReturn
};
/// "solved", "no_tangential_load", "lips_unloaded", "failed".
std::string_view ToString(ConvexFrictionStatus s);

struct ConvexFrictionResult {
  ConvexFrictionStatus status = ConvexFrictionStatus::kFailed;
  std::string message;
  /// Minimum static friction coefficient (dimensionless); when kFailed, Ipopt's last iterate.
  double f_min = 0.0;
  /// The twist (vx, vy, omega) of the part relative to the gripper (gripper frame, v(P) =
  /// (vx - omega y, vy + omega x)) from the multipliers of the equilibrium constraints, signed so
  /// that friction dissipates and normalised like FrictionSolution::twist ((vx, vy, omega *
  /// Gripper::Extent()) of unit length). K = (-vy / omega, vx / omega) when omega != 0.
  Eigen::Vector3d twist = Eigen::Vector3d::Zero();
  int iterations = 0;  ///< Ipopt iterations
  [[nodiscard]] bool ok() const {
    return status == ConvexFrictionStatus::kSolved ||
           status == ConvexFrictionStatus::kNoTangentialLoad;
  }
};

/// f_min and the twist under `load` (N, N m at O) with the normal pressure `field` (which must
/// keep p >= 0 on every lip, else kLipsUnloaded). Throws std::invalid_argument for invalid
/// options. Single-threaded.
ConvexFrictionResult SolveFrictionConvex(const Gripper& gripper, const PressureField& field,
                                         const Wrench& load,
                                         const ConvexFrictionOptions& options = {});

}  // namespace holdfast
