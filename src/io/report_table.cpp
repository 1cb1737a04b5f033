#include "holdfast/io/report_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "holdfast/io/verdict.h"
#include "io/report_words.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

std::string Percent(double vl) {
  if (std::isinf(vl)) {
    return vl > 0 ? "never" : "-inf";
  }
  return text::Fixed(100.0 * vl, 2);
}

// A level of the table's columns: "none" when negative (no vacuum needed: the note says why).
std::string Level(double vl) { return vl < 0.0 ? "none" : Percent(vl); }

// Rounds to the printed tenth so that a rounding residue such as -1e-13 prints as 0.0, not -0.0.
double Tenth(double v) {
  const double r = std::round(v * 10.0) / 10.0;
  return r == 0.0 ? 0.0 : r;
}

// The cups' share of the case that needs the most vacuum.
void CupsOfCase(const Instance& inst, const CaseResult* r, std::ostringstream& os) {
  if (!r || r->cups.size() < 2) {
    return;
  }
  os << "cups in case " << r->name << " (at vacuum level "
     << text::Fixed(100 * inst.hold.vacuum_level, 1) << " %):\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %4s %-16s %12s %12s %12s %22s\n", "cup", "name", "F_V N",
                "line load N", "p_min N/m", "at (x, y) m");
  os << line;
  for (std::size_t i = 0; i < r->cups.size(); ++i) {
    const CupResult& u = r->cups[i];
    char at[64];
    std::snprintf(at, sizeof at, "(%.4f, %.4f)", u.p_min.point.x(), u.p_min.point.y());
    std::snprintf(
        line, sizeof line, "  %4zu %-16s %12.1f %12.1f %12.1f %22s%s\n", i,
        inst.cups[i].name.substr(0, 16).c_str(), u.vacuum_force, u.line_load, Tenth(u.p_min.value),
        at,
        static_cast<int>(i) == r->detachment.cup
            ? "  lifts first"
            : (static_cast<int>(i) == r->detachment.upper_cup ? "  lifted by vacuum" : ""));
    os << line;
  }
}

// The vacuum needed with the safety factors, the most vacuum that still holds, and the margins
// to the operating and best levels on both sides.
void Needed(const Instance& inst, const std::vector<CaseResult>& results, const WorstCase& w,
            std::ostringstream& os) {
  if (w.vl_required < 0.0) {
    os << "vacuum needed none (" << kPressedOn << "; ";
  } else {
    os << "vacuum needed " << Percent(w.vl_required) << " % (";
  }
  os << w.governs << ", case " << w.vl_required_case << ", safety detach "
     << inst.hold.safety_detach;
  if (inst.hold.friction) {
    os << ", slip " << inst.hold.safety_slip;
  }
  os << ")";
  if (std::isfinite(w.vl_upper)) {
    os << "; holds up to " << Percent(w.vl_upper) << " % (" << w.governs_upper << ", case "
       << w.vl_upper_case << ")";
  }
  os << "\n";
  if (!w.common_level()) {
    os << NoCommonLevelReason(results, inst.hold) << "\n";
  } else {
    // Positive margins are safe on both sides.
    auto margins = [&](const char* what, double level) {
      os << what << " " << text::Fixed(100 * level, 2) << " %: margin "
         << Percent(level - w.vl_required) << " points";
      if (std::isfinite(w.vl_upper)) {
        os << " over the need and " << Percent(w.vl_upper - level)
           << " points under the upper bound";
      }
    };
    margins("operating level", inst.hold.vacuum_level);
    if (inst.vacuum_max) {
      os << "; ";
      margins("generator best", *inst.vacuum_max);
    }
    os << "\n";
  }
  if (!inst.hold.friction) {
    os << "(no part.friction given: slip is not checked)\n";
  }
}

void Rules(const Instance& inst, const SizingComparison& s, std::ostringstream& os) {
  os << "simple sizing rules (holding force m (g + a) S, / mu for a vertical lift) beside the "
        "model:\n";
  os << "  m (g + a) = " << text::Fixed(s.load_force, 1) << " N (largest load force, case "
     << s.load_case << "); cups' vacuum force at " << text::Fixed(100 * inst.hold.vacuum_level, 1)
     << " %: " << text::Fixed(s.vacuum_force, 1) << " N\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-11s %4s %12s %10s %11s  %s\n", "rule", "S", "force N",
                "vl rule %", "rule says", "the model at the rule's vl");
  os << line;
  for (const auto& r : s.rules) {
    // Appended piece by piece: GCC 12 raises a false -Wrestrict on a chain of + (bug 105329).
    std::string model = "holds";
    if (!r.model_common) {
      model = "DROPS: no single level holds every case";
    } else if (r.model_too_much && r.vl_rule >= r.model_needs) {
      model = "DROPS: too much vacuum in ";
      model += r.model_upper_case;
      model += " (holds up to ";
      model += Percent(r.model_allows);
      model += " %)";
    } else if (!r.model_holds) {
      model = "DROPS: ";
      model += r.model_governs == "slip" ? "slips" : "detaches";
      model += " in ";
      model += r.model_case;
      model += " (needs ";
      model += Percent(r.model_needs);
      model += " %)";
    }
    std::snprintf(line, sizeof line, "  %-11s %4.1f %12.1f %10s %11s  %s\n", r.rule.c_str(),
                  r.safety, r.holding_force, Percent(r.vl_rule).c_str(),
                  r.rule_holds ? "holds" : "too weak", model.c_str());
    os << line;
  }
  auto need = [](double vl) { return vl < 0.0 ? std::string("none") : Percent(vl) + " %"; };
  os << "  the model: " << need(s.vl_model_nominal) << " with no safety factor (case "
     << s.nominal_case << "), " << need(s.vl_model_required) << " with the safety factors (case "
     << s.required_case << ")\n";
}

// Each cup lost in turn: what the rest needs, in which case, and whether it holds at the level.
void Losses(const Instance& inst, const std::vector<LossResult>& losses, std::ostream& os) {
  os << "with one cup lost (safety.redundancy 1), at vacuum level "
     << Percent(inst.hold.vacuum_level) << " %:\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-28s %9s %-16s %-8s %5s\n", "lost", "need %", "case",
                "governs", "holds");
  os << line;
  for (const LossResult& l : losses) {
    std::string need = "-", where = "-", governs = "-";
    if (l.degenerate) {
      governs = l.message;
    } else if (l.worst.common_level()) {
      need = Level(l.worst.vl_required);
      where = l.worst.vl_required_case;
      governs = l.worst.governs;
    } else {
      need = "none";
      where = l.worst.vl_required_case;
      governs = "no level holds every case";
    }
    std::snprintf(line, sizeof line, "  %-28s %9s %-16s %-8s %5s\n", l.loss.name.c_str(),
                  need.c_str(), where.c_str(), governs.c_str(), l.holds() ? "yes" : "NO");
    os << line;
  }
  const int worst = WorstLoss(losses);
  if (worst >= 0) {
    os << "  worst loss: " << losses[worst].loss.name << "\n";
  }
}

}  // namespace

std::string AnalysisTable(const Instance& inst, const std::vector<CaseResult>& results,
                          const SizingComparison* rules, bool every_case_cups,
                          const std::vector<LossResult>* losses) {
  std::ostringstream os;
  os << "instance " << inst.name << ": " << inst.cups.size() << " cup(s), vacuum level "
     << text::Fixed(100 * inst.hold.vacuum_level, 1) << " %, p_atm " << inst.p_atm << " Pa";
  if (inst.hold.friction) {
    os << ", friction " << *inst.hold.friction;
  }
  if (inst.hold.safety_detach != 1.0 || inst.hold.safety_slip != 1.0) {
    os << ", safety detach " << inst.hold.safety_detach << " slip " << inst.hold.safety_slip;
  }
  os << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %9s %9s %9s %10s %11s %11s %10s %8s %10s %10s %5s  %s\n",
                "case", "vl_min %", "need %", "upto %", "p0 N/m", "a N/m2", "b N/m2", "p_min N/m",
                "f_min", "x_K m", "y_K m", "holds", "note");
  os << line;
  for (const auto& r : results) {
    const std::string f = r.friction.ok() ? text::Fixed(r.friction.f_min, 4) : "-";
    std::string xk = "-", yk = "-", note;
    if (detail::PureTranslation(r.friction, inst.cups)) {
      xk = yk = "inf";
      note = detail::kPureTranslation;
    } else if (r.friction.has_k()) {
      xk = text::Fixed(r.friction.k.x(), 4);
      yk = text::Fixed(r.friction.k.y(), 4);
    } else if (r.friction.status == FrictionStatus::kNoTangentialLoad) {
      note = "no tangential load";
    }
    if (r.needed.single_level) {
      note = "holds only at one level";
    } else if (!r.needed.open()) {
      note = "no level holds";
    } else if (r.detaches && inst.hold.vacuum_level > r.detachment.vl_max) {
      note = "too much vacuum";
    } else if (r.detaches) {
      note = "detaches";
    } else if (r.slips) {
      note = "slips";
    } else if (r.detachment.vl_min < 0.0) {
      std::string pressed(kPressedOn);
      if (!note.empty()) {
        pressed += "; ";
        pressed += note;
      }
      note = pressed;
    }
    if (!r.solved()) {
      note = r.failure();
    }
    const std::string upto = std::isinf(r.needed.upper) ? "-" : Percent(r.needed.upper);
    std::snprintf(
        line, sizeof line, "%-16s %9s %9s %9s %10.1f %11.1f %11.1f %10.1f %8s %10s %10s %5s  %s\n",
        r.name.c_str(), Level(r.detachment.vl_min).c_str(), Level(r.needed.required).c_str(),
        upto.c_str(), Tenth(r.field.p0), Tenth(r.field.a), Tenth(r.field.b), Tenth(r.p_min.value),
        f.c_str(), xk.c_str(), yk.c_str(), r.holds() ? "yes" : "NO", note.c_str());
    os << line;
  }
  const WorstCase w = FindWorst(results);
  if (w.vl_min < 0.0) {
    os << "worst vl_min none at " << w.vl_min_case << ": every case " << kPressedOn;
  } else {
    os << "worst vl_min " << Percent(w.vl_min) << " % at " << w.vl_min_case;
  }
  if (w.f_min) {
    os << "; worst f_min " << text::Fixed(*w.f_min, 4) << " at " << w.f_min_case;
  }
  os << "\n";
  for (const auto& r : results) {
    if (every_case_cups || r.name == w.vl_required_case) {
      CupsOfCase(inst, &r, os);
    }
  }
  Needed(inst, results, w, os);
  if (rules) {
    Rules(inst, *rules, os);
  }
  if (losses) {
    Losses(inst, *losses, os);
  }
  bool holds = true;
  for (const auto& r : results) {
    holds = holds && r.holds();
  }
  const bool holds_lost =
      losses == nullptr ||
      std::all_of(losses->begin(), losses->end(), [](const LossResult& l) { return l.holds(); });
  if (!holds) {
    os << "the design does NOT hold in every load case\n";
  } else if (!holds_lost) {
    os << "the design holds in every load case, but NOT with every one cup lost\n";
  } else {
    os << (losses ? "the design holds in every load case, with any one cup lost too\n"
                  : "the design holds in every load case\n");
  }
  return os.str();
}

}  // namespace holdfast
