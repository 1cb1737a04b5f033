#pragma once
/// @file
/// The independent check of f_min: docs/model.md's convex statement ("Slip") solved as a
/// second-order cone program with Ipopt on a fine sampling of the lips,
///   min f  s.t.  sum_j tau_j = -(Fx, Fy),  sum_j P_j x tau_j = -Tz,
///                |tau_j| <= f p_j w_j,  f >= 0,
/// with tau_j the tangential force on the part at sample P_j (N), p_j = k_i (p0 + a x + b y) the
/// line pressure there (N/m) and w_j its quadrature weight (m): the friction forces on the part
/// balance the external load L = (Fx, Fy, Tz), as in SolveFriction's L = f G. The samples are
/// SampleLip's composite Gauss-Legendre points, refined around K (ConvexFrictionOptions::
/// refine_levels), so the discrete optimum is f = 1 / min D_h over xi . L = 1, with D_h the
/// quadrature of the dissipation of friction_integrals.h.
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
  /// Gauss-Legendre panels on each lip piece (arcs: per quarter turn) in the first solve. The
  /// SOCP has one cone per sample, two variables each.
  int panels_per_piece = 16;
  int order = 4;  ///< points per panel, 1..16
  /// Rounds of local refinement: after each solve, every panel within 1.5 of its lengths of the
  /// rotation point K is split into 8 and the SOCP solved again. With K on a lip |v| has a kink
  /// between samples, where the sampled f is only O(h^2) and K only O(h) accurate (h the sample
  /// spacing): at the defaults, relative errors up to ~3e-5 in f and ~1e-3 lip extents in K
  /// without refinement, ~1e-8 and ~3e-5 with two rounds (measured, friction_convex_test). Away
  /// from the lips the first sampling is spectrally accurate and no round is added.
  int refine_levels = 2;
  /// Ipopt's tol, on the SOCP scaled so that f is O(1). The duality gap left, and so the error
  /// in f, is about tol times the number of samples.
  double tolerance = 1e-10;
  int max_iterations = 500;  ///< Ipopt's max_iter, per solve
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
  int iterations = 0;  ///< Ipopt iterations, summed over the refinement rounds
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
