#pragma once
/// @file
/// The usual catalogue rules for sizing vacuum cups, beside the model: they ignore the
/// moments of the load, and this shows where that would let the part drop.
///
/// Rules (cup makers' handbooks): the cups' vacuum force must reach the holding force
///   horizontal lift (load normal to the face):   F_H = m (g + a) S
///   vertical lift (load along the face, friction): F_H = m (g + a) S / mu
/// with S = 1.5 to 2. m (g + a) is taken as the largest load force |F| over the load cases (the
/// weight plus the inertia force of the worst acceleration).

#include <string>
#include <vector>

#include "holdfast/model/evaluate.h"

namespace holdfast {

struct SizingRuleOptions {
  std::vector<double> safety = {1.5, 2.0};  ///< the rules' S values to show
  bool IsValid(std::string* why) const;
};

/// One rule at one S.
struct RuleCheck {
  std::string rule;            ///< "horizontal" or "vertical"
  double safety = 0.0;         ///< S
  double holding_force = 0.0;  ///< F_H, N
  double vl_rule = 0.0;        ///< the level whose vacuum force is F_H, fraction of p_atm
  bool rule_holds = false;     ///< the rule's verdict at the operating level
  /// The model at vl_rule without safety factors: false when some case detaches or slips there.
  bool model_holds = false;
  std::string model_case;     ///< the case that needs the most vacuum (model_needs)
  double model_needs = 0.0;   ///< its nominal vacuum need, fraction of p_atm
  std::string model_governs;  ///< "detach" or "slip"
  /// vl_rule is above the most vacuum some case allows (its window's upper bound, model_allows,
  /// in model_upper_case): too much vacuum there. With no level common to the cases, false
  /// and model_holds false.
  bool model_too_much = false;
  double model_allows = 0.0;  ///< that upper bound, fraction of p_atm (+infinity: none)
  std::string model_upper_case;
  bool model_common = true;  ///< some level holds every case (nominally)
};

struct SizingComparison {
  double load_force = 0.0;       ///< m (g + a): the largest |F| over the cases, N
  std::string load_case;         ///< where it occurs
  double vacuum_force = 0.0;     ///< the cups' vacuum force at the operating level, N
  std::vector<RuleCheck> rules;  ///< horizontal for each S, then vertical for each S (with mu)
  /// The model's vacuum need with no safety factor (max over cases of max(vl_min, vl_slip at
  /// f = mu)), and with the instance's safety factors.
  double vl_model_nominal = 0.0;
  std::string nominal_case;
  double vl_model_required = 0.0;
  std::string required_case;
};

/// `results` are the cases evaluated with `hold` (for the required level); the nominal need is
/// evaluated here with safety factors 1 (the same K solves as EvaluateCases, on its threads),
/// or read from `results` when they were evaluated so already.
SizingComparison CompareSizingRules(const Gripper& gripper, const std::vector<LoadCase>& loads,
                                    const std::vector<CaseResult>& results,
                                    const HoldCriteria& hold, const EvaluateOptions& options,
                                    const SizingRuleOptions& rules = {});

}  // namespace holdfast
