// holdfast optimize end to end on the bundled instances: the result is feasible by CGAL's exact
// check (run again here, independently of the optimiser's own), never worse than the hand
// layouts, and its objective is what EvaluateCases gives for the placed cups.
#include "holdfast/optimize/layout_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>

#include "holdfast/io/instance.h"
#include "holdfast/optimize/layout_design.h"
#include "optimize/injected_fault.h"

namespace holdfast {
namespace {

const std::filesystem::path kSourceDir = HOLDFAST_SOURCE_DIR;

// The instance's count, margin and gap, `objective`, `starts` packings, 2 threads.
LayoutRunOptions OptionsFor(const Instance& inst, LayoutObjective objective, int starts = 2) {
  LayoutRunOptions opt;
  opt.count = inst.optimize->count;
  opt.margin = inst.optimize->margin;
  opt.gap = inst.optimize->gap;
  opt.objective = objective;
  opt.optimize.starts = starts;
  opt.optimize.threads = 2;
  return opt;
}

LayoutRun RunOn(const Instance& inst, LayoutObjective objective) {
  const LayoutRunOptions opt = OptionsFor(inst, objective);
  return RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads, inst.hold,
                   inst.part.com, opt);
}

void ExpectGoodLayout(const std::string& file, LayoutObjective objective) {
  SCOPED_TRACE(file);
  const Instance inst = LoadInstance(kSourceDir / "instances" / file);
  ASSERT_TRUE(inst.face && inst.optimize && inst.optimize->cup);
  const LayoutRun run = RunOn(inst, objective);
  ASSERT_TRUE(run.ok()) << run.message;
  ASSERT_EQ(static_cast<int>(run.cups.size()), inst.optimize->count);
  // Independent exact check of the placed footprints.
  const LayoutCheck check =
      CheckLayout(*inst.face, run.cups, inst.optimize->margin, inst.optimize->gap);
  EXPECT_TRUE(check.feasible) << (check.violations.empty() ? "" : check.violations.front());
  // The objective is the model's worst value for these cups.
  const Gripper g(run.cups, inst.p_atm);
  const WorstCase w = FindWorst(EvaluateCases(g, inst.loads, inst.hold));
  const double model = objective == LayoutObjective::kDetach ? w.vl_min : w.vl_required;
  EXPECT_NEAR(run.value.objective, model, 1e-9 * std::max(1.0, std::abs(model)));
  // Never worse than a feasible hand layout.
  int feasible_hands = 0;
  for (const auto& h : run.hands) {
    if (!h.feasible) continue;
    ++feasible_hands;
    EXPECT_LE(run.value.objective, h.value.objective * (1.0 + 1e-9) + 1e-12) << h.name;
  }
  EXPECT_GE(feasible_hands, 1);
}

TEST(LayoutRunTest, OneSolverFailingFallsBackOnTheOther) {
  // NaN rows in every SLSQP start: Ipopt takes over and reaches the clean run's objective
  // (both reach the same optimum on this instance, see RESULTS.md). NaN in both: no layout,
  // and the run says the solvers failed (the CLI's exit 3), not that the part cannot be held.
  const Instance inst = LoadInstance(kSourceDir / "instances" / "plate_with_holes.json");
  LayoutRunOptions opt;
  opt.count = inst.optimize->count;
  opt.margin = inst.optimize->margin;
  opt.gap = inst.optimize->gap;
  opt.optimize.starts = 2;
  const LayoutRun clean = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                    inst.hold, inst.part.com, opt);
  ASSERT_TRUE(clean.ok()) << clean.message;
  std::optional<internal::ScopedFault> fault(std::in_place, internal::FaultFromWord("nan-nlopt"));
  const LayoutRun fallback = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                       inst.hold, inst.part.com, opt);
  ASSERT_TRUE(fallback.ok()) << fallback.message;
  EXPECT_NEAR(fallback.value.objective, clean.value.objective, 1e-4 * clean.value.objective);
  fault.emplace(internal::FaultFromWord("nan"));
  const LayoutRun failed = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                     inst.hold, inst.part.com, opt);
  EXPECT_FALSE(failed.ok());
  EXPECT_TRUE(failed.solver_failed);
  EXPECT_NE(failed.message.find("the solvers failed"), std::string::npos) << failed.message;
}

TEST(LayoutRunTest, EveryBundledInstanceWithAFaceHold) {
  // Issue 4: on every bundled instance the layout is never worse than the hand layouts.
  int found = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir / "instances")) {
    if (entry.path().extension() != ".json") continue;
    const Instance inst = LoadInstance(entry.path());
    if (!inst.face || !inst.optimize || !inst.optimize->cup) continue;
    ++found;
    ExpectGoodLayout(entry.path().filename().string(), LayoutObjective::kHold);
  }
  EXPECT_GE(found, 5);
}

TEST(LayoutRunTest, OffsetComBracketDetach) {
  ExpectGoodLayout("offset_com_bracket.json", LayoutObjective::kDetach);
}

// The model's worst values of placed cups by the direct route (Gripper + EvaluateCases), not
// through the optimiser.
WorstCase Worst(const Instance& inst, const std::vector<Cup>& cups) {
  return FindWorst(EvaluateCases(Gripper(cups, inst.p_atm), inst.loads, inst.hold));
}

TEST(LayoutRunTest, NeverWorseThanTheUsersOwnLayout) {
  // The user's layout is a start and a report row: the result is never worse than it, judged
  // by the model directly. The user's layout here is the best of a much larger search with
  // another seed (64 packings), so that it is hard to beat by a default run.
  const Instance inst = LoadInstance(kSourceDir / "instances" / "plate_with_holes.json");
  for (LayoutObjective objective : {LayoutObjective::kDetach, LayoutObjective::kHold}) {
    SCOPED_TRACE(ToString(objective));
    LayoutRunOptions opt = OptionsFor(inst, objective, 64);
    opt.optimize.seed = 99;
    const LayoutRun strong = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                       inst.hold, inst.part.com, opt);
    ASSERT_TRUE(strong.ok()) << strong.message;
    const std::optional<InitialLayout> mine = MatchLayout(*inst.optimize->cup, strong.cups);
    ASSERT_TRUE(mine.has_value());
    opt.optimize.starts = 1;
    opt.optimize.seed = 1;
    opt.initial = mine;
    const LayoutRun run = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                    inst.hold, inst.part.com, opt);
    ASSERT_TRUE(run.ok()) << run.message;
    ASSERT_FALSE(run.hands.empty());
    EXPECT_EQ(run.hands.front().name, "your cups");
    EXPECT_TRUE(run.hands.front().feasible);
    const WorstCase theirs = Worst(inst, strong.cups), ours = Worst(inst, run.cups);
    const double a = objective == LayoutObjective::kDetach ? theirs.vl_min : theirs.vl_required;
    const double b = objective == LayoutObjective::kDetach ? ours.vl_min : ours.vl_required;
    EXPECT_LE(b, a * (1.0 + 1e-9) + 1e-12);
  }
}

TEST(LayoutRunTest, TiesOnTheObjectiveGoToTheLowerVlMin) {
  // plate_with_holes under `hold`: the vacuum needed is set by slip, which every layout of the
  // four cups ties on (the hand layouts and the optimum agree to 1e-6); the chosen layout must
  // then have the lowest worst vl_min among the hand layouts, and the search says it was
  // decided by vl_min or that nothing separated them.
  const Instance inst = LoadInstance(kSourceDir / "instances" / "plate_with_holes.json");
  const LayoutRun run = RunOn(inst, LayoutObjective::kHold);
  ASSERT_TRUE(run.ok()) << run.message;
  for (const auto& h : run.hands) {
    if (!h.feasible) continue;
    if (std::abs(h.value.objective - run.value.objective) >
        1e-6 * std::max(1e-3, run.value.objective))
      continue;
    // Within the rule's own tie tolerance (1e-6 relative) the two count as equal.
    EXPECT_LE(run.value.vl_min, h.value.vl_min * (1.0 + 2e-6)) << h.name;
  }
  EXPECT_FALSE(run.stats.decided_by.empty());
}

TEST(LayoutRunTest, TheSameSeedGivesTheSameLayoutOnAnyThreadCount) {
  const Instance inst = LoadInstance(kSourceDir / "instances" / "plate_with_holes.json");
  LayoutRunOptions opt = OptionsFor(inst, LayoutObjective::kDetach, 8);
  opt.count = 3;
  std::vector<std::vector<Eigen::Vector2d>> layouts;
  for (int threads : {1, 2}) {
    opt.optimize.threads = threads;
    const LayoutRun run = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                    inst.hold, inst.part.com, opt);
    ASSERT_TRUE(run.ok()) << run.message;
    std::vector<Eigen::Vector2d> c;
    for (const auto& cup : run.cups) c.push_back(cup.lip.center());
    layouts.push_back(c);
    EXPECT_GE(run.stats.local_optima, 1);
    EXPECT_EQ(run.stats.starts, 2 + 8);  // two hand layouts and the packings
  }
  ASSERT_EQ(layouts[0].size(), layouts[1].size());
  for (std::size_t i = 0; i < layouts[0].size(); ++i) EXPECT_EQ(layouts[0][i], layouts[1][i]);
}

TEST(LayoutRunTest, AFaceInPlantCoordinatesGivesTheSameLayoutShifted) {
  // The same part drawn 1 km and -800 m from the origin (face, centre of mass and loads moved
  // together: T' = T + t x F): the search runs in the face's own frame, so the layout is the
  // original one shifted and the objective is the same, compared with the run at the origin.
  const Instance inst = LoadInstance(kSourceDir / "instances" / "plate_with_holes.json");
  const LayoutRunOptions opt = OptionsFor(inst, LayoutObjective::kDetach, 8);
  const LayoutRun here = RunLayout(*inst.face, *inst.optimize->cup, inst.p_atm, inst.loads,
                                   inst.hold, inst.part.com, opt);
  ASSERT_TRUE(here.ok()) << here.message;
  const Eigen::Vector2d t(1000.0, -800.0);
  Face far = *inst.face;
  for (auto& v : far.outer) v += t;
  for (auto& h : far.holes)
    for (auto& v : h) v += t;
  std::vector<LoadCase> loads = inst.loads;
  for (auto& l : loads) l.wrench = l.wrench.PlanarTransformed(Eigen::Matrix2d::Identity(), t);
  const Eigen::Vector3d com = inst.part.com + Eigen::Vector3d(t.x(), t.y(), 0.0);
  const LayoutRun there =
      RunLayout(far, *inst.optimize->cup, inst.p_atm, loads, inst.hold, com, opt);
  ASSERT_TRUE(there.ok()) << there.message;
  EXPECT_TRUE(there.check.feasible);
  EXPECT_NEAR(there.value.objective, here.value.objective, 1e-6 * here.value.objective);
  // The far layout's value by the model's direct route is the one reported (the optimum is
  // flat here, so the layout itself need not be the same to the micrometre).
  const double direct =
      FindWorst(EvaluateCases(Gripper(there.cups, inst.p_atm), loads, inst.hold)).vl_min;
  EXPECT_NEAR(there.value.objective, direct, 1e-9 * direct);
}

TEST(LayoutRunTest, ACupLargerThanTheFaceIsAResultNotACrash) {
  Instance inst = LoadInstance(kSourceDir / "instances/plate_with_holes.json");
  inst.optimize->cup = Cup(Lip::Circle(0.4, {0, 0}));
  const LayoutRun run = RunOn(inst, LayoutObjective::kDetach);
  EXPECT_FALSE(run.ok());
  EXPECT_NE(run.message.find("does not fit"), std::string::npos) << run.message;
}

}  // namespace
}  // namespace holdfast
