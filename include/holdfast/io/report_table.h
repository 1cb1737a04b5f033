#pragma once
/// @file
/// The human table of `holdfast analyze`.

#include <string>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/model/cup_loss.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/sizing_rule.h"

namespace holdfast {

/// A fixed-width table, one row per load case; the cups in the worst case; the vacuum needed
/// and the margins; with `rules`, the sizing rules beside the model; then the verdict.
/// With `every_case_cups`, the cups' share is printed for every case, not only the worst.
/// With `losses` (safety.redundancy 1), a table of each cup lost: the vacuum then needed, the
/// case that needs it, and whether the rest still holds.
std::string AnalysisTable(const Instance& instance, const std::vector<CaseResult>& results,
                          const SizingComparison* rules = nullptr, bool every_case_cups = false,
                          const std::vector<LossResult>* losses = nullptr);

}  // namespace holdfast
