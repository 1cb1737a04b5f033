#include "holdfast/io/report_table.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace holdfast {
namespace {

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string Percent(double vl) {
  if (std::isinf(vl)) return vl > 0 ? "never" : "-inf";
  return Fmt("%.2f", 100.0 * vl);
}

// Rounds to the printed tenth so that a rounding residue such as -1e-13 prints as 0.0, not -0.0.
double Tenth(double v) {
  const double r = std::round(v * 10.0) / 10.0;
  return r == 0.0 ? 0.0 : r;
}

}  // namespace

std::string AnalysisTable(const Instance& inst, const std::vector<CaseResult>& results) {
  std::ostringstream os;
  os << "instance " << inst.name << ": " << inst.cups.size() << " cup(s), vacuum level "
     << Fmt("%.1f", 100 * inst.hold.vacuum_level) << " %, p_atm " << inst.p_atm << " Pa";
  if (inst.hold.friction) os << ", friction " << *inst.hold.friction;
  if (inst.hold.safety_detach != 1.0 || inst.hold.safety_slip != 1.0)
    os << ", safety detach " << inst.hold.safety_detach << " slip " << inst.hold.safety_slip;
  os << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-16s %9s %10s %11s %11s %10s %8s %10s %10s %5s  %s\n",
                "case", "vl_min %", "p0 N/m", "a N/m2", "b N/m2", "p_min N/m", "f_min",
                "x_K m", "y_K m", "holds", "note");
  os << line;
  for (const auto& r : results) {
    const std::string f = r.friction.ok() ? Fmt("%.4f", r.friction.f_min) : "-";
    std::string xk = "-", yk = "-", note;
    if (r.friction.has_k()) {
      xk = Fmt("%.4f", r.friction.k.x());
      yk = Fmt("%.4f", r.friction.k.y());
    } else if (r.friction.status == FrictionStatus::kSolved) {
      xk = yk = "inf";
      note = "translation";
    } else if (r.friction.status == FrictionStatus::kNoTangentialLoad) {
      note = "no tangential load";
    }
    if (r.detaches) note = "detaches";
    else if (r.slips) note = "slips";
    if (!r.solved()) note = r.friction.message;
    std::snprintf(line, sizeof line, "%-16s %9s %10.1f %11.1f %11.1f %10.1f %8s %10s %10s %5s  %s\n",
                  r.name.c_str(), Percent(r.detachment.vl_min).c_str(), Tenth(r.field.p0),
                  Tenth(r.field.a), Tenth(r.field.b), Tenth(r.p_min.value), f.c_str(), xk.c_str(), yk.c_str(),
                  r.holds() ? "yes" : "NO", note.c_str());
    os << line;
  }
  const WorstCase w = FindWorst(results);
  os << "worst vl_min " << Percent(w.vl_min) << " % at " << w.vl_min_case;
  if (w.f_min) os << "; worst f_min " << Fmt("%.4f", *w.f_min) << " at " << w.f_min_case;
  os << "\n";
  bool holds = true;
  for (const auto& r : results) holds = holds && r.holds();
  os << (holds ? "the design holds in every load case\n" : "the design does NOT hold in every load case\n");
  return os.str();
}

}  // namespace holdfast
