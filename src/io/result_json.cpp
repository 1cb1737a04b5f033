#include "holdfast/io/result_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "holdfast/io/verdict.h"

namespace holdfast {
namespace {

using nlohmann::json;

// JSON has no infinity: a non-finite number becomes null.
json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Point(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json NeededToJson(const VacuumNeeded& n) {
  json j;
  j["detach"] = Number(n.detach);
  if (n.slip) {
    j["slip"] = Number(n.slip->vl);
    j["slip_status"] = std::string(ToString(n.slip->status));
    if (!n.slip->message.empty()) {
      j["slip_message"] = n.slip->message;
    }
  } else {
    j["slip"] = nullptr;
  }
  j["required"] = Number(n.required);
  j["governs"] = n.governs;
  j["detach_upper"] = Number(n.detach_upper);
  if (n.slip_upper) {
    j["slip_upper"] = Number(n.slip_upper->vl);
    j["slip_upper_status"] = std::string(ToString(n.slip_upper->status));
  }
  j["upper"] = Number(n.upper);
  j["governs_upper"] = n.governs_upper.empty() ? json(nullptr) : json(n.governs_upper);
  j["single_level"] = n.single_level;
  j["open"] = n.open();
  return j;
}

json CaseToJson(const CaseResult& r) {
  json c;
  c["name"] = r.name;
  json w = json::array();
  for (double v : r.wrench.ToArray()) {
    w.push_back(v);
  }
  c["wrench"] = w;
  c["p0"] = r.field.p0;
  c["a"] = r.field.a;
  c["b"] = r.field.b;
  c["p_min"] = r.p_min.value;
  c["p_min_point"] = Point(r.p_min.point);
  c["vl_min"] = Number(r.detachment.vl_min);
  if (!std::isfinite(r.detachment.vl_min)) {
    c["vl_min_infinite"] = true;
  }
  c["lifts_first"] = {{"cup", r.detachment.cup}, {"point", Point(r.detachment.point)}};
  if (std::isfinite(r.detachment.vl_max)) {
    c["vl_max"] = r.detachment.vl_max;
    c["lifts_first_above"] = {{"cup", r.detachment.upper_cup},
                              {"point", Point(r.detachment.upper_point)}};
  }
  // The levels that hold the case, with the safety factors: [lower, upper] (upper null when
  // unbounded; both null when no level holds it).
  c["window"] = r.needed.open() ? json::array({Number(r.needed.required), Number(r.needed.upper)})
                                : json(nullptr);
  c["f_min"] = r.friction.ok() ? json(r.friction.f_min) : json(nullptr);
  c["K"] = r.friction.has_k() ? Point(r.friction.k) : json(nullptr);
  c["slip"] = {
      {"status", std::string(ToString(r.friction.status))},
      {"message", r.friction.message},
      {"sense", r.friction.sense},
      {"translation", r.friction.translation},
      {"twist", json::array({r.friction.twist.x(), r.friction.twist.y(), r.friction.twist.z()})},
      {"residual", r.friction.residual},
      {"iterations", r.friction.iterations}};
  json corners = json::array();
  for (const auto& k : r.corners) {
    corners.push_back({{"cup", k.cup}, {"point", Point(k.point)}, {"p", k.p}});
  }
  c["corners"] = corners;
  json cups = json::array();
  for (std::size_t i = 0; i < r.cups.size(); ++i) {
    const CupResult& u = r.cups[i];
    cups.push_back({{"cup", i},
                    {"vacuum_force", u.vacuum_force},
                    {"line_load", u.line_load},
                    {"p_min", u.p_min.value},
                    {"p_min_point", Point(u.p_min.point)}});
  }
  c["cups"] = cups;
  c["vacuum_needed"] = NeededToJson(r.needed);
  c["safety_achieved"] = {{"detach", Number(r.detach_factor)},
                          {"slip", r.slip_factor ? Number(*r.slip_factor) : json(nullptr)}};
  c["detaches"] = r.detaches;
  c["slips"] = r.slips;
  c["holds"] = r.holds();
  return c;
}

json RulesToJson(const SizingComparison& s) {
  json rules = json::array();
  for (const auto& r : s.rules) {
    rules.push_back({{"rule", r.rule},
                     {"safety", r.safety},
                     {"holding_force", r.holding_force},
                     {"vl_rule", Number(r.vl_rule)},
                     {"rule_holds", r.rule_holds},
                     {"model_holds_at_vl_rule", r.model_holds}});
  }
  return {{"load_force", s.load_force},
          {"load_force_case", s.load_case},
          {"vacuum_force", s.vacuum_force},
          {"rules", rules},
          {"model_vl_nominal", Number(s.vl_model_nominal)},
          {"model_vl_nominal_case", s.nominal_case},
          {"model_vl_required", Number(s.vl_model_required)},
          {"model_vl_required_case", s.required_case}};
}

json LossesJson(const std::vector<LossResult>& losses) {
  json out = json::array();
  for (const LossResult& l : losses) {
    const bool common = !l.degenerate && l.worst.common_level();
    json one = {{"lost", l.loss.lost},
                {"name", l.loss.name},
                {"holds", l.holds()},
                {"degenerate", l.degenerate},
                {"vl_required", common ? Number(l.worst.vl_required) : json(nullptr)},
                {"vl_required_case", l.degenerate ? json(nullptr) : json(l.worst.vl_required_case)},
                {"governs", l.degenerate ? json(nullptr) : json(l.worst.governs)},
                {"vl_upper", l.degenerate ? json(nullptr) : Number(l.worst.vl_upper)},
                {"f_min", !l.degenerate && l.worst.f_min ? json(*l.worst.f_min) : json(nullptr)}};
    if (l.degenerate) {
      one["message"] = l.message;
    }
    out.push_back(std::move(one));
  }
  return out;
}

}  // namespace

std::string LossesToJson(const std::vector<LossResult>& losses) {
  return LossesJson(losses).dump();
}

std::string AnalysisToJson(const Instance& inst, const std::vector<CaseResult>& results,
                           const SizingComparison* rules, const std::vector<LossResult>* losses) {
  json doc;
  doc["instance"] = inst.name;
  doc["units"] = {{"length", "m"}, {"force", "N"}, {"line_pressure", "N/m"}};
  doc["vacuum_level"] = inst.hold.vacuum_level;
  doc["vacuum_max"] = inst.vacuum_max ? json(*inst.vacuum_max) : json(nullptr);
  doc["p_atm"] = inst.p_atm;
  doc["friction"] = inst.hold.friction ? json(*inst.hold.friction) : json(nullptr);
  doc["safety"] = {{"detach", inst.hold.safety_detach},
                   {"slip", inst.hold.safety_slip},
                   {"redundancy", inst.hold.redundancy}};
  json cups = json::array();
  for (const auto& c : inst.cups) {
    cups.push_back({{"name", c.name},
                    {"catalog", c.catalog_id.empty() ? json(nullptr) : json(c.catalog_id)},
                    {"shape", std::string(ToString(c.lip.shape()))},
                    {"center", Point(c.lip.center())},
                    {"area", c.lip.Area()},
                    {"stiffness", c.stiffness},
                    {"vacuum_level", c.vacuum_ratio * inst.hold.vacuum_level},
                    {"circuit", c.circuit.empty() ? json(nullptr) : json(c.circuit)}});
  }
  doc["cups"] = cups;
  json cases = json::array();
  bool holds = true;
  for (const auto& r : results) {
    cases.push_back(CaseToJson(r));
    holds = holds && r.holds();
  }
  doc["load_cases"] = cases;
  const WorstCase w = FindWorst(results);
  // vl_required is a level that holds every case (the least), or null when none does; the
  // window is the meet of the cases' windows.
  const bool common = w.common_level();
  doc["worst"] = {
      {"vl_min", Number(w.vl_min)},
      {"vl_min_case", w.vl_min_case},
      {"vl_max", Number(w.vl_max)},
      {"vl_max_case", w.vl_max_case},
      {"f_min", w.f_min ? json(*w.f_min) : json(nullptr)},
      {"f_min_case", w.f_min_case},
      {"vl_required", common ? Number(w.vl_required) : json(nullptr)},
      {"vl_required_case", w.vl_required_case},
      {"governs", w.governs},
      {"vl_lower", Number(w.vl_required)},
      {"vl_upper", Number(w.vl_upper)},
      {"vl_upper_case", w.vl_upper_case},
      {"governs_upper", w.governs_upper.empty() ? json(nullptr) : json(w.governs_upper)},
      {"common_level", common}};
  if (!common) {
    doc["worst"]["no_common_level"] = NoCommonLevelReason(results, inst.hold);
  }
  auto margin = [&](double level) -> json {
    return common ? Number(level - w.vl_required) : json(nullptr);
  };
  auto margin_up = [&](double level) -> json {
    return common ? Number(w.vl_upper - level) : json(nullptr);
  };
  doc["margins"] = {
      {"vacuum_level", margin(inst.hold.vacuum_level)},
      {"vacuum_level_upper", margin_up(inst.hold.vacuum_level)},
      {"vacuum_max", inst.vacuum_max ? margin(*inst.vacuum_max) : json(nullptr)},
      {"vacuum_max_upper", inst.vacuum_max ? margin_up(*inst.vacuum_max) : json(nullptr)}};
  if (rules) {
    doc["sizing_rules"] = RulesToJson(*rules);
  }
  if (losses) {
    doc["lost_cup"] = LossesJson(*losses);
    const int worst = WorstLoss(*losses);
    doc["lost_cup_worst"] = worst < 0 ? json(nullptr) : doc["lost_cup"][worst];
    for (const LossResult& l : *losses) {
      holds = holds && l.holds();
    }
  }
  doc["holds"] = holds;
  return doc.dump(2);
}

}  // namespace holdfast
