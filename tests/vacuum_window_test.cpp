// Vacuum windows: with cups of different stiffness the vacuum itself can lift a lip, so a load
// case holds only between a lower and an upper level. The windows are checked against an
// independent method: bisection on "every lip pressed", the exact minimum of the lip pressure
// (MinimumPressure) of the field solved at each level, never the ratio scan of MinimumVacuum;
// and against homogeneity (a load s W has the window s [vl_min, vl_max] of W, exactly). Every
// verdict sentence is parsed back and its numbers checked against the model's and against the
// comparison the sentence states ("needs X, more than level Y" means X > Y). The command line is
// checked for its exit status and JSON on the same designs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "holdfast/io/verdict.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/vacuum_needed.h"
#include "holdfast/optimize/layout_problem.h"
#include "run_holdfast.h"

namespace {

using namespace holdfast;
using holdfast_test::RunHoldfast;
using holdfast_test::RunResult;
namespace fs = std::filesystem;

constexpr double kPatm = 101325.0;

// A soft 80 mm cup at the origin and a stiff 20 mm cup (k = 10) 150 mm along x: the vacuum
// alone pulls the stiff cup's far side off, so windows are bounded above.
std::vector<Cup> TwoCups() {
  return {Cup(Lip::Circle(0.04, {0, 0}), 1.0), Cup(Lip::Circle(0.01, {0.15, 0}), 10.0)};
}

LoadCase Pull(const std::string& name, double fz, double ty = 0.0, double fx = 0.0) {
  LoadCase c;
  c.name = name;
  c.wrench = Wrench::FromArray({fx, 0, fz, 0, ty, 0});
  return c;
}

HoldCriteria Level(double vl) {
  HoldCriteria h;
  h.vacuum_level = vl;
  return h;
}

// Every lip pressed at level vl: the exact minimum over the lips of the field solved there.
bool Pressed(const Gripper& g, const Wrench& w, double vl) {
  const PressureField f = g.Solve(w, vl);
  const double scale = std::abs(f.p0) + g.Extent() * std::hypot(f.a, f.b);
  return MinimumPressure(g, f).value >= -1e-13 * scale;
}

// The window by bisection: a scan over [0, 1] finds a pressed level, then each end is bisected.
std::pair<double, double> WindowByBisection(const Gripper& g, const Wrench& w) {
  double inside = -1;
  for (int i = 0; i <= 20000 && inside < 0; ++i)
    if (Pressed(g, w, i / 20000.0)) inside = i / 20000.0;
  EXPECT_GE(inside, 0.0) << "no pressed level in [0, 1]";
  auto bisect = [&](double in, double out) {
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (in + out);
      (Pressed(g, w, mid) ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  return {bisect(inside, 0.0), bisect(inside, 2.0)};
}

// The numbers of a sentence, in order ("4.2 %" gives 4.2; "cup 1" gives 1).
std::vector<double> Numbers(const std::string& s) {
  std::vector<double> out;
  const std::regex number(R"(-?\d+(\.\d+)?)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator();
       ++it)
    out.push_back(std::stod(it->str()));
  return out;
}

// The number right after `prefix` in `s` (the first occurrence); NaN if absent.
double After(const std::string& s, const std::string& prefix) {
  const auto at = s.find(prefix);
  if (at == std::string::npos) {
    ADD_FAILURE() << "lacks '" << prefix << "' in: " << s;
    return NAN;
  }
  const std::vector<double> n = Numbers(s.substr(at + prefix.size()));
  return n.empty() ? NAN : n.front();
}

// `printed` (a percentage with `decimals` decimals) is `value` (a fraction) rounded.
void ExpectPrinted(double printed, double value, int decimals = 1) {
  EXPECT_NEAR(printed, 100.0 * value, 0.5 * std::pow(10.0, -decimals) + 1e-9);
}

// One square cup of side 0.2 m at the origin under `wrench`, evaluated with `hold`.
CaseResult OneSquare(const std::string& name, const std::array<double, 6>& wrench,
                     const HoldCriteria& hold) {
  const Gripper g({Cup(Lip::Square(0.2, {0, 0}, 0.0))}, kPatm);
  LoadCase c;
  c.name = name;
  c.wrench = Wrench::FromArray(wrench);
  return EvaluateCase(g, c, hold);
}

TEST(VacuumWindow, BoundsAgreeWithBisectionOnTheLipPressure) {
  const Gripper g(TwoCups(), kPatm);
  for (const LoadCase& c : {Pull("pull", -20.0), Pull("pull and tip", -20.0, 0.05),
                            Pull("pull and tip back", -20.0, -0.05)}) {
    const Detachment d = MinimumVacuum(g, c.wrench);
    ASSERT_TRUE(std::isfinite(d.vl_max)) << c.name;
    const auto [lo, hi] = WindowByBisection(g, c.wrench);
    EXPECT_NEAR(d.vl_min, lo, 1e-9 * lo) << c.name;
    EXPECT_NEAR(d.vl_max, hi, 1e-9 * hi) << c.name;
    EXPECT_LT(d.vl_min, d.vl_max) << c.name;
    // The vacuum lifts the stiff cup: the point is on its lip, on the far side from the soft cup.
    EXPECT_EQ(d.upper_cup, 1) << c.name;
    EXPECT_NEAR((d.upper_point - Eigen::Vector2d(0.15, 0)).norm(), 0.01, 1e-12) << c.name;
  }
}

TEST(VacuumWindow, ThreeTimesTheLoadHasThreeTimesTheWindow) {
  // p = p_load(W) + vl p_vac with p_load linear in W: both roots scale with the load.
  const Gripper g(TwoCups(), kPatm);
  const Detachment one = MinimumVacuum(g, Pull("", -20.0).wrench);
  const Detachment three = MinimumVacuum(g, Pull("", -60.0).wrench);
  EXPECT_NEAR(three.vl_min, 3 * one.vl_min, 1e-12 * three.vl_min);
  EXPECT_NEAR(three.vl_max, 3 * one.vl_max, 1e-12 * three.vl_max);
}

TEST(VacuumWindow, TooMuchVacuumDetachesAndSaysWhereItHolds) {
  const Gripper g(TwoCups(), kPatm);
  const LoadCase pull = Pull("pull", -20.0);
  const Detachment d = MinimumVacuum(g, pull.wrench);
  // Inside the window it holds; above it the vacuum lifts cup 1; below it cup 0 lifts.
  EXPECT_TRUE(EvaluateCase(g, pull, Level(0.5 * (d.vl_min + d.vl_max))).holds());
  const CaseResult above = EvaluateCase(g, pull, Level(0.30));
  EXPECT_TRUE(above.detaches);
  EXPECT_FALSE(above.holds());
  EXPECT_TRUE(above.solved());
  EXPECT_DOUBLE_EQ(above.needed.upper, d.vl_max);
  EXPECT_EQ(above.needed.governs_upper, "detach");

  // "... detaches at vacuum.level Y, too much vacuum: above X the vacuum itself lifts a lip of
  // cup 1 (it holds between A and B)" with Y > X, X = vl_max, [A, B] = the window.
  const std::string s = DoesNotHoldReason({above}, Level(0.30), 0.95);
  const double y = After(s, "at vacuum.level "), x = After(s, "above ");
  EXPECT_GT(y, x) << s;
  ExpectPrinted(y, 0.30);
  ExpectPrinted(x, d.vl_max);
  EXPECT_EQ(After(s, "lifts a lip of cup "), 1.0) << s;
  ExpectPrinted(After(s, "it holds between "), d.vl_min);
  ExpectPrinted(After(s, " and "), d.vl_max);
  // vacuum.max 95 % is outside the window: never offered as a level that would do.
  EXPECT_EQ(s.find("would do"), std::string::npos) << s;

  // A generator whose best level lies in the window is named as one that would do.
  const double inside = 0.06;
  const std::string t = DoesNotHoldReason({above}, Level(0.30), inside);
  const double v = After(t, "vacuum.max of ");
  ExpectPrinted(v, inside);
  EXPECT_TRUE(above.needed.Contains(v / 100.0)) << t;

  // Below the window: "needs X vacuum, more than vacuum.level Y" with X > Y.
  const CaseResult below = EvaluateCase(g, pull, Level(0.02));
  const std::string u = DoesNotHoldReason({below}, Level(0.02), 0.95);
  const double need = After(u, "it needs "), level = After(u, "more than vacuum.level ");
  EXPECT_GT(need, level) << u;
  ExpectPrinted(need, d.vl_min);
  ExpectPrinted(After(u, "it holds between "), d.vl_min);
}

TEST(VacuumWindow, DisjointWindowsHaveNoCommonLevelAndNameTheTwoCases) {
  const Gripper g(TwoCups(), kPatm);
  const std::vector<LoadCase> loads = {Pull("light", -20.0), Pull("heavy", -60.0)};
  const Detachment light = MinimumVacuum(g, loads[0].wrench);
  ASSERT_GT(3 * light.vl_min, light.vl_max) << "the heavy window must begin above the light one";
  const HoldCriteria level = Level(0.06);
  const std::vector<CaseResult> results = EvaluateCases(g, loads, level);
  const WorstCase w = FindWorst(results);
  EXPECT_FALSE(w.common_level());
  EXPECT_EQ(w.vl_required_case, "heavy");
  EXPECT_EQ(w.vl_upper_case, "light");
  EXPECT_NEAR(w.vl_required, 3 * light.vl_min, 1e-12);
  EXPECT_NEAR(w.vl_upper, light.vl_max, 1e-15);
  EXPECT_TRUE(results[0].holds());
  EXPECT_FALSE(results[1].holds());

  // "'heavy' needs at least A (against detach) but 'light' holds only up to B", A > B.
  const std::string s = NoCommonLevelReason(results, level);
  ASSERT_NE(s.find("no single vacuum level holds every load case"), std::string::npos) << s;
  ASSERT_LT(s.find("'heavy'"), s.find("'light'")) << s;
  const double a = After(s, "needs at least "), b = After(s, "holds only up to ");
  EXPECT_GT(a, b) << s;
  ExpectPrinted(a, 3 * light.vl_min);
  ExpectPrinted(b, light.vl_max);
  // The verdict at 6 %: heavy needs more, and no level would hold both.
  const std::string v = DoesNotHoldReason(results, level, 0.95);
  EXPECT_NE(v.find("load case 'heavy' detaches: it needs"), std::string::npos) << v;
  EXPECT_NE(v.find(s), std::string::npos) << v;
}

TEST(VacuumWindow, ASafetyFactorCanCloseAWindow) {
  // [S vl_min, vl_max] with S vl_min > vl_max: no level holds the case with its margin.
  const Gripper g(TwoCups(), kPatm);
  const LoadCase pull = Pull("pull", -20.0);
  const Detachment d = MinimumVacuum(g, pull.wrench);
  HoldCriteria hold = Level(0.05);
  hold.safety_detach = 2.5;
  ASSERT_GT(2.5 * d.vl_min, d.vl_max);
  const CaseResult r = EvaluateCase(g, pull, hold);
  EXPECT_FALSE(r.needed.open());
  EXPECT_FALSE(r.holds());
  // "... against detach it needs at least A (2.5 x B), but above C the vacuum itself lifts a
  // lip of cup 1", A > C, A = 2.5 vl_min, B = vl_min, C = vl_max.
  const std::string s = DoesNotHoldReason({r}, hold, 0.95);
  ASSERT_NE(s.find("no vacuum level holds load case 'pull'"), std::string::npos) << s;
  const double a = After(s, "needs at least "), c = After(s, "but above ");
  EXPECT_GT(a, c) << s;
  ExpectPrinted(a, 2.5 * d.vl_min);
  ExpectPrinted(After(s, "2.5 x "), d.vl_min);
  ExpectPrinted(c, d.vl_max);
}

// The load that the vacuum at level x balances exactly: p = (vl - x) p_vac on every lip, so
// only vl = x keeps the lips pressed when p_vac changes sign (it does on TwoCups).
Wrench BalancedBy(const std::vector<Cup>& cups, double x) {
  double fz = 0, tx = 0, ty = 0;
  for (const Cup& c : cups) {
    const double f = x * kPatm * c.lip.Area();  // F_V,i at level x
    const Eigen::Vector2d at = c.lip.AreaCentroid();
    fz -= f;           // Fz + sum F_V = 0 ...
    tx -= f * at.y();  // Tx + sum F_V y_i = 0
    ty += f * at.x();  // Ty - sum F_V x_i = 0 (docs/model.md "Normal pressure")
  }
  return Wrench::FromArray({0.2, 0.1, fz, tx, ty, 0.01});
}

TEST(VacuumWindow, AOneLevelWindowIsADetachVerdictNotAFailure) {
  const std::vector<Cup> cups = TwoCups();
  const Gripper g(cups, kPatm);
  LoadCase c;
  c.name = "balanced";
  c.wrench = BalancedBy(cups, 0.12);
  const Detachment d = MinimumVacuum(g, c.wrench);
  EXPECT_NEAR(d.vl_min, 0.12, 1e-12);
  EXPECT_NEAR(d.vl_max, 0.12, 1e-12);
  EXPECT_TRUE(d.single_level());
  for (double vl : {0.12, 0.3}) {
    HoldCriteria hold = Level(vl);
    hold.friction = 0.5;  // the slip search is where rounding used to fail
    const CaseResult r = EvaluateCase(g, c, hold);
    EXPECT_TRUE(r.solved()) << r.failure();
    EXPECT_TRUE(r.needed.single_level);
    EXPECT_FALSE(r.holds());
    // "load case 'balanced' holds only at exactly X vacuum ... it detaches", X = 12.0 %.
    const std::string s = DoesNotHoldReason({r}, hold, 0.95);
    ExpectPrinted(After(s, "holds only at exactly "), 0.12);
    EXPECT_NE(s.find("it detaches"), std::string::npos) << s;
  }
}

TEST(VacuumWindow, NegativeLowerBoundIsTheNominalRootWithASafetyFactor) {
  // A load that presses the part on has vl_min < 0; over loads from W to S W the least vacuum
  // is at W itself: the window starts at vl_min, not at S vl_min (closed form, one square cup
  // under a push Fz: vl_min = -Fz / (p_atm L^2)).
  HoldCriteria hold = Level(0.3);
  hold.safety_detach = 2.0;
  const CaseResult r = OneSquare("push", {0, 0, 500, 0, 0, 0}, hold);
  const double root = -500.0 / (kPatm * 0.04);
  EXPECT_NEAR(r.detachment.vl_min, root, 1e-12);
  EXPECT_NEAR(r.needed.detach, root, 1e-12);
  EXPECT_TRUE(r.holds());
}

TEST(VacuumWindow, SlipWindowTopIsSearchedDownFromTheDetachTop) {
  // On TwoCups with a sideways force f_min falls as vl rises up to vl_max (checked here at
  // eleven levels), so the friction that suffices low in the window suffices at its top:
  // the downward search ends at once at vl_max (not binding) and the window keeps vl_max.
  const Gripper g(TwoCups(), kPatm);
  const LoadCase side = Pull("side", -20.0, 0.0, 1.0);
  const Detachment d = MinimumVacuum(g, side.wrench);
  double last = INFINITY;
  for (int i = 1; i <= 11; ++i) {
    const double vl = d.vl_min + (d.vl_max - d.vl_min) * (i - 0.5) / 11.0;
    const FrictionSolution f = SolveFriction(g, g.Solve(side.wrench, vl), side.wrench);
    ASSERT_TRUE(f.ok()) << f.message;
    EXPECT_LT(f.f_min, last);
    last = f.f_min;
  }
  HoldCriteria hold = Level(0.5 * (d.vl_min + d.vl_max));
  hold.friction = 0.5;
  const CaseResult r = EvaluateCase(g, side, hold);
  ASSERT_TRUE(r.needed.slip_upper.has_value());
  EXPECT_EQ(r.needed.slip_upper->status, SlipVacuumStatus::kNotBinding);
  EXPECT_EQ(r.needed.upper, d.vl_max);
  // The lower end: f_min there is the allowed friction (S_slip = 1), by a separate K solve.
  ASSERT_EQ(r.needed.slip->status, SlipVacuumStatus::kSolved);
  const double lo = r.needed.slip->vl;
  const FrictionSolution at = SolveFriction(g, g.Solve(side.wrench, lo), side.wrench);
  EXPECT_NEAR(at.f_min, 0.5, 1e-8);

  // No friction suffices anywhere below vl_max: unreachable from above as from below.
  const SlipVacuum none = HighestVacuumAgainstSlip(g, side.wrench, 1e-3, d.vl_min, d.vl_max);
  EXPECT_EQ(none.status, SlipVacuumStatus::kUnreachable);
  const SlipVacuum none_up = VacuumAgainstSlip(g, side.wrench, 1e-3, d.vl_min, d.vl_max);
  EXPECT_EQ(none_up.status, SlipVacuumStatus::kUnreachable);
}

TEST(VacuumWindow, NumbersPrintedApartKeepTheirOrder) {
  EXPECT_EQ(PercentApart(0.30004, 0.3),
            std::make_pair(std::string("30.004 %"), std::string("30.000 %")));
  EXPECT_EQ(PercentApart(0.5, 0.5), std::make_pair(std::string("50.0 %"), std::string("50.0 %")));
  EXPECT_EQ(PercentApart(0.0386, 0.0424).first, "3.9 %");
  EXPECT_EQ(NumberApart(0.5001, 0.5).first, "0.5001");
  EXPECT_EQ(NumberApart(0.62, 0.5).first, "0.62");
}

TEST(VacuumWindow, SlipSentenceStatesTheFrictionItNeedsAndAHoldingLevel) {
  // One square cup of side L pushed sideways by F: pure translation, f_min = F / (vl p_atm L^2)
  // (docs/model.md, eq. 8); it holds from vl = F / (mu p_atm L^2) with mu = 0.5.
  HoldCriteria hold = Level(0.3);
  hold.friction = 0.5;
  const CaseResult r = OneSquare("side", {1000, 0, 0, 0, 0, 0}, hold);
  ASSERT_TRUE(r.slips);
  const std::string s = DoesNotHoldReason({r}, hold, 0.95);
  const double need = After(s, "needs friction "), mu = After(s, "part.friction is ");
  EXPECT_GT(need, mu) << s;
  EXPECT_NEAR(need, 1000.0 / (0.3 * kPatm * 0.04), 0.005) << s;
  const double at = After(s, "it would hold at ");
  EXPECT_NEAR(at, 100.0 * 1000.0 / (0.5 * kPatm * 0.04), 0.05) << s;
  EXPECT_NE(s.find("vacuum.max of 95.0 % would do"), std::string::npos) << s;
}

TEST(VacuumWindow, FrictionThatNeverSufficesBelowTheTopIsNoLevel) {
  // TwoCups pushed sideways by 20 N: f_min falls across the window but is still above mu = 0.5
  // at its top, vl_max: no level holds, and the sentence says up to where it looked.
  const Gripper g(TwoCups(), kPatm);
  const LoadCase side = Pull("side", -20.0, 0.0, 20.0);
  const Detachment d = MinimumVacuum(g, side.wrench);
  HoldCriteria hold = Level(0.5 * (d.vl_min + d.vl_max));
  hold.friction = 0.5;
  const CaseResult r = EvaluateCase(g, side, hold);
  EXPECT_FALSE(r.needed.open());
  const FrictionSolution top =
      SolveFriction(g, g.Solve(side.wrench, d.vl_max * (1 - 1e-9)), side.wrench);
  ASSERT_TRUE(top.ok()) << top.message;
  EXPECT_GT(top.f_min, 0.5) << "the stated claim: at the top it still needs more than mu";
  const std::string s = DoesNotHoldReason({r}, hold, 0.95);
  ASSERT_NE(s.find("no vacuum level holds load case 'side'"), std::string::npos) << s;
  EXPECT_EQ(After(s, "part.friction "), 0.5) << s;
  ExpectPrinted(After(s, "at every level up to "), d.vl_max);
  EXPECT_EQ(After(s, "lifts a lip of cup "), 1.0) << s;
}

TEST(VacuumWindow, SlipBeyondAPerfectVacuumSaysWhatItWouldTake) {
  // One square cup, pure translation (eq. 8): holding F = 5000 N with mu = 0.5 takes
  // vl = F / (mu p_atm L^2) = 2.47: more than a perfect vacuum.
  HoldCriteria hold = Level(0.6);
  hold.friction = 0.5;
  const CaseResult r = OneSquare("side", {5000, 0, 0, 0, 0, 0}, hold);
  const std::string s = DoesNotHoldReason({r}, hold, 0.95);
  const double take = After(s, "it would take ");
  EXPECT_GT(take, 100.0) << s;
  EXPECT_NEAR(take, 100.0 * 5000.0 / (0.5 * kPatm * 0.04), 0.05) << s;
  EXPECT_GT(After(s, "needs friction "), After(s, "part.friction is ")) << s;
}

TEST(VacuumWindow, HoldRowsOfTheLayoutProblemAreTheWindow) {
  // The layout NLP in hold mode with S_detach = 1.5: t is feasible for the pressure rows exactly
  // on [1.5 vl_min, vl_max] of the (one) case at the given centres; the rows are the NLP's,
  // the window is MinimumVacuum's.
  LayoutProblemData data;
  data.cups = {Cup(Lip::Circle(0.04, {0, 0}), 1.0), Cup(Lip::Circle(0.01, {0, 0}), 10.0)};
  data.p_atm = kPatm;
  data.loads = {Pull("pull", -20.0)};
  data.hold.safety_detach = 1.05;
  data.objective = LayoutObjective::kHold;
  auto box = [](double x0, double x1) {
    LinearRegion r;
    r.a.resize(4, 2);
    r.a << 1, 0, -1, 0, 0, 1, 0, -1;
    r.b.resize(4);
    r.b << x1, -x0, 0.05, 0.05;
    return r;
  };
  data.regions = {box(-0.05, 0.05), box(0.1, 0.2)};
  const LayoutProblem problem(data);
  Eigen::VectorXd centres(4);
  centres << 0, 0, 0.15, 0;
  const Detachment d = MinimumVacuum(problem.MakeGripper(centres), data.loads[0].wrench);
  const double lo = 1.05 * d.vl_min, hi = d.vl_max;
  ASSERT_LT(lo, hi);
  auto pressed = [&](double t) {
    Eigen::VectorXd x(5), g;
    x << centres, t;
    problem.Evaluate(x, &g, nullptr);
    for (int r = 0; r < problem.num_constraints(); ++r)
      if (problem.RowName(r).rfind("pressure", 0) == 0 && g(r) < 0) return false;
    return true;
  };
  EXPECT_FALSE(pressed(lo * (1 - 1e-6)));
  EXPECT_TRUE(pressed(lo * (1 + 1e-6)));
  EXPECT_TRUE(pressed(hi * (1 - 1e-6)));
  EXPECT_FALSE(pressed(hi * (1 + 1e-6)));
  EXPECT_NEAR(problem.EvaluateLayout(centres).objective, lo, 1e-12);

  // With S_detach = 2.5 the window is empty: no level, an infinite objective.
  data.hold.safety_detach = 2.5;
  const LayoutProblem closed(data);
  EXPECT_TRUE(std::isinf(closed.EvaluateLayout(centres).objective));
}

// ---- the command line ---------------------------------------------------------------------

class WindowCli : public ::testing::Test {
 protected:
  // TwoCups in mm with `loads` ([Fx..Tz] each) at `level`; written to a temporary file.
  fs::path Write(const std::string& stem, const std::vector<std::vector<double>>& loads,
                 double level) {
    nlohmann::json cases = nlohmann::json::array();
    for (std::size_t i = 0; i < loads.size(); ++i)
      cases.push_back({{"name", "case" + std::to_string(i)}, {"wrench", loads[i]}});
    const nlohmann::json doc = {
        {"name", stem},
        {"units", {{"length", "mm"}}},
        {"environment", {{"p_atm", kPatm}}},
        {"cups",
         {{{"shape", "circle"}, {"diameter", 80}, {"center", {0, 0}}, {"stiffness", 1}},
          {{"shape", "circle"}, {"diameter", 20}, {"center", {150, 0}}, {"stiffness", 10}}}},
        {"vacuum", {{"level", level}, {"max", 0.95}}},
        {"loads", cases}};
    const fs::path p = fs::temp_directory_path() /
                       ("holdfast_window_" + stem + "_" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << doc.dump(1);
    files_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& f : files_) fs::remove_all(f);
  }
  static nlohmann::json Json(const RunResult& r) { return nlohmann::json::parse(r.out); }

 private:
  std::vector<fs::path> files_;
};

TEST_F(WindowCli, InsideTheWindowHoldsAboveItExitsOneWithTheWindow) {
  const Gripper g(TwoCups(), kPatm);
  const Detachment d = MinimumVacuum(g, Pull("", -20.0).wrench);
  const RunResult in =
      RunHoldfast({"analyze", Write("in", {{0, 0, -20, 0, 0, 0}}, 0.06).string(), "--json"});
  EXPECT_EQ(in.exit_code, 0) << in.err;
  const nlohmann::json doc = Json(in);
  EXPECT_NEAR(doc["worst"]["vl_upper"].get<double>(), d.vl_max, 1e-12);
  EXPECT_NEAR(doc["margins"]["vacuum_level_upper"].get<double>(), d.vl_max - 0.06, 1e-12);
  EXPECT_NEAR(doc["load_cases"][0]["window"][1].get<double>(), d.vl_max, 1e-12);

  const RunResult above =
      RunHoldfast({"analyze", Write("above", {{0, 0, -20, 0, 0, 0}}, 0.30).string(), "--json"});
  EXPECT_EQ(above.exit_code, 1) << above.err;
  const nlohmann::json a = Json(above);
  EXPECT_FALSE(a["holds"].get<bool>());
  EXPECT_TRUE(a["load_cases"][0]["detaches"].get<bool>());
  EXPECT_LT(a["margins"]["vacuum_level_upper"].get<double>(), 0.0);
  EXPECT_NE(above.err.find("too much vacuum"), std::string::npos) << above.err;
}

TEST_F(WindowCli, DisjointWindowsGiveNoRequiredLevel) {
  const RunResult r = RunHoldfast(
      {"analyze", Write("apart", {{0, 0, -20, 0, 0, 0}, {0, 0, -60, 0, 0, 0}}, 0.06).string(),
       "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json w = Json(r)["worst"];
  EXPECT_TRUE(w["vl_required"].is_null());
  EXPECT_FALSE(w["common_level"].get<bool>());
  EXPECT_EQ(w["vl_required_case"], "case1");
  EXPECT_EQ(w["vl_upper_case"], "case0");
  EXPECT_GT(w["vl_lower"].get<double>(), w["vl_upper"].get<double>());
  EXPECT_NE(w["no_common_level"].get<std::string>().find("no single vacuum level holds"),
            std::string::npos);
  EXPECT_TRUE(Json(r)["margins"]["vacuum_level"].is_null());
}

TEST_F(WindowCli, AOneLevelWindowExitsOneNotThree) {
  const Wrench w = BalancedBy(TwoCups(), 0.12);
  const auto a = w.ToArray();
  const RunResult r = RunHoldfast(
      {"analyze", Write("one", {{a[0], a[1], a[2], a[3], a[4], a[5]}}, 0.12).string(), "--json"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json c = Json(r)["load_cases"][0];
  EXPECT_TRUE(c["vacuum_needed"]["single_level"].get<bool>());
  EXPECT_TRUE(c["window"].is_null());
  EXPECT_NE(r.err.find("holds only at exactly 12.0 %"), std::string::npos) << r.err;
}

}  // namespace
