#pragma once
// The local back ends of SolveLocal (private): each maps its solver's outcome to a LocalStatus
// in one place and fills status, message, centres, epigraph and iterations. SolveLocal then
// checks feasibility and evaluates the model's objective.

#include <Eigen/Core>

#include "holdfast/optimize/layout_optimizer.h"
#include "holdfast/optimize/layout_problem.h"
#include "optimize/injected_fault.h"

namespace holdfast::detail {

/// `fault`: the fault injected into this solve's callbacks (kNone in production).
LocalResult SolveWithIpopt(const LayoutProblem& problem, const Eigen::VectorXd& x0,
                           const OptimizeOptions& options, internal::InjectedFault::Kind fault);
LocalResult SolveWithNlopt(const LayoutProblem& problem, const Eigen::VectorXd& x0,
                           const OptimizeOptions& options, internal::InjectedFault::Kind fault);

}  // namespace holdfast::detail
