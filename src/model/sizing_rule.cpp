#include "holdfast/model/sizing_rule.h"

#include <cmath>

namespace holdfast {

bool SizingRuleOptions::IsValid(std::string* why) const {
  for (double s : safety) {
    if (!(std::isfinite(s) && s >= 1.0)) {
      if (why) {
        *why = "every rule safety factor must be a number >= 1";
      }
      return false;
    }
  }
  return true;
}

SizingComparison CompareSizingRules(const Gripper& gripper, const std::vector<LoadCase>& loads,
                                    const std::vector<CaseResult>& results,
                                    const HoldCriteria& hold, const EvaluateOptions& options,
                                    const SizingRuleOptions& rules) {
  std::string why;
  if (!rules.IsValid(&why)) {
    throw std::invalid_argument("SizingRuleOptions: " + why);
  }
  SizingComparison out;
  for (const auto& load : loads) {
    const double f = load.wrench.force.norm();
    if (out.load_case.empty() || f > out.load_force * (1.0 + 1e-12)) {
      out.load_force = f;
      out.load_case = load.name;
    }
  }
  out.vacuum_force = gripper.TotalVacuumForce(hold.vacuum_level);
  const double force_per_level = gripper.TotalVacuumForce(1.0);  // N per unit vl

  // The nominal need: the cases with safety factors 1 and the vacuum against slip solved. When
  // `results` were evaluated exactly so, they are the nominal cases already.
  const bool slip_needed = hold.friction.has_value();
  const bool results_are_nominal = hold.safety_detach == 1.0 && hold.safety_slip == 1.0 &&
                                   (options.vacuum_needed || !slip_needed);
  WorstCase need;
  if (results_are_nominal) {
    need = FindWorst(results);
  } else {
    HoldCriteria nominal = hold;
    nominal.safety_detach = 1.0;
    nominal.safety_slip = 1.0;
    EvaluateOptions nominal_options = options;
    nominal_options.vacuum_needed = slip_needed;
    need = FindWorst(EvaluateCases(gripper, loads, nominal, nominal_options));
  }
  out.vl_model_nominal = need.vl_required;
  out.nominal_case = need.vl_required_case;
  const WorstCase req = FindWorst(results);
  out.vl_model_required = req.vl_required;
  out.required_case = req.vl_required_case;

  auto add = [&](const char* rule, double s, double force) {
    RuleCheck c;
    c.rule = rule;
    c.safety = s;
    c.holding_force = force;
    c.vl_rule = force / force_per_level;
    c.rule_holds = out.vacuum_force >= force;
    c.model_common = need.common_level();
    c.model_too_much = c.vl_rule > need.vl_upper;
    c.model_allows = need.vl_upper;
    c.model_upper_case = need.vl_upper_case;
    c.model_holds = c.model_common && c.vl_rule >= need.vl_required && !c.model_too_much;
    c.model_case = need.vl_required_case;
    c.model_needs = need.vl_required;
    c.model_governs = need.governs;
    out.rules.push_back(c);
  };
  for (double s : rules.safety) {
    add("horizontal", s, out.load_force * s);
  }
  if (hold.friction && *hold.friction > 0.0) {
    for (double s : rules.safety) {
      add("vertical", s, out.load_force * s / *hold.friction);
    }
  }
  return out;
}

}  // namespace holdfast
