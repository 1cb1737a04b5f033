// report.md (src/io/layout_report.cpp) read back as a reader would: its Markdown tables parsed
// and every number checked against an independent computation made here from the instance's
// own numbers: cup positions from the datum, the centre of mass and the TCP (differences of the
// given coordinates), the cups' vacuum force (vl p_atm pi r^2 with r from cups.json) and the
// balance of their holds with the load's normal component (the model's force equation, docs/
// model.md section 3: sum_i (F_V,i - \int_i p dl) = -Fz), the pressures (p_atm (1 - vl) absolute,
// -vl p_atm gauge), the bill of materials (counts of the cups placed), and the words for a K at
// infinity and a negative vl_min on loads built to give them.
#include "io/layout_report.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "holdfast/io/catalog.h"
#include "holdfast/io/instance.h"
#include "holdfast/io/report_table.h"
#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
// The report prints mm, N and kPa with 1, 1 and 2 decimals: half the last digit, and a hair.
constexpr double kTenth = 0.05 + 1e-9;
constexpr double kHundredth = 0.005 + 1e-9;

nlohmann::json CatalogEntryJson(const std::string& id) {
  std::ifstream in(std::filesystem::path(HOLDFAST_SOURCE_DIR) / "instances/catalog/cups.json");
  const nlohmann::json doc = nlohmann::json::parse(in);
  for (const auto& j : doc["cups"])
    if (j["id"] == id) return j;
  ADD_FAILURE() << "no " << id << " in cups.json";
  return {};
}

// The rows (cells trimmed) of the first Markdown table after the line starting with `heading`.
std::vector<std::vector<std::string>> Table(const std::string& report, const std::string& heading) {
  std::vector<std::vector<std::string>> rows;
  const auto at = report.find("\n" + heading);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no heading " << heading;
    return rows;
  }
  std::istringstream in(report.substr(at + 1));
  std::string line;
  std::getline(in, line);  // the heading
  bool in_table = false;
  int skip = 2;  // header and separator
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    if (skip > 0) {
      --skip;
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream cs(line.substr(1));
    while (std::getline(cs, cell, '|')) {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    rows.push_back(cells);
  }
  return rows;
}

// "(x, y)" or "(x, y, z)" as numbers.
std::vector<double> Tuple(const std::string& cell) {
  std::vector<double> v;
  std::string s = cell.substr(cell.find('(') + 1);
  std::istringstream in(s);
  double x = 0.0;
  char sep = 0;
  while (in >> x) {
    v.push_back(x);
    in >> sep;
    if (sep == ')') break;
  }
  return v;
}

double Number(const std::string& cell) { return std::stod(cell); }

// The cup types of optimize.cup, placed at `centres` (m) as the optimiser places copies.
LayoutRun PlacedRun(const Instance& inst, const std::vector<std::pair<int, Eigen::Vector2d>>& at) {
  LayoutRun run;
  run.status = OptimizeStatus::kSolved;
  run.check.feasible = true;
  run.message = "placed by the test";
  for (std::size_t i = 0; i < at.size(); ++i) {
    Cup c = inst.optimize->types[at[i].first];
    c.lip = c.lip.Transformed(Eigen::Matrix2d::Identity(), at[i].second - c.lip.center());
    c.name = c.catalog_id + "-" + std::to_string(i + 1);
    run.cups.push_back(c);
    run.angles.push_back(0.0);
  }
  return run;
}

const char* const kInstance = R"({"name": "report-test", "units": {"length": "mm"},
  "tcp": [12.5, -40, 180],
  "environment": {"p_atm": 98000},
  "part": {"mass": 3.0, "com": [15, -5, -2], "friction": 0.5},
  "vacuum": {"level": 0.65, "max": 0.8},
  "safety": {"detach": 1.5, "slip": 2},
  "loads": [{"name": "pull", "wrench": [4, -3, -120, 2.5, -1.5, 0.3]},
            {"name": "lift", "pose": {"axis": "x", "angle_deg": 0}, "acceleration": [0, 0, 2]}],
  "optimize": {"cup": [{"catalog": "flat-50"}, {"catalog": "bellows-30"}], "count": 4}})";

TEST(LayoutReportTest, PositionsForcesPressuresAndBillOfMaterialsAgainstTheirOwnSums) {
  const Instance inst = ParseInstance(kInstance, "report-test.json");
  // Centres in mm, as a designer would give them; three flat-50 and one bellows-30.
  const std::vector<std::pair<int, Eigen::Vector2d>> mm = {
      {0, {-150, -100}}, {0, {150, -100}}, {0, {150, 100}}, {1, {-150, 100}}};
  std::vector<std::pair<int, Eigen::Vector2d>> at;
  for (const auto& [t, c] : mm) at.push_back({t, 1e-3 * c});
  const LayoutRun run = PlacedRun(inst, at);
  const std::vector<CaseResult> results =
      EvaluateCases(Gripper(run.cups, inst.p_atm), inst.loads, inst.hold);
  const std::string report = detail::LayoutReport(inst, run, results, nullptr);
  SCOPED_TRACE(report);

  // Positions: from the datum as given, from G = (15, -5, -2) and from the TCP = (12.5, -40, 180)
  // by subtraction (the cups lie in z = 0).
  const auto cups = Table(report, "## Cups");
  ASSERT_EQ(cups.size(), mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) {
    SCOPED_TRACE(i);
    const Eigen::Vector3d p(mm[i].second.x(), mm[i].second.y(), 0.0);
    EXPECT_EQ(cups[i][0], run.cups[i].name);
    const std::vector<double> d = Tuple(cups[i][3]), g = Tuple(cups[i][4]), t = Tuple(cups[i][5]);
    ASSERT_EQ(d.size(), 2u);
    ASSERT_EQ(g.size(), 3u);
    ASSERT_EQ(t.size(), 3u);
    const Eigen::Vector3d from_g = p - Eigen::Vector3d(15, -5, -2);
    const Eigen::Vector3d from_t = p - Eigen::Vector3d(12.5, -40, 180);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(d[k], p[k], kTenth);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(g[k], from_g[k], kTenth);
      EXPECT_NEAR(t[k], from_t[k], kTenth);
    }
    const nlohmann::json entry = CatalogEntryJson(mm[i].first == 0 ? "flat-50" : "bellows-30");
    EXPECT_EQ(cups[i][1], entry["id"]);
    EXPECT_EQ(cups[i][2], entry["part_number"]);
    EXPECT_NEAR(Number(cups[i][7]), entry["height"].get<double>(), kTenth);
  }

  // Forces in the case that needs the most vacuum: each cup's vacuum pull is vl p_atm pi r^2
  // (r = the effective diameter of cups.json / 2), and the holds sum to -Fz, Fz computed here
  // from the load as given: 'pull' -120 N, 'lift' -m (g + a) = -3 (9.81 + 2) N.
  const std::map<std::string, double> fz = {{"pull", -120.0}, {"lift", -3.0 * (9.81 + 2.0)}};
  const WorstCase w = FindWorst(results);
  ASSERT_TRUE(fz.count(w.vl_required_case));
  const auto forces = Table(report, "## Forces on the cups in case " + w.vl_required_case);
  ASSERT_EQ(forces.size(), mm.size() + 1);  // and the total row
  double holds = 0.0;
  for (std::size_t i = 0; i < mm.size(); ++i) {
    const double d =
        1e-3 *
        CatalogEntryJson(mm[i].first == 0 ? "flat-50" : "bellows-30")["diameter"].get<double>();
    EXPECT_NEAR(Number(forces[i][1]), 0.65 * 98000.0 * kPi * d * d / 4.0, kTenth) << i;
    // hold = pull - lip reaction, each printed to 0.1 N.
    EXPECT_NEAR(Number(forces[i][3]), Number(forces[i][1]) - Number(forces[i][2]), 3 * kTenth);
    holds += Number(forces[i][3]);
  }
  const double minus_fz = -fz.at(w.vl_required_case);
  EXPECT_NEAR(holds, minus_fz, mm.size() * kTenth);
  EXPECT_EQ(forces.back()[0], "total");
  EXPECT_NEAR(Number(forces.back()[3]), minus_fz, kTenth);

  // The vacuum levels as pressures: gauge -vl p_atm, absolute p_atm (1 - vl), 1 mbar = 100 Pa.
  const auto vacuum = Table(report, "## Vacuum");
  auto row = [&](const std::string& start) -> std::vector<std::string> {
    for (const auto& r : vacuum)
      if (r[0].rfind(start, 0) == 0) return r;
    ADD_FAILURE() << "no vacuum row " << start;
    return std::vector<std::string>(6, "0");
  };
  for (const auto& [what, vl] : {std::pair<std::string, double>{"operating level", 0.65},
                                 {"generator's best", 0.8},
                                 {"atmosphere", 0.0}}) {
    SCOPED_TRACE(what);
    const auto r = row(what);
    EXPECT_NEAR(Number(r[1]), 100.0 * vl, kHundredth);
    EXPECT_NEAR(Number(r[2]), -vl * 98000.0 / 1000.0, kHundredth);
    EXPECT_NEAR(Number(r[3]), -vl * 98000.0 / 100.0, kTenth);
    EXPECT_NEAR(Number(r[4]), 98000.0 * (1.0 - vl) / 1000.0, kHundredth);
    EXPECT_NEAR(Number(r[5]), 98000.0 * (1.0 - vl) / 100.0, kTenth);
  }

  // The bill of materials: one line per part, counted here from the placement.
  const auto bom = Table(report, "## Bill of materials");
  ASSERT_EQ(bom.size(), 2u);
  const std::map<std::string, int> count = {{CatalogEntryJson("flat-50")["part_number"], 3},
                                            {CatalogEntryJson("bellows-30")["part_number"], 1}};
  for (const auto& r : bom) {
    ASSERT_TRUE(count.count(r[2])) << r[2];
    EXPECT_EQ(std::stoi(r[4]), count.at(r[2]));
    EXPECT_EQ(r[1], "generic");
  }

  // The datum, the part and the safety factors as given.
  EXPECT_NE(report.find("drawing origin (0, 0) of layout.dxf"), std::string::npos);
  EXPECT_NE(report.find("tool centre point (TCP): (12.5, -40.0, 180.0) mm"), std::string::npos);
  EXPECT_NE(report.find("mass 3 kg"), std::string::npos);
  EXPECT_NE(report.find("centre of mass G (15.0, -5.0, -2.0) mm"), std::string::npos);
  EXPECT_NE(report.find("S_detach 1.5, S_slip 2; friction mu 0.5"), std::string::npos);
}

// Four flat-50 cups at (+-100, +-100) mm: a layout symmetric about both axes.
const char* const kSymmetric = R"({"name": "symmetric", "units": {"length": "mm"},
  "environment": {"p_atm": 100000},
  "part": {"friction": 0.5},
  "cups": [{"catalog": "flat-50", "center": [-100, -100]}, {"catalog": "flat-50", "center": [100, -100]},
           {"catalog": "flat-50", "center": [100, 100]}, {"catalog": "flat-50", "center": [-100, 100]}],
  "vacuum": {"level": 0.6},
  "loads": [{"name": "slide", "wrench": [20, 0, -100, 0, 0, 0]},
            {"name": "almost", "wrench": [20, 0, -100, 0, 0, 1e-6]},
            {"name": "twist", "wrench": [20, 0, -100, 0, 0, 2]},
            {"name": "press", "wrench": [0, 0, 50, 0, 0, 0]}],
  "optimize": {"cup": {"catalog": "flat-50"}}})";

TEST(LayoutReportTest, KAtInfinityAndNoVacuumNeededReadAsWords) {
  const Instance inst = ParseInstance(kSymmetric, "symmetric.json");
  LayoutRun run;
  run.status = OptimizeStatus::kSolved;
  run.check.feasible = true;
  run.cups = inst.cups;
  run.angles.assign(inst.cups.size(), 0.0);
  const std::vector<CaseResult> results =
      EvaluateCases(Gripper(inst.cups, inst.p_atm), inst.loads, inst.hold);
  ASSERT_EQ(results.size(), 4u);
  // 'almost': a torque of 1e-6 N m beside 20 N moves K out far beyond 1e3 x the gripper's
  // size (half its box diagonal, 0.125 sqrt(2) m); the solver's K is finite there.
  const double size = 0.5 * std::hypot(0.25, 0.25);
  const FrictionSolution& almost = results[1].friction;
  ASSERT_TRUE(almost.has_k());
  EXPECT_GT(almost.k.norm(), 1e3 * size);
  // 'twist': 2 N m beside 20 N: K within reach (f_min = 0 would not tell).
  ASSERT_TRUE(results[2].friction.has_k());
  EXPECT_LT(results[2].friction.k.norm(), 1e3 * size);
  // 'press': +50 N presses the part on; by symmetry the lips share it evenly, so the root is
  // vl_min = -Fz / (p_atm 4 A) with A = pi (0.044 / 2)^2 (closed form, negative).
  const double area = kPi * 0.022 * 0.022;
  EXPECT_NEAR(results[3].detachment.vl_min, -50.0 / (1e5 * 4 * area), 1e-12);

  const std::string report = detail::LayoutReport(inst, run, results, nullptr);
  SCOPED_TRACE(report);
  const auto cases = Table(report, "## Load cases");
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0][4], "pure translation");
  EXPECT_EQ(cases[1][4], "pure translation");
  EXPECT_EQ(cases[2][4].rfind("about K (", 0), 0u) << cases[2][4];
  EXPECT_EQ(cases[3][2], "none: holds without vacuum (the load presses the part on)");
  // Its need: no tangential load, so the slip search starts and stays at max(vl_min, 0) = 0.
  EXPECT_EQ(cases[3][5], "0.00 %");
  // No K printed in metres or at 1e5 mm, and the raw negative root nowhere.
  char raw[32];
  std::snprintf(raw, sizeof raw, "%.2f", 100.0 * results[3].detachment.vl_min);
  EXPECT_EQ(report.find(raw), std::string::npos) << raw;

  // analyze's table: the same words.
  const std::string table = AnalysisTable(inst, results, nullptr, false);
  SCOPED_TRACE(table);
  std::istringstream lines(table);
  std::string line;
  std::map<std::string, std::string> by_case;
  while (std::getline(lines, line)) {
    const std::string name = line.substr(0, line.find(' '));
    by_case[name] = line;
  }
  EXPECT_NE(by_case["slide"].find("pure translation"), std::string::npos);
  EXPECT_NE(by_case["almost"].find("pure translation"), std::string::npos);
  EXPECT_EQ(by_case["twist"].find("translation"), std::string::npos);
  EXPECT_NE(by_case["press"].find(" none "), std::string::npos);
  EXPECT_NE(by_case["press"].find("holds without vacuum"), std::string::npos);
  EXPECT_EQ(table.find(raw), std::string::npos) << raw;
}

}  // namespace
}  // namespace holdfast
