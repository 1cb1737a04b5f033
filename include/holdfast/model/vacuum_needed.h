#pragma once
/// @file
/// The vacuum a load case needs against slip: the level at which the friction needed falls to
/// what is available (docs/model.md "Layout optimisation", the `hold` objective).

#include <string>

#include "holdfast/model/friction_solve.h"
#include "holdfast/model/gripper.h"

namespace holdfast {

enum class SlipVacuumStatus {
  kSolved,       ///< vl found with f_min(vl) = f_allow
  kNotBinding,   ///< f_min(vl_low) <= f_allow already: slip needs no more than vl_low
  kUnreachable,  ///< f_min stays above f_allow up to vl_high: vl = +infinity
  kFailed,       ///< a K solve failed on the way: the message says which
};
std::string_view ToString(SlipVacuumStatus s);

struct SlipVacuum {
  SlipVacuumStatus status = SlipVacuumStatus::kFailed;
  /// The smallest operating level vl >= vl_low with f_min(vl) <= f_allow (fraction of p_atm,
  /// not clipped to 1); +infinity when unreachable, NaN when failed. (For
  /// HighestVacuumAgainstSlip the largest, -infinity when unreachable.)
  double vl = 0.0;
  int iterations = 0;  ///< K solves used
  std::string message;
};

/// Solves f_min(vl) = f_allow for vl in [vl_low, vl_high] (vl_low must keep every lip pressed:
/// vl_low >= vl_min of the load; at vl_low = vl_min, where the lips may carry nothing, the
/// search starts 1e-9 above it).
///
/// Method. With p = p_load + vl p_vac, 1 / f_min(vl) = min over twists xi with xi . L = 1 of
/// D(xi; p) (friction_solve.h), a minimum of functions affine in vl: h(vl) = 1 / f_min(vl) is
/// concave, and its slope is D(xi*; p_vac) at the optimal twist (envelope theorem). Newton on
/// h(vl) = 1 / f_allow from vl_low therefore climbs monotonically to the root when h rises
/// (p_vac >= 0 on the lips, the usual case); a bracket and bisection guard the other cases.
/// Stops at |h - 1/f_allow| <= 1e-10 / f_allow.
SlipVacuum VacuumAgainstSlip(const Gripper& gripper, const Wrench& load, double f_allow,
                             double vl_low, double vl_high, const FrictionOptions& options = {});

/// The other end of the same window: the largest vl in [vl_low, vl_high] with
/// f_min(vl) <= f_allow, searched down from vl_high (which must keep every lip pressed: at most
/// the load's vl_max; at vl_high = vl_max the search starts 1e-9 below it). Needed only when
/// the vacuum alone unloads some lip point (vl_max finite): there h = 1 / f_min may fall again
/// as vl rises, and being concave it is at least 1 / f_allow on one interval. kNotBinding: the
/// friction suffices at vl_high already (vl = vl_high); kUnreachable: nowhere in the range.
SlipVacuum HighestVacuumAgainstSlip(const Gripper& gripper, const Wrench& load, double f_allow,
                                    double vl_low, double vl_high,
                                    const FrictionOptions& options = {});

}  // namespace holdfast
