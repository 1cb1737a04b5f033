#pragma once
/// @file
/// The `analyze --json` document of INTERFACE.md.

#include <string>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/model/evaluate.h"

namespace holdfast {

/// One JSON document: {"instance", "load_cases": [...], "worst": {...}, "holds", ...}.
/// Infinite vl_min (no vacuum holds) is written as null with "vl_min_infinite": true.
std::string AnalysisToJson(const Instance& instance, const std::vector<CaseResult>& results);

}  // namespace holdfast
