// The design search over cup counts and types (DesignLayout), the angles of cups that are not
// round, and the gripper envelope, end to end through RunLayout. References: the closed-form
// bound of a pure pull (the lips carry no negative total force, so any layout of n cups of lip
// area A needs vl_min >= F / (n A p_atm), reached by a symmetric layout), the exact check of
// CheckLayout, and EvaluateCases on the placed cups.
#include "holdfast/optimize/layout_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/evaluate.h"
#include "layout_examples.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPatm = 101325.0;

Ring Box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Face Plate() {
  Face face;
  face.outer = Box(-0.2, -0.15, 0.2, 0.15);
  face.source = "test plate";
  return face;
}

Cup Round(double r, const std::string& name) {
  Cup c(Lip::Circle(r, {0, 0}));
  c.name = name;
  return c;
}

// A pull F normal to the face at O, the plate's centre; S_detach 1.5, no friction.
struct Pull {
  std::vector<LoadCase> loads;
  HoldCriteria hold;
};
Pull PullOf(double force) {
  Pull p;
  p.loads = {testing::Case("pull", {0, 0, -force, 0, 0, 0})};
  p.hold.vacuum_level = 0.6;
  p.hold.safety_detach = 1.5;
  return p;
}

LayoutDesignOptions Options(int lo, int hi) {
  LayoutDesignOptions o;
  o.count_min = lo;
  o.count_max = hi;
  o.vacuum_available = 0.8;
  o.run.objective = LayoutObjective::kHold;
  o.run.margin = 0.005;
  o.run.gap = 0.005;
  o.run.optimize.starts = 2;
  o.run.optimize.threads = 2;
  return o;
}

TEST(LayoutDesignTest, PullSignMatchesTheClosedForm) {
  // One centred round cup under the pull: vl_min = F / (A p_atm) exactly.
  const double r = 0.02, force = 100.0;
  const Gripper g({Round(r, "c")}, kPatm);
  const Pull pull = PullOf(force);
  const auto res = EvaluateCases(g, pull.loads, pull.hold);
  EXPECT_NEAR(res[0].detachment.vl_min, force / (kPi * r * r * kPatm), 1e-12);
}

TEST(LayoutDesignTest, FewestCupsThatHoldUnderAPull) {
  // S F / (A p_atm) = 2.1: two cups need 1.05 > 0.8 in any layout (the bound), three need
  // 0.70 <= 0.8 in a symmetric one. So the answer is 3, and the search stops there.
  const double r = 0.02, area = kPi * r * r;
  const double force = 2.1 * area * kPatm / 1.5;
  const Pull pull = PullOf(force);
  const LayoutDesign d = DesignLayout(Plate(), {Round(r, "flat-40")}, kPatm, pull.loads, pull.hold,
                                      {0, 0, -0.01}, Options(1, 6));
  ASSERT_TRUE(d.best()) << d.message;
  EXPECT_TRUE(d.holds) << d.message;
  EXPECT_EQ(d.best()->count, 3) << d.message;
  ASSERT_EQ(d.tried.size(), 3u) << "counts 1, 2, 3 tried; the search stops at the first that holds";
  for (const auto& c : d.tried) {
    // The bound: no layout of n cups needs less than S F / (n A p_atm).
    if (c.run.ok()) {
      EXPECT_GE(c.vl_required, 1.5 * force / (c.count * area * kPatm) * (1 - 1e-9));
    }
    EXPECT_EQ(c.holds, c.count == 3);
  }
  // The symmetric optimum is the bound itself.
  EXPECT_NEAR(d.best()->vl_required, 0.7, 1e-5);
  // Independently: the placed cups at the available vacuum hold every case, by the exact check
  // on the face and the model's own evaluation.
  const LayoutCandidate& b = *d.best();
  EXPECT_TRUE(CheckLayout(Plate(), b.run.cups, 0.005, 0.005).feasible);
  HoldCriteria at_max = pull.hold;
  at_max.vacuum_level = 0.8;
  for (const auto& r2 : EvaluateCases(Gripper(b.run.cups, kPatm), pull.loads, at_max))
    EXPECT_TRUE(r2.holds()) << r2.name;
  EXPECT_NE(d.message.find("3 x flat-40 holds"), std::string::npos) << d.message;
}

TEST(LayoutDesignTest, NoCountInTheRangeHoldsIsAResultWithTheBest) {
  // S F / (A p_atm) = 4: even 4 cups need 1.0 > 0.8 by the bound.
  const double r = 0.02, area = kPi * r * r;
  const Pull pull = PullOf(4.0 * area * kPatm / 1.5);
  const LayoutDesign d = DesignLayout(Plate(), {Round(r, "flat-40")}, kPatm, pull.loads, pull.hold,
                                      {0, 0, -0.01}, Options(2, 4));
  ASSERT_TRUE(d.best());
  EXPECT_FALSE(d.holds);
  EXPECT_EQ(d.tried.size(), 3u);
  EXPECT_EQ(d.best()->count, 4) << "the least vacuum needed is with the most cups";
  EXPECT_NE(d.message.find("no layout of 2 to 4 cups holds at 80.0 % vacuum"), std::string::npos)
      << d.message;
}

TEST(LayoutDesignTest, TypeChoiceTakesTheSmallestCountThenTheLeastVacuum) {
  // Types r = 15 mm and 20 mm; S F / (A_20 p_atm) = 2.1. At 3 cups the 15 mm type needs
  // 0.7 (20/15)^2 = 1.24 > 0.8 by the bound, the 20 mm one 0.7: the 20 mm type at 3 cups.
  const double area = kPi * 0.02 * 0.02;
  const Pull pull = PullOf(2.1 * area * kPatm / 1.5);
  const LayoutDesign d = DesignLayout(Plate(), {Round(0.015, "flat-30"), Round(0.02, "flat-40")},
                                      kPatm, pull.loads, pull.hold, {0, 0, -0.01}, Options(2, 5));
  ASSERT_TRUE(d.best()) << d.message;
  EXPECT_TRUE(d.holds);
  EXPECT_EQ(d.best()->count, 3);
  EXPECT_EQ(d.best()->cup, "flat-40");
  EXPECT_EQ(d.tried.size(), 4u) << "2 counts x 2 types";
  // Both types at a count where both hold: the one needing less vacuum is chosen.
  const Pull light = PullOf(0.5 * area * kPatm / 1.5);
  const LayoutDesign both =
      DesignLayout(Plate(), {Round(0.015, "flat-30"), Round(0.025, "flat-50")}, kPatm, light.loads,
                   light.hold, {0, 0, -0.01}, Options(3, 3));
  ASSERT_TRUE(both.best());
  ASSERT_EQ(both.tried.size(), 2u);
  EXPECT_TRUE(both.tried[0].holds && both.tried[1].holds);
  EXPECT_EQ(both.best()->cup, "flat-50");
  EXPECT_LT(both.tried[1].run.value.objective, both.tried[0].run.value.objective);
}

Cup Oval() {
  Cup c(Lip::RoundedRectangle({0.08, 0.03}, 0.015, {0, 0}, 0.0));
  c.name = "oval-80x30";
  return c;
}

TEST(LayoutDesignTest, CandidateAnglesFollowTheShapesSymmetry) {
  EXPECT_EQ(CandidateAngles(Round(0.02, "c"), kPi / 6).size(), 1u);
  EXPECT_EQ(CandidateAngles(Oval(), kPi / 6).size(), 6u);  // half turn in 30 deg steps
  EXPECT_EQ(CandidateAngles(Cup(Lip::Square(0.05, {0, 0}, 0.0)), kPi / 6).size(), 3u);
  EXPECT_EQ(CandidateAngles(Cup(Lip::Polygon({{0, 0}, {0.04, 0}, {0, 0.03}}, {0, 0}, 0.0)), kPi / 6)
                .size(),
            12u);
  EXPECT_EQ(CandidateAngles(Oval(), 0.0).size(), 1u);
}

TEST(LayoutDesignTest, AnOvalThatOnlyFitsTurnedIsTurned) {
  // A 50 mm wide strip: the 80 x 30 slot is (80 - 30) |cos a| + 30 wide across it, which must
  // be at most 46 mm with the margins: |cos a| <= 0.32, so of the angles 0, 30, ..., 150 only
  // 90 deg has room (60 and 120 deg give 55 mm).
  Face strip;
  strip.outer = Box(-0.025, -0.2, 0.025, 0.2);
  strip.source = "strip";
  LayoutRunOptions o = Options(2, 2).run;
  o.margin = 0.002;
  o.count = 2;
  o.angles = CandidateAngles(Oval(), kPi / 6);
  const Pull pull = PullOf(50.0);
  std::vector<LoadCase> loads = pull.loads;
  loads.push_back(testing::Case("tip", {0, 0, -50.0, 3.0, 0, 0}));
  const LayoutRun run = RunLayout(strip, Oval(), kPatm, loads, pull.hold, {0, 0, -0.01}, o);
  ASSERT_TRUE(run.ok()) << run.message;
  ASSERT_EQ(run.angles.size(), 2u);
  for (double a : run.angles) EXPECT_NEAR(a, kPi / 2, 1e-12);
  EXPECT_TRUE(CheckLayout(strip, run.cups, o.margin, o.gap).feasible);
  // Without the turn there is no room at all.
  o.angles.clear();
  const LayoutRun fixed = RunLayout(strip, Oval(), kPatm, loads, pull.hold, {0, 0, -0.01}, o);
  EXPECT_FALSE(fixed.ok());
  EXPECT_NE(fixed.message.find("does not fit"), std::string::npos) << fixed.message;
}

TEST(LayoutDesignTest, TurningOvalsNeverLosesAgainstTheirOwnAngle) {
  // Moments about X and Y of both signs on the plate; the turned layout's value is the model's
  // for the placed, turned cups, and no worse than the best layout at the cups' own angle.
  const std::vector<LoadCase> loads = {
      testing::Case("pull", {0, 0, -40, 0, 0, 0}), testing::Case("mx+", {0, 0, -40, 4, 0, 0}),
      testing::Case("mx-", {0, 0, -40, -4, 0, 0}), testing::Case("my+", {0, 0, -40, 0, 6, 0}),
      testing::Case("my-", {0, 0, -40, 0, -6, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.6;
  LayoutRunOptions o = Options(3, 3).run;
  o.count = 3;
  o.objective = LayoutObjective::kDetach;
  const LayoutRun fixed = RunLayout(Plate(), Oval(), kPatm, loads, hold, {0, 0, -0.01}, o);
  o.angles = CandidateAngles(Oval(), kPi / 4);
  const LayoutRun turned = RunLayout(Plate(), Oval(), kPatm, loads, hold, {0, 0, -0.01}, o);
  ASSERT_TRUE(fixed.ok() && turned.ok()) << fixed.message << " / " << turned.message;
  EXPECT_LE(turned.value.objective, fixed.value.objective * (1 + 1e-9));
  EXPECT_TRUE(CheckLayout(Plate(), turned.cups, o.margin, o.gap).feasible);
  const WorstCase w = FindWorst(EvaluateCases(Gripper(turned.cups, kPatm), loads, hold));
  EXPECT_NEAR(turned.value.objective, w.vl_min, 1e-9);
}

TEST(LayoutDesignTest, EnvelopeHoldsEveryFootprint) {
  // The envelope covers the plate's left half only: every footprint must lie inside it (the
  // exact check with the envelope), so the layout is narrower than without it.
  Face face = Plate();
  face.envelope = Box(-0.25, -0.2, 0.0, 0.2);
  const Pull pull = PullOf(60.0);
  LayoutRunOptions o = Options(4, 4).run;
  o.count = 4;
  const LayoutRun run =
      RunLayout(face, Round(0.02, "c"), kPatm, pull.loads, pull.hold, {0, 0, -0.01}, o);
  ASSERT_TRUE(run.ok()) << run.message;
  const LayoutCheck check = CheckLayout(face, run.cups, o.margin, o.gap);
  EXPECT_TRUE(check.feasible) << (check.violations.empty() ? "" : check.violations.front());
  for (const auto& c : run.cups) EXPECT_LE(c.lip.center().x(), -0.02 - 0.005 + 1e-9);
}

TEST(LayoutDesignTest, InvalidOptionsThrow) {
  const Pull pull = PullOf(10.0);
  LayoutDesignOptions o = Options(3, 2);
  EXPECT_THROW(
      DesignLayout(Plate(), {Round(0.02, "c")}, kPatm, pull.loads, pull.hold, {0, 0, 0}, o),
      std::invalid_argument);
  EXPECT_THROW(DesignLayout(Plate(), {}, kPatm, pull.loads, pull.hold, {0, 0, 0}, Options(1, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace holdfast
