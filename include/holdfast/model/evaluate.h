#pragma once
/// @file
/// One load case evaluated end to end: normal solve, detachment, slip.

#include <optional>
#include <string>
#include <vector>

#include "holdfast/model/detachment.h"
#include "holdfast/model/friction_solve.h"
#include "holdfast/model/gripper.h"
#include "holdfast/model/load_case.h"

namespace holdfast {

/// What the design must meet (MODEL.md "Layout optimisation"; INTERFACE.md "Exit status").
struct HoldCriteria {
  double vacuum_level = 0.64;      ///< operating vacuum level vl, fraction of p_atm
  std::optional<double> friction;  ///< available static friction mu of the cup/part pair
  double safety_detach = 1.0;      ///< S_detach: holds when S_detach vl_min <= vl
  double safety_slip = 1.0;        ///< S_slip: holds when S_slip f_min <= mu
  bool IsValid(std::string* why) const;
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
  bool detaches = false;  ///< S_detach vl_min > vl
  bool slips = false;     ///< S_slip f_min > mu (false when mu is not given)
  [[nodiscard]] bool holds() const { return !detaches && !slips && friction.ok(); }
  /// True unless the K solve failed (an internal failure, exit 3).
  [[nodiscard]] bool solved() const {
    return friction.ok() || friction.status == FrictionStatus::kLipsUnloaded;
  }
};

CaseResult EvaluateCase(const Gripper& gripper, const LoadCase& load, const HoldCriteria& hold,
                        const FrictionOptions& options = {});

/// The worst case over a set of results.
struct WorstCase {
  double vl_min = 0.0;
  std::string vl_min_case;
  std::optional<double> f_min;  ///< over the cases where f is defined
  std::string f_min_case;
};
WorstCase FindWorst(const std::vector<CaseResult>& results);

}  // namespace holdfast
