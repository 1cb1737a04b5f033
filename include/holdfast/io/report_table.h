#pragma once
/// @file
/// The human table of `holdfast analyze`.

#include <string>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/model/evaluate.h"

namespace holdfast {

/// A fixed-width table, one row per load case, then the worst case and the verdict.
std::string AnalysisTable(const Instance& instance, const std::vector<CaseResult>& results);

}  // namespace holdfast
