#pragma once
/// @file
/// A lost cup (docs/model.md "A lost cup"): the gripper with one cup (or one circuit) gone. A cup
/// that tears, leaks or loses its circuit carries no lip pressure and pulls no vacuum; the others,
/// on their own valves, keep the operating level and share the whole load. With
/// HoldCriteria::redundancy = 1 a design holds only if it holds with each cup lost in turn.

#include <string>
#include <vector>

#include "holdfast/model/cup.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/load_case.h"

namespace holdfast {

/// The cups lost together: one cup, or every cup of one named circuit (Cup::circuit).
struct CupLoss {
  std::vector<int> lost;  ///< indices into the gripper's cups, ascending
  /// "cup 2 'flat-40-3'" (its index and name) or "circuit 'B' (cups 1, 3)", for messages.
  std::string name;
};

/// Each loss in turn, ordered by its first cup: a cup without a circuit alone, the cups of a
/// named circuit together.
std::vector<CupLoss> CupLosses(const std::vector<Cup>& cups);

/// `cups` without the lost ones, in their order.
std::vector<Cup> RemainingCups(const std::vector<Cup>& cups, const CupLoss& loss);

/// The load cases evaluated on the cups that remain after one loss.
struct LossResult {
  CupLoss loss;
  /// No gripper remains (no cups, or lips that determine no pressure): nothing holds.
  bool degenerate = false;
  std::string message;              ///< why, when degenerate
  std::vector<CaseResult> results;  ///< per load case, empty when degenerate
  WorstCase worst;                  ///< FindWorst(results), default when degenerate
  /// Every case holds at the operating level.
  [[nodiscard]] bool holds() const;
  /// No K solve failed.
  [[nodiscard]] bool solved() const;
};

/// Every single-cup loss of `cups` evaluated (EvaluateCases on each remaining gripper), in the
/// order of CupLosses.
std::vector<LossResult> EvaluateLosses(const std::vector<Cup>& cups, double p_atm,
                                       const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                                       const EvaluateOptions& options = {});

/// The most vacuum any loss needs: the largest WorstCase::vl_required, +infinity when some loss
/// is degenerate, has no common level or a failed K solve; -infinity for no losses.
double LossVacuumRequired(const std::vector<LossResult>& losses);

/// The loss that needs the most vacuum: a degenerate one first, else the largest
/// WorstCase::vl_required (a loss with no common level counts as +infinity); -1 for none.
int WorstLoss(const std::vector<LossResult>& losses);

}  // namespace holdfast
