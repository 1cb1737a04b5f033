#pragma once
/// @file
/// Load cases evaluated end to end: normal solve, detachment, slip, and the vacuum each case
/// needs with its safety factors.

#include <optional>
#include <string>
#include <vector>

#include "holdfast/model/detachment.h"
#include "holdfast/model/friction_solve.h"
#include "holdfast/model/gripper.h"
#include "holdfast/model/load_case.h"
#include "holdfast/model/vacuum_needed.h"

namespace holdfast {

/// What the design must meet (MODEL.md "Layout optimisation"; INTERFACE.md "Exit status").
struct HoldCriteria {
  double vacuum_level = 0.64;      ///< operating vacuum level vl, fraction of p_atm
  std::optional<double> friction;  ///< available static friction mu of the cup/part pair
  double safety_detach = 1.0;      ///< S_detach: holds when S_detach vl_min <= vl
  double safety_slip = 1.0;        ///< S_slip: holds when S_slip f_min <= mu
  bool IsValid(std::string* why) const;
};

/// How to evaluate.
struct EvaluateOptions {
  FrictionOptions friction;
  /// Also solve for the vacuum needed against slip (a few more K solves per case).
  bool vacuum_needed = true;
  /// Largest level searched for the vacuum against slip, fraction of p_atm.
  double vl_search_max = 1000.0;
  /// OpenMP threads over the load cases (EvaluateCases); 0: OpenMP's default. Results do not
  /// depend on it.
  int threads = 1;
  bool IsValid(std::string* why) const;
};

/// One cup's share of a load case at the operating level.
struct CupResult {
  double vacuum_force = 0.0;  ///< F_V,i = vl_i p_atm A_i, N
  double line_load = 0.0;     ///< k_i \int p dl over its lip, N
  PressureMinimum p_min;      ///< lowest pressure on its lip, N/m, and where
};

/// The vacuum a load case needs (fractions of p_atm, never clipped to 1).
struct VacuumNeeded {
  double detach = 0.0;        ///< S_detach vl_min
  /// The level at which S_slip f_min(vl) = mu (vacuum_needed.h); empty without mu or when not
  /// computed. At least max(vl_min, 0): below vl_min the lips lift and f is undefined.
  std::optional<SlipVacuum> slip;
  double required = 0.0;      ///< max(detach, slip): the level the case needs
  std::string governs;        ///< "detach" or "slip"
};

/// The result of one load case at the operating vacuum level.
struct CaseResult {
  std::string name;
  Wrench wrench;
  PressureField field;        ///< p0 (N/m), a, b (N/m^2) at the operating level
  PressureMinimum p_min;      ///< lowest lip pressure at the operating level
  Detachment detachment;      ///< vl_min and where the lip lifts first
  FrictionSolution friction;  ///< f_min and K at the operating level
  /// Pressures at the lip corners (polygonal lips) at the operating level: (cup, point, p).
  struct Corner { int cup; Eigen::Vector2d point; double p; };
  std::vector<Corner> corners;
  std::vector<CupResult> cups;  ///< per cup, in the gripper's order
  VacuumNeeded needed;
  /// Safety against detachment achieved at the operating level: vl / vl_min (+inf when
  /// vl_min <= 0: the load itself presses the lips).
  double detach_factor = 0.0;
  /// Safety against slip achieved: mu / f_min (+inf when f_min = 0); empty without mu.
  std::optional<double> slip_factor;
  bool detaches = false;  ///< S_detach vl_min > vl
  bool slips = false;     ///< S_slip f_min > mu (false when mu is not given)
  [[nodiscard]] bool holds() const { return !detaches && !slips && friction.ok(); }
  /// True unless a K solve failed (an internal failure, exit 3).
  [[nodiscard]] bool solved() const {
    const bool k_ok = friction.ok() || friction.status == FrictionStatus::kLipsUnloaded;
    return k_ok && !(needed.slip && needed.slip->status == SlipVacuumStatus::kFailed);
  }
  /// The failure message when !solved().
  [[nodiscard]] std::string failure() const;
};

CaseResult EvaluateCase(const Gripper& gripper, const LoadCase& load, const HoldCriteria& hold,
                        const EvaluateOptions& options = {});

/// Every load case, in parallel over `options.threads`; results in the order of `loads`.
std::vector<CaseResult> EvaluateCases(const Gripper& gripper, const std::vector<LoadCase>& loads,
                                      const HoldCriteria& hold,
                                      const EvaluateOptions& options = {});

/// The worst case over a set of results.
struct WorstCase {
  double vl_min = 0.0;
  std::string vl_min_case;
  std::optional<double> f_min;  ///< over the cases where f is defined
  std::string f_min_case;
  double vl_required = 0.0;     ///< the largest VacuumNeeded::required
  std::string vl_required_case;
  std::string governs;          ///< "detach" or "slip" in that case
};
WorstCase FindWorst(const std::vector<CaseResult>& results);

}  // namespace holdfast
