#include "holdfast/model/evaluate.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace holdfast {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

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

bool EvaluateOptions::IsValid(std::string* why) const {
  if (!friction.IsValid(why)) return false;
  if (!(vl_search_max > 0.0 && std::isfinite(vl_search_max))) {
    if (why) *why = "vl_search_max must be a positive number";
    return false;
  }
  if (threads < 0) {
    if (why) *why = "threads must be >= 0";
    return false;
  }
  return true;
}

std::string CaseResult::failure() const {
  if (!(friction.ok() || friction.status == FrictionStatus::kLipsUnloaded))
    return friction.message;
  if (needed.slip && needed.slip->status == SlipVacuumStatus::kFailed)
    return "vacuum against slip: " + needed.slip->message;
  return {};
}

CaseResult EvaluateCase(const Gripper& gripper, const LoadCase& load, const HoldCriteria& hold,
                        const EvaluateOptions& options) {
  CaseResult r;
  r.name = load.name;
  r.wrench = load.wrench;
  r.field = gripper.Solve(load.wrench, hold.vacuum_level);
  r.p_min = MinimumPressure(gripper, r.field);
  r.detachment = MinimumVacuum(gripper, load.wrench);
  const auto& cups = gripper.cups();
  for (int i = 0; i < static_cast<int>(cups.size()); ++i) {
    for (const auto& v : cups[i].lip.Vertices())
      r.corners.push_back({i, v, r.field.At(v, cups[i].stiffness)});
    r.cups.push_back({gripper.VacuumForce(i, hold.vacuum_level),
                      gripper.CupLineLoad(i, r.field),
                      MinimumPressureOnCup(gripper, i, r.field)});
  }
  r.friction = SolveFriction(gripper, r.field, load.wrench, options.friction);
  r.detaches = !(hold.safety_detach * r.detachment.vl_min <= hold.vacuum_level) ||
               hold.vacuum_level > r.detachment.vl_max ||
               r.friction.status == FrictionStatus::kLipsUnloaded;
  r.slips = hold.friction.has_value() && r.friction.ok() &&
            hold.safety_slip * r.friction.f_min > *hold.friction;

  const double vl_min = r.detachment.vl_min;
  r.detach_factor = vl_min > 0.0 ? hold.vacuum_level / vl_min : kInf;
  if (hold.friction && r.friction.ok())
    r.slip_factor = r.friction.f_min > 0.0 ? *hold.friction / r.friction.f_min : kInf;

  // The vacuum needed: S_detach vl_min against detachment, and against slip the level at which
  // S_slip f_min = mu (MODEL.md "Layout optimisation", hold objective).
  VacuumNeeded& need = r.needed;
  need.detach = hold.safety_detach * vl_min;
  need.required = need.detach;
  need.governs = "detach";
  if (hold.friction && options.vacuum_needed) {
    const double lo = std::max(vl_min, 0.0);
    const double hi = std::min(r.detachment.vl_max, options.vl_search_max);
    if (!std::isfinite(vl_min) || lo > hi) {
      SlipVacuum none;
      none.status = SlipVacuumStatus::kUnreachable;
      none.vl = kInf;
      none.message = "no vacuum level keeps every lip pressed";
      need.slip = none;
    } else {
      need.slip = VacuumAgainstSlip(gripper, load.wrench, *hold.friction / hold.safety_slip, lo,
                                    hi, options.friction);
    }
    if (need.slip->vl > need.required) {
      need.required = need.slip->vl;
      need.governs = "slip";
    }
  }
  return r;
}

std::vector<CaseResult> EvaluateCases(const Gripper& gripper, const std::vector<LoadCase>& loads,
                                      const HoldCriteria& hold, const EvaluateOptions& options) {
  std::vector<CaseResult> results(loads.size());
  const int n = static_cast<int>(loads.size());
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  // Each case is independent and written to its own slot: the results do not depend on the
  // thread count or the schedule.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1 && n > 1)
  for (int i = 0; i < n; ++i) results[i] = EvaluateCase(gripper, loads[i], hold, options);
  return results;
}

WorstCase FindWorst(const std::vector<CaseResult>& results) {
  WorstCase w;
  bool first = true;
  for (const auto& r : results) {
    if (first || r.detachment.vl_min > w.vl_min) {
      w.vl_min = r.detachment.vl_min;
      w.vl_min_case = r.name;
    }
    if (first || r.needed.required > w.vl_required) {
      w.vl_required = r.needed.required;
      w.vl_required_case = r.name;
      w.governs = r.needed.governs;
    }
    first = false;
    if (r.friction.ok() && (!w.f_min || r.friction.f_min > *w.f_min)) {
      w.f_min = r.friction.f_min;
      w.f_min_case = r.name;
    }
  }
  return w;
}

}  // namespace holdfast
