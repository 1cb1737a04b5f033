#include "holdfast/io/layout_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "holdfast/io/gripper_picture.h"
#include "holdfast/io/layout_dxf.h"
#include "holdfast/io/layout_step.h"
#include "holdfast/io/verdict.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// "+" before a number that has no sign ("+0.0", "-12.5").
std::string Signed(std::string number) { return number[0] == '-' ? number : "+" + number; }

std::string Percent(double vl) { return std::isfinite(vl) ? text::Percent(vl, 2) : "never"; }

// How the layout was searched (LayoutRun::stats): written into layout.json, ignored on input.
Json SearchJson(const LayoutRun& run) {
  const SearchStats& st = run.stats;
  Json conv = Json::array();
  for (const auto& [starts, best] : st.convergence) {
    conv.push_back(
        {{"starts", starts}, {"best_objective", std::isfinite(best) ? Json(best) : Json()}});
  }
  return {{"method", run.search},
          {"starts", st.starts},
          {"packings", st.packings},
          {"packer", st.packing},
          {"feasible_starts", st.feasible},
          {"local_optima", st.local_optima},
          {"local_solves", st.solves},
          {"regrowths", st.regrowths},
          {"best_start", st.best_start},
          {"decided_by", st.decided_by},
          {"convergence", conv},
          {"largest_lip_placed", st.largest_placed > 0 ? Json(st.largest_placed) : Json()},
          {"seconds", st.seconds}};
}

// The search section of report.md.
std::string SearchReport(const LayoutRun& run) {
  const SearchStats& st = run.stats;
  std::ostringstream os;
  os << "## Search\n\n"
     << "- method: " << run.search << "\n"
     << "- packings of the whole region: " << st.packings << " (" << st.packing << ")\n"
     << "- starts: " << st.starts << ", of which " << st.feasible
     << " ended with a layout passing the exact check; " << st.local_optima
     << " distinct local optima\n"
     << "- local solves: " << st.solves << ", of which " << st.regrowths
     << " after a cup's piece was grown again (piece hopping)\n";
  if (!st.best_start.empty()) {
    os << "- chosen: from " << st.best_start << "; decided by " << st.decided_by << "\n";
  }
  os << "- time: " << text::Fixed(st.seconds, 2) << " s\n\n";
  if (!st.convergence.empty()) {
    os << "| starts | best objective |\n| --- | --- |\n";
    for (const auto& [starts, best] : st.convergence) {
      os << "| " << starts << " | "
         << (std::isfinite(best) ? text::Significant(best, 6) : std::string("-")) << " |\n";
    }
    os << "\n";
  }
  return os.str();
}

// The height of a cup's body in layout.step, m. A placeholder until the catalogue gives
// heights: half the footprint's outer size (2 (Lip::Radius() + rim), the outer diameter of a
// round cup), at least 10 mm.
double CupHeight(const Cup& cup) { return std::max(0.010, cup.lip.Radius() + cup.rim); }

// layout.step: the part as thick as part.thickness (1 mm when the instance gives none).
void WriteStep(const fs::path& file, const Instance& inst, const std::vector<Cup>& cups) {
  std::vector<double> heights;
  heights.reserve(cups.size());
  for (const Cup& c : cups) {
    heights.push_back(CupHeight(c));
  }
  LayoutStepOptions options;
  if (inst.part_thickness) {
    options.part_thickness = *inst.part_thickness;
  }
  WriteLayoutStep(file, inst.face ? &*inst.face : nullptr, cups, heights, options);
}

std::string LayoutJson(const Instance& inst, const LayoutRun& run, int type) {
  Json doc = Json::parse(ReadInputFile(inst.source));
  const Json& given = doc["optimize"]["cup"];
  const Json cup = given.is_array() ? given.at(type) : given;
  Json cups = Json::array();
  for (std::size_t i = 0; i < run.cups.size(); ++i) {
    const Cup& c = run.cups[i];
    Json j = cup;
    const Eigen::Vector2d centre = c.lip.center() / inst.length_unit;
    j["center"] = {centre.x(), centre.y()};
    // The optimiser turns the cup about its lip centre from its given angle.
    if (i < run.angles.size() && run.angles[i] != 0.0) {
      j["angle_deg"] = cup.value("angle_deg", 0.0) + run.angles[i] * 180.0 / std::numbers::pi;
    }
    j["name"] = c.name;
    cups.push_back(j);
  }
  doc["cups"] = cups;
  doc["search"] = SearchJson(run);
  return doc.dump(2) + "\n";
}

std::string Report(const Instance& inst, const LayoutRun& run,
                   const std::vector<CaseResult>& results, const LayoutDesign* design) {
  std::ostringstream os;
  const WorstCase w = FindWorst(results);
  os << "# Cup layout: " << inst.name << "\n\n";
  if (!run.ok()) {
    os << "**No layout**: " << run.message << ".\n\n";
  } else if (const std::string why = DoesNotHoldReason(results, inst.hold, inst.vacuum_max);
             !why.empty()) {
    os << "**Does not hold**: " << why << ".\n\n";
  } else {
    os << "**Holds** in every load case.\n\n";
  }
  if (run.ok()) {
    os << "Objective `" << ToString(run.objective)
       << "`: " << text::Significant(run.value.objective, 6) << " (" << run.message << ").\n\n";
  }
  os << "- worst vl_min " << Percent(w.vl_min) << " (" << w.vl_min_case << ")"
     << (w.vl_min < 0.0 ? std::string(": every case ") + kPressedOn : std::string()) << "\n";
  if (w.f_min) {
    os << "- worst f_min " << text::Fixed(*w.f_min, 4) << " (" << w.f_min_case << ")\n";
  }
  os << "- vacuum needed " << Percent(w.vl_required) << " (" << w.governs << ", "
     << w.vl_required_case << ")";
  if (std::isfinite(w.vl_upper)) {
    os << "; most vacuum that holds " << Percent(w.vl_upper) << " (" << w.governs_upper << ", "
       << w.vl_upper_case << ")";
  }
  os << "; operating level " << Percent(inst.hold.vacuum_level);
  if (!w.common_level()) {
    os << "; " << NoCommonLevelReason(results, inst.hold) << "\n";
  } else {
    os << ", margin " << text::Fixed(100 * (inst.hold.vacuum_level - w.vl_required), 2)
       << " points";
    if (std::isfinite(w.vl_upper)) {
      os << " over the need and " << text::Fixed(100 * (w.vl_upper - inst.hold.vacuum_level), 2)
         << " points under the most vacuum";
    }
    os << "\n";
  }
  if (!run.search.empty()) {
    os << "- search: " << run.search << "\n";
  }
  os << "- exact check (CGAL): "
     << (run.check.feasible
             ? "every footprint on the face with the margin, every pair apart by the gap"
             : "FAILS")
     << "; smallest clearance " << text::Fixed(1000 * run.check.worst_clearance, 3) << " mm\n\n";
  if (design && design->tried.size() > 1) {
    os << "## Cup types and counts tried\n\n"
       << design->message << ".\n\n"
       << "| cups | type | layout | objective | vacuum needed | holds |\n"
       << "| --- | --- | --- | --- | --- | --- |\n";
    for (std::size_t i = 0; i < design->tried.size(); ++i) {
      const LayoutCandidate& c = design->tried[i];
      os << "| " << c.count << " | " << c.cup
         << (static_cast<int>(i) == design->chosen ? " (chosen)" : "") << " | "
         << (c.run.ok() ? "found" : "none") << " | "
         << (c.run.ok() ? text::Significant(c.run.value.objective, 6) : std::string("-")) << " | "
         << (c.run.ok() ? Percent(c.vl_required) : std::string("-")) << " | "
         << (c.holds ? "yes" : "no") << " |\n";
    }
    os << "\n";
  }
  os << "## Cups\n\n| cup | x (m) | y (m) | turned (deg) | catalogue |\n"
     << "| --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < run.cups.size(); ++i) {
    const Cup& c = run.cups[i];
    const double angle = i < run.angles.size() ? run.angles[i] * 180.0 / std::numbers::pi : 0.0;
    os << "| " << c.name << " | " << text::Fixed(c.lip.center().x(), 5) << " | "
       << text::Fixed(c.lip.center().y(), 5) << " | " << Signed(text::Fixed(angle, 1)) << " | "
       << (c.catalog_id.empty() ? "-" : c.catalog_id) << " |\n";
  }
  os << "\n## The optimised layout beside hand layouts\n\n"
     << "| layout | feasible | worst vl_min | worst f_min | vacuum needed |\n"
     << "| --- | --- | --- | --- | --- |\n";
  auto row = [&](const std::string& name, bool feasible, const LayoutValue& v) {
    os << "| " << name << " | " << (feasible ? "yes" : "no") << " | "
       << (feasible ? Percent(v.vl_min) : "-") << " | "
       << (feasible && std::isfinite(v.f_min) ? text::Fixed(v.f_min, 4) : "-") << " | "
       << (feasible ? Percent(v.vl_required) : "-") << " |\n";
  };
  row("optimised", run.ok(), run.value);
  for (const auto& h : run.hands) {
    row(h.name, h.feasible, h.value);
  }
  for (const auto& h : run.hands) {
    if (h.feasible && h.value.objective > 0) {
      os << "\nAgainst " << h.name << ": the objective is "
         << text::Fixed(100.0 * (h.value.objective - run.value.objective) / h.value.objective, 1)
         << " % lower.\n";
    }
  }
  os << "\n" << SearchReport(run);
  os << "## Load cases\n\n| case | vl_min | f_min | vacuum needed | holds |\n"
     << "| --- | --- | --- | --- | --- |\n";
  for (const auto& r : results) {
    os << "| " << r.name << " | " << Percent(r.detachment.vl_min)
       << (r.detachment.vl_min < 0.0 ? std::string(": ") + kPressedOn : std::string()) << " | "
       << (r.friction.ok() ? text::Fixed(r.friction.f_min, 4) : "-") << " | "
       << Percent(r.needed.required) << " | " << (r.holds() ? "yes" : "NO") << " |\n";
  }
  return os.str();
}

}  // namespace

std::vector<fs::path> WriteLayoutOutputs(const Instance& inst, const LayoutRun& run,
                                         const std::vector<CaseResult>& results,
                                         const fs::path& out_dir, const LayoutDesign* design) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) {
    throw std::runtime_error("cannot create output folder '" + out_dir.string() +
                             "': " + (ec ? ec.message() : "not a directory"));
  }
  std::vector<fs::path> written;
  if (!run.cups.empty()) {
    WriteFileAtomically(out_dir / "layout.json",
                        LayoutJson(inst, run, design && design->best() ? design->best()->type : 0));
    written.push_back(out_dir / "layout.json");
    LayoutDrawing drawing;
    drawing.face = inst.face ? &*inst.face : nullptr;
    drawing.cups = run.cups;
    if (inst.has_part) {
      drawing.com = inst.part.com.head<2>();
    }
    WriteLayoutDxf(out_dir / "layout.dxf", drawing);
    written.push_back(out_dir / "layout.dxf");
    WriteStep(out_dir / "layout.step", inst, run.cups);
    written.push_back(out_dir / "layout.step");
    const WorstCase w = FindWorst(results);
    const Gripper gripper(run.cups, inst.p_atm);
    std::optional<Eigen::Vector3d> com;
    if (inst.has_part) {
      com = inst.part.com;
    }
    for (const auto& r : results) {
      if (r.name == w.vl_required_case) {
        GripperPictureOptions picture;
        if (inst.face) {
          picture.face = &*inst.face;
        }
        if (!run.region.empty()) {
          picture.region = &run.region;
        }
        for (const char* name : {"layout.svg", "layout.png"}) {
          WriteGripperPicture(out_dir / name, gripper, r, inst.hold.vacuum_level, com, picture);
          written.push_back(out_dir / name);
        }
        break;
      }
    }
  }
  WriteFileAtomically(out_dir / "report.md", Report(inst, run, results, design));
  written.push_back(out_dir / "report.md");
  return written;
}

}  // namespace holdfast
