#pragma once
/// @file
/// Why a design does not hold, or why no layout was found, in one sentence a designer reads
/// (INTERFACE.md exit 1: "the report is still written" with the reason).

#include <optional>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/model/cup.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/optimize/layout_run.h"

namespace holdfast {

/// Empty when every case holds; otherwise one sentence (no newline) about the case that needs
/// the most vacuum among those that do not hold, with the numbers that decide it: the vacuum it
/// needs against detachment or slip (with the safety factor) against `hold.vacuum_level`, or
/// "no vacuum holds" when it needs more than a perfect vacuum (100 %) or no level at all, or
/// the friction it needs against `hold.friction`; `vacuum_max` (the generator's best level,
/// fraction of p_atm) is named when it would do. Ends with how many cases fail when more than
/// one does. Percentages are of atmospheric pressure.
std::string DoesNotHoldReason(const std::vector<CaseResult>& results, const HoldCriteria& hold,
                              std::optional<double> vacuum_max = std::nullopt);

/// One sentence for a run that found no layout (`!run.ok()`): N cups of this size with this
/// margin and gap found no place on the face. "They cannot fit" only with the run's proof;
/// otherwise what the search tried (starts, packings, the most cups and the largest lip the
/// packer placed); ends with the optimiser's own words.
std::string NoLayoutReason(const Face& face, const Cup& cup, const LayoutRunOptions& options,
                           const LayoutRun& run);

/// How people read a negative vl_min (the raw root of the detachment condition, kept as it is
/// in the JSON): no vacuum is needed, the load presses the part onto the cups.
inline constexpr const char* kPressedOn = "holds without vacuum (the load presses the part on)";

}  // namespace holdfast
