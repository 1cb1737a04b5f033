#pragma once
/// @file
/// What the layout optimiser minimises, and its words in files and on the command line.

#include <string_view>

namespace holdfast {

/// What the layout optimiser minimises (docs/model.md "Layout optimisation").
enum class LayoutObjective {
  kDetach,  ///< worst-case vl_min over the load cases (fraction of p_atm)
  kSlip,    ///< worst-case f_min at the operating level HoldCriteria::vacuum_level
  kHold,    ///< the vacuum needed: the least level in every case's window (evaluate.h)
};
/// "detach", "slip", "hold".
std::string_view ToString(LayoutObjective o);
/// Inverse of ToString; throws std::invalid_argument listing the valid names.
LayoutObjective LayoutObjectiveFromString(std::string_view name);

}  // namespace holdfast
