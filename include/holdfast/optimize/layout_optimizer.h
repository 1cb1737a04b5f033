#pragma once
/// @file
/// The layout solvers: a local solve of LayoutProblem's NLP by Ipopt or by
/// NLopt (SLSQP), both with the problem's exact first derivatives, and a global phase by
/// multistart: deterministic starts drawn from a seed, centres sampled in each cup's region,
/// solved in parallel over OpenMP threads, the best kept with a deterministic tie-break.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "holdfast/optimize/layout_problem.h"

namespace holdfast {

/// The local solver.
enum class LayoutSolver {
  kIpopt,  ///< Ipopt interior point, limited-memory Hessian
  kNlopt,  ///< NLopt LD_SLSQP
};
/// "ipopt", "nlopt".
std::string_view ToString(LayoutSolver s);
/// Inverse of ToString; throws std::invalid_argument listing the valid names.
LayoutSolver LayoutSolverFromString(std::string_view name);

struct OptimizeOptions {
  /// Local solver of every start. SLSQP by default: on every bundled instance it reaches the
  /// same optimum as Ipopt 3 to 7 times faster, and where the optimum sits on the kink of a
  /// round lip's minimum (a symmetric pull: a = b = 0) Ipopt's limited-memory quasi-Newton
  /// steps stall at its iteration limit while SLSQP converges (benchmarks/RESULTS.md).
  /// Either falls back on the other when all its starts fail (RunLayout).
  LayoutSolver solver = LayoutSolver::kNlopt;
  /// Number of starts (>= 1). Start 0 is `initial` when given; the others are random.
  int starts = 8;
  /// Seed of the starts: start s draws from a generator seeded with (seed, s), so each start
  /// is the same whatever the number of starts or threads.
  std::uint64_t seed = 1;
  /// OpenMP threads over the starts (0: OpenMP's default); each local solve is serial. The
  /// result does not depend on it. With Ipopt only the row evaluations run concurrently:
  /// Ipopt's own steps are serialised, its linear solver (MUMPS 5.5) not being thread-safe.
  int threads = 1;
  /// Convergence tolerance of the local solver: Ipopt's `tol`; NLopt's ftol_rel and xtol_rel.
  double tolerance = 1e-9;
  /// Iteration (Ipopt) or evaluation (NLopt) limit of one local solve.
  int max_iterations = 1000;
  /// Largest violation of the (scaled, order-one) rows accepted in a result.
  double feasibility_tolerance = 1e-7;
  /// Optional first start: the centres (2 N, m).
  std::optional<Eigen::VectorXd> initial;
  /// Evaluations of the global phase, NLopt's GN_ISRES (stochastic ranking evolution, seeded
  /// by `seed`) on the model's objective over the centres with the region and gap rows as its
  /// constraints; its best feasible point is one more local start, after the others. 0: none.
  int global_evaluations = 0;
  /// Says which field is wrong and why.
  bool IsValid(std::string* why) const;
};

/// Solver-neutral outcome of one local solve, mapped from each back end in one place.
enum class LocalStatus {
  kSolved,      ///< converged to the tolerance, feasible
  kAcceptable,  ///< stopped short of the tolerance (acceptable point, limit, roundoff) but feasible
  kInfeasible,  ///< ended at a point violating the rows beyond feasibility_tolerance
  kEvaluationFailed,  ///< a K solve failed or the rows were not finite (NaN) where the
                      ///< solver could not step around it
  kIterationLimit,    ///< stopped at the iteration limit at a point violating the rows
  kFailed,            ///< the solver itself failed (error, bad option, exception)
};
std::string_view ToString(LocalStatus s);

/// One local solve.
struct LocalResult {
  LocalStatus status = LocalStatus::kFailed;
  std::string message;
  Eigen::VectorXd start;    ///< start centres, 2 N, m
  Eigen::VectorXd centres;  ///< final centres, 2 N, m
  double epigraph = 0.0;    ///< final t of the NLP
  /// The model's objective at `centres` by the direct route (LayoutProblem::EvaluateLayout).
  double objective = 0.0;
  double max_violation = 0.0;  ///< LayoutProblem::MaxViolation at the end
  int iterations = 0;          ///< Ipopt iterations or NLopt evaluations
  bool limit_reached = false;  ///< the back end stopped at its iteration or evaluation limit
  [[nodiscard]] bool ok() const {
    return status == LocalStatus::kSolved || status == LocalStatus::kAcceptable;
  }
};

/// One local solve from `centres0` (2 N, m), t started at the model's objective there.
LocalResult SolveLocal(const LayoutProblem& problem, const Eigen::VectorXd& centres0,
                       const OptimizeOptions& options);

enum class OptimizeStatus {
  kSolved,      ///< at least one start ended feasible
  kNoFeasible,  ///< every start failed or ended infeasible: `centres` is the least violating
};
std::string_view ToString(OptimizeStatus s);

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kNoFeasible;
  std::string message;
  Eigen::VectorXd centres;  ///< best layout, 2 N, m
  double objective = 0.0;   ///< the model's objective there (LayoutValue::objective)
  LayoutValue value;        ///< the model's values there
  int best_start = -1;
  std::vector<LocalResult> starts;  ///< per start, in start order (the global one last)
  /// The global phase: its best point's objective (+inf when it found no feasible point) and
  /// what it did; empty when there was none.
  double global_objective = 0.0;
  std::string global_message;
  [[nodiscard]] bool ok() const { return status == OptimizeStatus::kSolved; }
  /// No start succeeded and none ended as a solver's honest "infeasible": every one failed in
  /// the solver (an error, NaN rows, a failed evaluation, the iteration limit).
  [[nodiscard]] bool solver_failed() const;
};

/// The start centres of start s (2 N, m): `initial` for s = 0 when given, else each centre
/// uniform in its region (rejection in the region's bounding box), the whole layout redrawn up
/// to 200 times until the gap rows hold. Deterministic in (seed, s).
Eigen::VectorXd StartCentres(const LayoutProblem& problem, const OptimizeOptions& options, int s);

/// The global phase alone (options.global_evaluations > 0): the best feasible centres ISRES
/// found (2 N, m), or nullopt with the reason in `message`. Deterministic in the seed.
/// With `outside` (cup index, centre -> how far the centre lies outside where it may go, m;
/// <= 0 where it may go), that replaces the problem's convex regions as the containment rows:
/// the global phase then ranges over a whole non-convex region, every assignment at once.
std::optional<Eigen::VectorXd> GlobalSearch(
    const LayoutProblem& problem, const OptimizeOptions& options, double* objective,
    std::string* message, const std::function<double(int, const Eigen::Vector2d&)>& outside = {});

/// Multistart: every start solved by SolveLocal, in parallel; the best is the lowest objective
/// among the ok() starts, ties to the lowest start index. Throws std::invalid_argument when
/// the options are not valid or `initial` has the wrong size.
OptimizeResult OptimizeLayout(const LayoutProblem& problem, const OptimizeOptions& options);

}  // namespace holdfast
