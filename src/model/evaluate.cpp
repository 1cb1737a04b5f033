#include "holdfast/model/evaluate.h"

#include <cmath>

namespace holdfast {

bool HoldCriteria::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(vacuum_level >= 0.0 && vacuum_level <= 1.0)) return fail("vacuum level must be in [0, 1]");
  if (friction && !(std::isfinite(*friction) && *friction >= 0.0))
    return fail("friction must be a non-negative number");
  if (!(std::isfinite(safety_detach) && safety_detach >= 1.0))
    return fail("safety.detach must be a number >= 1");
  if (!(std::isfinite(safety_slip) && safety_slip >= 1.0))
    return fail("safety.slip must be a number >= 1");
  return true;
}

CaseResult EvaluateCase(const Gripper& gripper, const LoadCase& load, const HoldCriteria& hold,
                        const FrictionOptions& options) {
  CaseResult r;
  r.name = load.name;
  r.wrench = load.wrench;
  r.field = gripper.Solve(load.wrench, hold.vacuum_level);
  r.p_min = MinimumPressure(gripper, r.field);
  r.detachment = MinimumVacuum(gripper, load.wrench);
  const auto& cups = gripper.cups();
  for (int i = 0; i < static_cast<int>(cups.size()); ++i)
    for (const auto& v : cups[i].lip.Vertices())
      r.corners.push_back({i, v, r.field.At(v, cups[i].stiffness)});
  r.friction = SolveFriction(gripper, r.field, load.wrench, options);
  r.detaches = !(hold.safety_detach * r.detachment.vl_min <= hold.vacuum_level) ||
               hold.vacuum_level > r.detachment.vl_max ||
               r.friction.status == FrictionStatus::kLipsUnloaded;
  r.slips = hold.friction.has_value() && r.friction.ok() &&
            hold.safety_slip * r.friction.f_min > *hold.friction;
  return r;
}

WorstCase FindWorst(const std::vector<CaseResult>& results) {
  WorstCase w;
  bool first = true;
  for (const auto& r : results) {
    if (first || r.detachment.vl_min > w.vl_min) {
      w.vl_min = r.detachment.vl_min;
      w.vl_min_case = r.name;
      first = false;
    }
    if (r.friction.ok() && (!w.f_min || r.friction.f_min > *w.f_min)) {
      w.f_min = r.friction.f_min;
      w.f_min_case = r.name;
    }
  }
  return w;
}

}  // namespace holdfast
