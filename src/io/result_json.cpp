#include "holdfast/io/result_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace holdfast {
namespace {

using nlohmann::json;

// JSON has no infinity: a non-finite number becomes null.
json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Point(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json CaseToJson(const CaseResult& r) {
  json c;
  c["name"] = r.name;
  json w = json::array();
  for (double v : r.wrench.ToArray()) w.push_back(v);
  c["wrench"] = w;
  c["p0"] = r.field.p0;
  c["a"] = r.field.a;
  c["b"] = r.field.b;
  c["p_min"] = r.p_min.value;
  c["p_min_point"] = Point(r.p_min.point);
  c["vl_min"] = Number(r.detachment.vl_min);
  if (!std::isfinite(r.detachment.vl_min)) c["vl_min_infinite"] = true;
  c["lifts_first"] = {{"cup", r.detachment.cup}, {"point", Point(r.detachment.point)}};
  if (std::isfinite(r.detachment.vl_max)) c["vl_max"] = r.detachment.vl_max;
  c["f_min"] = r.friction.ok() ? json(r.friction.f_min) : json(nullptr);
  c["K"] = r.friction.has_k() ? Point(r.friction.k) : json(nullptr);
  c["slip"] = {{"status", std::string(ToString(r.friction.status))},
               {"message", r.friction.message},
               {"sense", r.friction.sense},
               {"translation", r.friction.translation},
               {"twist", json::array({r.friction.twist.x(), r.friction.twist.y(), r.friction.twist.z()})},
               {"residual", r.friction.residual},
               {"iterations", r.friction.iterations}};
  json corners = json::array();
  for (const auto& k : r.corners)
    corners.push_back({{"cup", k.cup}, {"point", Point(k.point)}, {"p", k.p}});
  c["corners"] = corners;
  c["detaches"] = r.detaches;
  c["slips"] = r.slips;
  c["holds"] = r.holds();
  return c;
}

}  // namespace

std::string AnalysisToJson(const Instance& inst, const std::vector<CaseResult>& results) {
  json doc;
  doc["instance"] = inst.name;
  doc["units"] = {{"length", "m"}, {"force", "N"}, {"line_pressure", "N/m"}};
  doc["vacuum_level"] = inst.hold.vacuum_level;
  doc["p_atm"] = inst.p_atm;
  doc["friction"] = inst.hold.friction ? json(*inst.hold.friction) : json(nullptr);
  doc["safety"] = {{"detach", inst.hold.safety_detach}, {"slip", inst.hold.safety_slip}};
  json cases = json::array();
  bool holds = true;
  for (const auto& r : results) {
    cases.push_back(CaseToJson(r));
    holds = holds && r.holds();
  }
  doc["load_cases"] = cases;
  const WorstCase w = FindWorst(results);
  doc["worst"] = {{"vl_min", Number(w.vl_min)},
                  {"vl_min_case", w.vl_min_case},
                  {"f_min", w.f_min ? json(*w.f_min) : json(nullptr)},
                  {"f_min_case", w.f_min_case}};
  doc["holds"] = holds;
  return doc.dump(2);
}

}  // namespace holdfast
