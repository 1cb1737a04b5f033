// Tests of the layout solvers (optimize/layout_optimizer.h): Ipopt against NLopt from the same
// start, the known optimum of four round cups on a rectangle, determinism over threads, and
// failures reported as data.
#include "holdfast/optimize/layout_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "layout_examples.h"
#include "optimize/injected_fault.h"

namespace holdfast {
namespace {

using internal::InjectedFault;
using testing::MixedCentres;
using testing::MixedShapes;
using testing::Rectangle;
using testing::RectangleCorners;

OptimizeOptions Local(LayoutSolver solver, const Eigen::VectorXd& start) {
  OptimizeOptions o;
  o.solver = solver;
  o.starts = 1;
  o.initial = start;
  return o;
}

// Reference: the other solver. Ipopt (interior point, limited-memory Hessian) and SLSQP
// (sequential quadratic programming) share only the rows and their derivatives; from the same
// start they must end at the same local optimum, to 1e-4 relative in the objective as the issue
// asks (they agree far better where both converge: about 1e-8). Problems: the one-sided
// rectangle (detach, round cups) and the mixed shapes under each objective. The one-sided
// rectangle has several local optima, the inset corners among them (a vertex of every box):
// from a start far from the best one, SLSQP's first step, which goes to the bounds, can land on
// the corners where Ipopt's interior path does not; its start lies 1 to 5 cm from the best
// layout, in that optimum's basin for both.
TEST(LayoutOptimizer, IpoptAndNloptReachTheSameOptimumFromTheSameStart) {
  struct Trial {
    const char* name;
    LayoutProblemData data;
    Eigen::VectorXd start;
  };
  Eigen::VectorXd rect_start(8);
  rect_start << 0.08, 0.12, -0.2, -0.12, 0.0, -0.08, 0.2, -0.05;
  const std::vector<Trial> trials = {
      {"rectangle, one-sided, detach", Rectangle(false), rect_start},
      {"mixed shapes, detach", MixedShapes(LayoutObjective::kDetach), MixedCentres()},
      {"mixed shapes, slip", MixedShapes(LayoutObjective::kSlip), MixedCentres()},
      {"mixed shapes, hold", MixedShapes(LayoutObjective::kHold), MixedCentres()}};
  for (const Trial& trial : trials) {
    const LayoutProblem p(trial.data);
    const OptimizeResult a = OptimizeLayout(p, Local(LayoutSolver::kIpopt, trial.start));
    const OptimizeResult b = OptimizeLayout(p, Local(LayoutSolver::kNlopt, trial.start));
    ASSERT_TRUE(a.ok()) << trial.name << ": " << a.message << " / " << a.starts[0].message;
    ASSERT_TRUE(b.ok()) << trial.name << ": " << b.message << " / " << b.starts[0].message;
    const double start = p.EvaluateLayout(trial.start).objective;
    EXPECT_LT(a.objective, start) << trial.name;
    EXPECT_NEAR(a.objective, b.objective, 1e-4 * std::abs(a.objective)) << trial.name;
    // The NLP's epigraph value at the end is the model's objective there, evaluated the direct
    // way (EvaluateCases), to the solvers' feasibility tolerance.
    for (const OptimizeResult* r : {&a, &b}) {
      EXPECT_NEAR(r->starts[0].epigraph, r->objective, 1e-6 * std::abs(r->objective)) << trial.name;
    }
    std::printf("%s: start %.9g, Ipopt %.9g (%d it), NLopt %.9g (%d evals), rel. diff %.1e\n",
                trial.name, start, a.objective, a.starts[0].iterations, b.objective,
                b.starts[0].iterations,
                std::abs(a.objective - b.objective) / std::abs(a.objective));
  }
}

// The result is feasible: every centre in its region, the footprints apart by the gap.
void ExpectFeasible(const LayoutProblem& p, const Eigen::VectorXd& c) {
  for (int i = 0; i < p.num_cups(); ++i) {
    const LinearRegion& r = p.data().regions[i];
    EXPECT_LE((r.a * c.segment<2>(2 * i) - r.b).maxCoeff(), 1e-7 * p.length_scale()) << i;
    for (int j = i + 1; j < p.num_cups(); ++j)
      EXPECT_GE(
          (c.segment<2>(2 * i) - c.segment<2>(2 * j)).norm(),
          p.FootprintRadius(i) + p.FootprintRadius(j) + p.data().gap - 1e-7 * p.length_scale());
  }
}

// Known optimum (issue 4, "What it must show"): under moments of both signs about X and Y the
// worst case is the bending of the whole group, which the inset corners resist best; the
// optimiser must come within 0.5 % of the corners' vl_min and may not beat it by more than the
// solver's tolerance (1e-7 relative). The optimum is not unique (the cups may slide along the
// long edges while the moment about the short axis does not bind): only values are tested.
TEST(LayoutOptimizer, InsetCornersAreOptimalUnderMomentsOfBothSigns) {
  const LayoutProblem p(Rectangle(true));
  const double corners = p.EvaluateLayout(RectangleCorners()).objective;
  for (auto solver : {LayoutSolver::kIpopt, LayoutSolver::kNlopt}) {
    OptimizeOptions o;
    o.solver = solver;
    o.starts = 8;
    const OptimizeResult r = OptimizeLayout(p, o);
    ASSERT_TRUE(r.ok()) << r.message;
    ExpectFeasible(p, r.centres);
    EXPECT_LE(r.objective, corners * 1.005);
    EXPECT_GE(r.objective, corners * (1 - 1e-7));
    std::printf("both signs, %s: corners vl_min %.9g, optimiser %.9g (ratio %.9f)\n",
                std::string(ToString(solver)).c_str(), corners, r.objective, r.objective / corners);
  }
}

// Under positive moments only, the cups on the side that the moment lifts carry the vacuum's
// counter-moment best near the edge while the others gather inward (the T-beam of one-sided
// bending): the optimum beats the corners by tens of percent (here about 23 %; asserted >= 15 %).
TEST(LayoutOptimizer, OneSidedMomentsBeatTheCorners) {
  const LayoutProblem p(Rectangle(false));
  const double corners = p.EvaluateLayout(RectangleCorners()).objective;
  OptimizeOptions o;
  o.starts = 8;
  const OptimizeResult r = OptimizeLayout(p, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ExpectFeasible(p, r.centres);
  EXPECT_LT(r.objective, 0.85 * corners);
  std::printf("one sign: corners vl_min %.9g, optimiser %.9g (%.1f %% lower)\n", corners,
              r.objective, 100 * (1 - r.objective / corners));
}

// Determinism: each start is drawn from (seed, start) and solved alone, so one, two and four
// threads give bit-identical results, start by start, with either solver; the best is the
// lowest objective, ties to the lowest index. The rectangle runs Ipopt's linear algebra (MUMPS,
// serialised) back to back from several threads; the mixed shapes under `hold` spend their time
// in the K solves, which overlap.
void ExpectSameForAnyThreadCount(const LayoutProblem& p, LayoutSolver solver, int starts) {
  OptimizeOptions o;
  o.solver = solver;
  o.starts = starts;
  o.seed = 42;
  o.threads = 1;
  const OptimizeResult one = OptimizeLayout(p, o);
  ASSERT_TRUE(one.ok()) << one.message;
  ExpectFeasible(p, one.centres);
  for (int threads : {2, 4}) {
    o.threads = threads;
    const OptimizeResult other = OptimizeLayout(p, o);
    EXPECT_EQ(one.best_start, other.best_start);
    EXPECT_EQ(one.objective, other.objective);
    EXPECT_EQ(one.centres, other.centres);
    for (int s = 0; s < o.starts; ++s) {
      EXPECT_EQ(one.starts[s].start, other.starts[s].start);
      EXPECT_EQ(one.starts[s].centres, other.starts[s].centres);
      EXPECT_EQ(one.starts[s].status, other.starts[s].status);
    }
  }
  // A different seed draws different starts.
  o.seed = 43;
  EXPECT_NE(StartCentres(p, o, 1), one.starts[1].start);
  std::printf("%s, %d starts: best start %d, objective %.9g\n",
              std::string(ToString(solver)).c_str(), starts, one.best_start, one.objective);
}

TEST(LayoutOptimizer, SameSeedSameResultForAnyThreadCount) {
  const LayoutProblem rectangle(Rectangle(false));
  const LayoutProblem mixed(MixedShapes(LayoutObjective::kHold));
  for (auto solver : {LayoutSolver::kIpopt, LayoutSolver::kNlopt}) {
    ExpectSameForAnyThreadCount(rectangle, solver, 12);
    ExpectSameForAnyThreadCount(mixed, solver, 4);
  }
}

// The global phase (NLopt ISRES) alone, on the one-sided rectangle whose optimum the multistart
// finds 23 % below the corners: ISRES's best point is feasible by the region and gap rows,
// beats the corners (the population explores beyond the start), is the same for the same seed
// and differs for another; its local polish reaches the multistart's optimum.
TEST(LayoutOptimizer, GlobalPhaseIsFeasibleDeterministicAndPolishedToTheOptimum) {
  const LayoutProblem p(Rectangle(false));
  const double corners = p.EvaluateLayout(RectangleCorners()).objective;
  OptimizeOptions o;
  o.global_evaluations = 3000;
  o.seed = 7;
  double value = 0.0, again = 0.0, other = 0.0;
  std::string message;
  const auto best = GlobalSearch(p, o, &value, &message);
  ASSERT_TRUE(best) << message;
  ExpectFeasible(p, *best);
  EXPECT_LT(value, corners) << message;
  EXPECT_EQ(value, p.EvaluateLayout(*best).objective);
  const auto same = GlobalSearch(p, o, &again, &message);
  ASSERT_TRUE(same);
  EXPECT_EQ(*same, *best);
  o.seed = 8;
  const auto different = GlobalSearch(p, o, &other, &message);
  ASSERT_TRUE(different);
  EXPECT_NE(*different, *best);
  // One random start plus the global point, polished by SLSQP, on 1 and 2 threads.
  OptimizeOptions full;
  full.starts = 8;
  const double multistart = OptimizeLayout(p, full).objective;
  o.seed = 7;
  o.starts = 1;
  const OptimizeResult r = OptimizeLayout(p, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.starts.size(), 2u);
  EXPECT_TRUE(r.starts[1].ok()) << r.starts[1].message;
  EXPECT_EQ(r.starts[1].start, *best);
  EXPECT_NEAR(r.starts[1].objective, multistart, 1e-6 * multistart);
  o.threads = 2;
  EXPECT_EQ(OptimizeLayout(p, o).centres, r.centres);
  std::printf("ISRES: corners %.9g, ISRES %.9g, polished %.9g, multistart %.9g\n", corners, value,
              r.starts[1].objective, multistart);
}

// Issue 6, solver failures: NaN rows, an exception in the callback and the iteration limit,
// forced into chosen starts of each solver. Each is mapped to its status with a message, and
// one failed start never sinks the run: the other starts reach the clean run's optimum.
TEST(LayoutOptimizer, InjectedFaultsAreMappedAndDoNotSinkTheRun) {
  const LayoutProblem p(Rectangle(true));
  for (auto solver : {LayoutSolver::kNlopt, LayoutSolver::kIpopt}) {
    SCOPED_TRACE(std::string(ToString(solver)));
    OptimizeOptions o;
    o.solver = solver;
    o.starts = 4;
    const OptimizeResult clean = OptimizeLayout(p, o);
    ASSERT_TRUE(clean.ok()) << clean.message;
    for (auto kind : {InjectedFault::Kind::kNanRows, InjectedFault::Kind::kThrow}) {
      InjectedFault fault;
      fault.kind = kind;
      fault.starts = {0, 2};
      std::optional<internal::ScopedFault> hit(std::in_place, fault);
      const OptimizeResult r = OptimizeLayout(p, o);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_FALSE(r.solver_failed());
      for (int s : {0, 2}) {
        const LocalResult& f = r.starts[s];
        EXPECT_TRUE(f.status == LocalStatus::kEvaluationFailed || f.status == LocalStatus::kFailed)
            << ToString(f.status) << ": " << f.message;
        EXPECT_NE(
            f.message.find(kind == InjectedFault::Kind::kNanRows ? "not finite" : "injected fault"),
            std::string::npos)
            << f.message;
      }
      for (int s : {1, 3}) EXPECT_EQ(r.starts[s].centres, clean.starts[s].centres);
      EXPECT_NE(r.best_start % 2, 0);
      // Every start hit: no feasible start, and the failure is the solver's.
      fault.starts.clear();
      hit.emplace(fault);
      const OptimizeResult all = OptimizeLayout(p, o);
      EXPECT_FALSE(all.ok());
      EXPECT_TRUE(all.solver_failed()) << all.message;
    }
    // The iteration limit: from all four cups on one point (every gap row violated), two
    // iterations end short of feasibility.
    o.starts = 1;
    o.initial = Eigen::VectorXd::Zero(8);
    o.max_iterations = 2;
    const OptimizeResult limited = OptimizeLayout(p, o);
    ASSERT_EQ(limited.starts.size(), 1u);
    const LocalResult& s = limited.starts[0];
    EXPECT_EQ(s.status, LocalStatus::kIterationLimit) << ToString(s.status) << ": " << s.message;
    EXPECT_TRUE(s.limit_reached);
    EXPECT_NE(s.message.find("violates the rows"), std::string::npos) << s.message;
    EXPECT_FALSE(limited.ok());
    EXPECT_TRUE(limited.solver_failed());
  }
}

// The random starts: each centre in its region and the footprints apart (the rejection of
// StartCentres), different from start to start, and the given initial layout as start 0.
TEST(LayoutOptimizer, StartsLieInTheirRegionsAndApart) {
  const LayoutProblem p(Rectangle(true));
  OptimizeOptions o;
  o.seed = 7;
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd c = StartCentres(p, o, s);
    ExpectFeasible(p, c);
    if (s > 0) {
      EXPECT_NE(c, StartCentres(p, o, s - 1));
    }
  }
  o.initial = RectangleCorners();
  EXPECT_EQ(StartCentres(p, o, 0), RectangleCorners());
}

// Failures are data: two cups whose regions overlap in a box too small for both (with the gap)
// end as kNoFeasible with a message, every start logged, nothing thrown.
TEST(LayoutOptimizer, InfeasibleProblemIsReportedNotThrown) {
  LayoutProblemData d = Rectangle(true);
  d.cups.erase(d.cups.begin() + 2, d.cups.end());
  d.regions = {testing::Box(-0.02, 0.02, -0.02, 0.02), testing::Box(-0.02, 0.02, -0.02, 0.02)};
  const LayoutProblem p(d);
  for (auto solver : {LayoutSolver::kIpopt, LayoutSolver::kNlopt}) {
    OptimizeOptions o;
    o.solver = solver;
    o.starts = 3;
    OptimizeResult r;
    ASSERT_NO_THROW(r = OptimizeLayout(p, o));
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.status, OptimizeStatus::kNoFeasible);
    ASSERT_EQ(r.starts.size(), 3u);
    for (const auto& s : r.starts) EXPECT_FALSE(s.ok()) << s.message;
    EXPECT_FALSE(r.message.empty());
    std::printf("%s: %s\n", std::string(ToString(solver)).c_str(), r.message.c_str());
  }
}

TEST(LayoutOptimizer, InvalidOptionsThrowWithTheField) {
  const LayoutProblem p(Rectangle(true));
  OptimizeOptions o;
  o.starts = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("starts"), std::string::npos);
  EXPECT_THROW(OptimizeLayout(p, o), std::invalid_argument);
  o.starts = 1;
  o.initial = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(OptimizeLayout(p, o), std::invalid_argument);
  EXPECT_THROW(LayoutSolverFromString("cplex"), std::invalid_argument);
  EXPECT_EQ(LayoutSolverFromString("nlopt"), LayoutSolver::kNlopt);
}

}  // namespace
}  // namespace holdfast
