#include "holdfast/io/sweep_output.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>

#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/plot.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Shortest text that reads back to the same double ("inf" for vl_min when no vacuum holds);
// an undefined value (NaN) is an empty cell.
std::string Number(double v) { return std::isnan(v) ? std::string() : text::Shortest(v); }

/// What the CSV and the plots know about one result beyond CaseResult: its load case's group
/// and sweep parameter, found in the instance.
struct CaseKey {
  std::string group;
  std::optional<double> parameter;
  std::string parameter_name;  // "angle" where a case of old carries none
  std::string parameter_unit;
};

// "angle (deg)", "acceleration.z (m/s^2)", "waypoint" (an index has no unit).
std::string ParameterText(const CaseKey& key) {
  return key.parameter_unit.empty() ? key.parameter_name
                                    : key.parameter_name + " (" + key.parameter_unit + ")";
}

// The one parameter every case that has one shares, or null (none, or several kinds).
const CaseKey* CommonParameter(const std::vector<CaseKey>& keys) {
  const CaseKey* common = nullptr;
  for (const auto& k : keys) {
    if (!k.parameter) {
      continue;
    }
    if (!common) {
      common = &k;
    } else if (k.parameter_name != common->parameter_name ||
               k.parameter_unit != common->parameter_unit) {
      return nullptr;
    }
  }
  return common;
}

std::vector<CaseKey> FindKeys(const Instance& instance, const std::vector<CaseResult>& results) {
  // Results normally come in the instance's load order; fall back to the name otherwise
  // (a subset, or a caller that reordered them).
  std::unordered_map<std::string, const LoadCase*> by_name;
  for (const auto& l : instance.loads) {
    by_name.emplace(l.name, &l);
  }
  std::vector<CaseKey> keys(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const LoadCase* load = nullptr;
    if (i < instance.loads.size() && instance.loads[i].name == results[i].name) {
      load = &instance.loads[i];
    } else if (auto it = by_name.find(results[i].name); it != by_name.end()) {
      load = it->second;
    }
    if (!load) {
      continue;
    }
    keys[i] = {load->group, load->parameter, load->parameter_name, load->parameter_unit};
    // A swept parameter without a name is the pose angle, the only one there was.
    if (keys[i].parameter && keys[i].parameter_name.empty()) {
      keys[i].parameter_name = "angle";
      keys[i].parameter_unit = "deg";
    }
  }
  return keys;
}

std::string CornerColumn(std::size_t i, int cup) {
  return "p_corner" + std::to_string(i) + "_cup" + std::to_string(cup);
}

std::string CsvText(const std::vector<CaseResult>& results, const std::vector<CaseKey>& keys) {
  const std::vector<CaseResult::Corner> no_corners;
  const auto& corners = results.empty() ? no_corners : results.front().corners;
  // The swept value keeps its column name "parameter" whatever it is; what it is and its unit
  // follow in parameter_name and parameter_unit.
  std::string out =
      "case,group,parameter,parameter_name,parameter_unit"
      ",Fx,Fy,Fz,Tx,Ty,Tz,p0,a,b,p_min,vl_min,f_min,x_K,y_K,sense,holds,vl_required,vl_max,"
      "vl_upper";
  for (std::size_t i = 0; i < corners.size(); ++i) {
    out += ',';
    out += CornerColumn(i, corners[i].cup);
  }
  out += '\n';
  for (std::size_t r = 0; r < results.size(); ++r) {
    const CaseResult& c = results[r];
    const bool has_f = c.friction.ok();
    const bool has_k = c.friction.has_k();
    const CaseKey& key = keys[r];
    std::vector<std::string> row = {csv::Cell(c.name), csv::Cell(key.group),
                                    key.parameter ? Number(*key.parameter) : std::string(),
                                    key.parameter ? csv::Cell(key.parameter_name) : std::string(),
                                    key.parameter ? csv::Cell(key.parameter_unit) : std::string()};
    for (double v : c.wrench.ToArray()) {
      row.push_back(Number(v));
    }
    for (double v : {c.field.p0, c.field.a, c.field.b, c.p_min.value, c.detachment.vl_min,
                     has_f ? c.friction.f_min : kNaN, has_k ? c.friction.k.x() : kNaN,
                     has_k ? c.friction.k.y() : kNaN}) {
      row.push_back(Number(v));
    }
    row.push_back(has_f ? std::to_string(c.friction.sense) : std::string());
    row.push_back(c.holds() ? "true" : "false");
    row.push_back(Number(c.needed.required));
    row.push_back(Number(c.detachment.vl_max));
    row.push_back(Number(c.needed.upper));
    // Corners are the same for every case of one instance; a short list gives empty cells.
    for (std::size_t i = 0; i < corners.size(); ++i) {
      row.push_back(i < c.corners.size() ? Number(c.corners[i].p) : std::string());
    }
    out += csv::Row(row);
  }
  return out;
}

// A lip coordinate for a legend, in mm to 0.1 mm: short, and free of the 1e-17 residues a
// turned lip leaves where a corner lies on an axis.
std::string Millimetres(double v) {
  std::string s = text::Fixed(v * 1e3, 1);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) {
    s.resize(s.size() - 2);
  }
  return s;
}

}  // namespace

std::vector<std::filesystem::path> WriteSweep(const Instance& instance,
                                              const std::vector<CaseResult>& results,
                                              const std::filesystem::path& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    throw std::runtime_error("cannot create output folder '" + out_dir.string() +
                             "': " + (ec ? ec.message() : "not a directory"));
  }

  const std::vector<CaseKey> keys = FindKeys(instance, results);
  std::vector<fs::path> written;

  const fs::path csv = out_dir / "sweep.csv";
  WriteFileAtomically(csv, CsvText(results, keys));
  written.push_back(csv);

  // The x axis: the swept parameter when every case has one and it is the same kind (angle,
  // time, ...), else the case's position.
  bool all_parameters = true;
  bool one_group = true;
  for (const auto& k : keys) {
    all_parameters = all_parameters && k.parameter.has_value();
    one_group = one_group && k.group == keys.front().group;
  }
  const CaseKey* common = CommonParameter(keys);
  const bool by_parameter = all_parameters && common != nullptr;
  std::vector<double> x(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    x[i] = by_parameter ? *keys[i].parameter : static_cast<double>(i);
  }
  std::string x_label = "load case index";
  if (by_parameter) {
    x_label = (one_group && !keys.front().group.empty() ? "'" + keys.front().group + "' "
                                                        : std::string("sweep ")) +
              ParameterText(*common);
  }

  auto series = [&](std::string label, auto value) {
    PlotSeries s;
    s.label = std::move(label);
    s.x = x;
    s.y.reserve(results.size());
    for (const auto& r : results) {
      s.y.push_back(value(r));
    }
    return s;
  };
  // A horizontal reference line across the plotted range (an operating level, a limit).
  auto level = [&](std::string label, double y) {
    PlotSeries s;
    s.label = std::move(label);
    if (!x.empty()) {
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      s.x = {*lo, *hi};
      s.y = {y, y};
    }
    return s;
  };
  const std::string name = instance.name.empty() ? "instance" : instance.name;

  std::vector<std::pair<std::string, PlotSpec>> plots;
  {
    // Fig. 12. +infinity (no level holds) breaks the line rather than squashing the axis.
    PlotSpec p;
    p.title = name + ": minimum vacuum level vl_min";
    p.x_label = x_label;
    p.y_label = "vl_min (% of p_atm)";
    p.series.push_back(
        series("vl_min", [](const CaseResult& r) { return 100.0 * r.detachment.vl_min; }));
    p.series.push_back(level("operating level vl", 100.0 * instance.hold.vacuum_level));
    if (instance.hold.safety_detach != 1.0) {
      p.series.push_back(
          series("S_detach vl_min", [&](const CaseResult& r) { return 100.0 * r.needed.detach; }));
    }
    // The window's upper bound, where the vacuum itself lifts a lip (cups of different
    // stiffness): drawn only where some case has one.
    const bool bounded = std::any_of(results.begin(), results.end(), [](const CaseResult& r) {
      return std::isfinite(r.detachment.vl_max);
    });
    if (bounded) {
      p.series.push_back(series("vl_max (more vacuum lifts a lip)", [](const CaseResult& r) {
        return std::isfinite(r.detachment.vl_max) ? 100.0 * r.detachment.vl_max : kNaN;
      }));
    }
    plots.emplace_back("vl_min", std::move(p));
  }
  {
    // Fig. 13: the pressure at the lip centroid line and at every corner, where the lips lift.
    PlotSpec p;
    p.title = name + ": lip pressures p0, corners, p_min";
    p.x_label = x_label;
    p.y_label = "line pressure (N/m)";
    p.series.push_back(series("p0", [](const CaseResult& r) { return r.field.p0; }));
    const std::vector<CaseResult::Corner> no_corners;
    const auto& corners = results.empty() ? no_corners : results.front().corners;
    // Numbered as in the CSV's p_corner<i>_cup<c>; the cup is named only when there are
    // several, to keep the legend short.
    const bool one_cup = std::all_of(corners.begin(), corners.end(),
                                     [&](const auto& c) { return c.cup == corners[0].cup; });
    for (std::size_t i = 0; i < corners.size(); ++i) {
      std::string label = one_cup ? "" : "cup " + std::to_string(corners[i].cup) + " ";
      label += "corner " + std::to_string(i) + " at (" + Millimetres(corners[i].point.x()) + ", " +
               Millimetres(corners[i].point.y()) + ") mm";
      p.series.push_back(series(label, [i](const CaseResult& r) {
        return i < r.corners.size() ? r.corners[i].p : kNaN;
      }));
    }
    p.series.push_back(series("p_min", [](const CaseResult& r) { return r.p_min.value; }));
    plots.emplace_back("pressure", std::move(p));
  }
  {
    // Fig. 14. K is undefined for a translation or an unloaded lip: gaps in the curves.
    PlotSpec p;
    p.title = name + ": rotation point K";
    p.x_label = x_label;
    p.y_label = "K coordinate (m)";
    p.series.push_back(series(
        "x_K", [](const CaseResult& r) { return r.friction.has_k() ? r.friction.k.x() : kNaN; }));
    p.series.push_back(series(
        "y_K", [](const CaseResult& r) { return r.friction.has_k() ? r.friction.k.y() : kNaN; }));
    plots.emplace_back("k", std::move(p));
  }
  {
    // Fig. 15.
    PlotSpec p;
    p.title = name + ": minimum friction coefficient f_min";
    p.x_label = x_label;
    p.y_label = "f_min (-)";
    p.series.push_back(series(
        "f_min", [](const CaseResult& r) { return r.friction.ok() ? r.friction.f_min : kNaN; }));
    if (instance.hold.friction) {
      p.series.push_back(level("available friction mu", *instance.hold.friction));
    }
    if (instance.hold.safety_slip != 1.0) {
      p.series.push_back(series("S_slip f_min", [&](const CaseResult& r) {
        return r.friction.ok() ? instance.hold.safety_slip * r.friction.f_min : kNaN;
      }));
    }
    plots.emplace_back("f_min", std::move(p));
  }

  for (const auto& [stem, spec] : plots) {
    for (const char* ext : {".svg", ".png"}) {
      const fs::path file = out_dir / (stem + ext);
      WritePlot(spec, file);
      written.push_back(file);
    }
  }
  return written;
}

}  // namespace holdfast
