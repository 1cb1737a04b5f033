#pragma once
/// @file
/// The `analyze --json` document of docs/outputs.md.

#include <string>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/model/cup_loss.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/sizing_rule.h"

namespace holdfast {

/// One JSON document: {"instance", "load_cases": [...], "worst": {...}, "holds", ...}, with per
/// case the per-cup vacuum force and minimum pressure, the vacuum needed and the safety
/// achieved, and with `rules` the sizing-rule comparison. Non-finite numbers (vl_min when no
/// vacuum holds) are written as null, with "vl_min_infinite": true. With `losses` (safety.
/// redundancy 1), "lost_cup": per cup lost, the vacuum then needed and whether it holds, and
/// "lost_cup_worst"; "holds" then also needs every loss to hold.
std::string AnalysisToJson(const Instance& instance, const std::vector<CaseResult>& results,
                           const SizingComparison* rules = nullptr,
                           const std::vector<LossResult>* losses = nullptr);

/// The "lost_cup" array of AnalysisToJson as text (one JSON array), for layout.json's search.
std::string LossesToJson(const std::vector<LossResult>& losses);

}  // namespace holdfast
