#include "holdfast/io/verdict.h"

#include <cmath>
#include <numbers>

#include "holdfast/geometry/placement_region.h"
#include "io/format_number.h"

namespace holdfast {
namespace {

using detail::Fmt;

std::string Percent(double vl) { return Fmt("%.1f %%", 100.0 * vl); }

// The level a case needs; a NaN (a failed search) counts as the worst.
double Needs(const CaseResult& r) {
  return std::isnan(r.needed.required) ? INFINITY : r.needed.required;
}

std::string SafetyNote(double factor) {
  return factor > 1.0 ? Fmt(" with the safety factor %g", factor) : std::string();
}

std::string DetachReason(const CaseResult& r, const HoldCriteria& hold,
                         std::optional<double> vacuum_max) {
  const std::string name = "load case '" + r.name + "'";
  const double vl_min = r.detachment.vl_min;
  if (!std::isfinite(vl_min) || !r.detachment.possible())
    return "no vacuum holds " + name +
           ": the load lifts a lip off the part whatever the vacuum level (move the cups under "
           "the load or reduce it)";
  const double need = hold.safety_detach * vl_min;
  if (need > 1.0)
    return "no vacuum holds " + name + ": against detachment it needs " + Percent(need) +
           " vacuum" + SafetyNote(hold.safety_detach) +
           ", more than a perfect vacuum (100 %); use more or larger cups, or reduce the load";
  std::string s = name + " detaches: it needs " + Percent(need) + " vacuum" +
                  SafetyNote(hold.safety_detach) + ", more than vacuum.level " +
                  Percent(hold.vacuum_level);
  if (vacuum_max && need <= *vacuum_max)
    s += " (the generator's vacuum.max of " + Percent(*vacuum_max) + " would do)";
  return s;
}

std::string SlipReason(const CaseResult& r, const HoldCriteria& hold,
                       std::optional<double> vacuum_max) {
  const std::string name = "load case '" + r.name + "'";
  const double mu = hold.friction.value_or(0.0);
  const std::string needs_f = Fmt("%.3g", hold.safety_slip * r.friction.f_min);
  std::string s = name + " slips: it needs friction " + needs_f + SafetyNote(hold.safety_slip) +
                  " at vacuum.level " + Percent(hold.vacuum_level) + " but part.friction is " +
                  Fmt("%g", mu);
  if (!r.needed.slip) return s;
  const double vl = r.needed.slip->vl;
  if (!std::isfinite(vl)) return s + ", and no vacuum level lowers the need that far";
  if (vl > 1.0)
    return s + "; no vacuum holds it: it would take " + Percent(vl) +
           ", more than a perfect vacuum (100 %)";
  s += "; it would hold at " + Percent(vl) + " vacuum";
  if (vacuum_max && vl <= *vacuum_max)
    s += " (the generator's vacuum.max of " + Percent(*vacuum_max) + " would do)";
  return s;
}

}  // namespace

std::string DoesNotHoldReason(const std::vector<CaseResult>& results, const HoldCriteria& hold,
                              std::optional<double> vacuum_max) {
  const CaseResult* worst = nullptr;
  std::size_t failing = 0;
  for (const auto& r : results) {
    if (r.holds()) continue;
    ++failing;
    if (!worst || Needs(r) > Needs(*worst)) worst = &r;
  }
  if (!worst) return {};
  const CaseResult& r = *worst;
  std::string s;
  if (r.detaches || !r.detachment.possible() || !std::isfinite(r.detachment.vl_min))
    s = DetachReason(r, hold, vacuum_max);
  else if (r.slips)
    s = SlipReason(r, hold, vacuum_max);
  else
    s = "load case '" + r.name + "' does not hold: " + r.friction.message;
  if (failing > 1)
    s += " (" + std::to_string(failing) + " of " + std::to_string(results.size()) +
         " load cases do not hold)";
  return s;
}

std::string NoLayoutReason(const Face& face, const Cup& cup, const LayoutRunOptions& options,
                           const LayoutRun& run) {
  (void)face;
  const int n = options.count;
  const double radius = FootprintBoundingRadius(cup);
  std::string s = "no place found for " + std::to_string(n) + (n == 1 ? " cup" : " cups") +
                  " of " + Fmt("%.4g", 2000.0 * radius) + " mm across on the face with margin " +
                  Fmt("%.4g", 1000.0 * options.margin) + " mm and gap " +
                  Fmt("%.4g", 1000.0 * options.gap) + " mm";
  // "Cannot fit" only with a proof (RunLayout's `proof`, or no position for one cup at all);
  // otherwise what was searched.
  if (!run.proof.empty()) return s + ": they cannot fit, " + run.proof;
  if (run.region.empty())
    return s + ": no position of one cup was found that keeps the margin, within " +
           Fmt("%.3g", 1000.0 * run.region.polygon_excess) + " mm (" + run.message + ")";
  const SearchStats& st = run.stats;
  s += "; the search found none, which is not a proof that none exists (" +
       std::to_string(st.starts) + " starts, " + std::to_string(st.packings) +
       " packings of the whole region";
  if (st.packings == 0)
    s += "; the packer placed at most " + std::to_string(st.most_placed) + " of " +
         std::to_string(n);
  if (st.largest_placed > 0.0)
    s += "; it placed all " + std::to_string(n) + " with lips up to " +
         Fmt("%.3g", 1000.0 * st.largest_placed) + " mm across (this one is " +
         Fmt("%.3g", 2000.0 * cup.lip.Radius()) + " mm)";
  s += "); use fewer or smaller cups, or a smaller margin or gap";
  if (!run.message.empty()) s += " (optimiser: " + run.message + ")";
  return s;
}

}  // namespace holdfast
