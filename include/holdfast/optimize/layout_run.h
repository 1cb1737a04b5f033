#pragma once
/// @file
/// `holdfast optimize` end to end: the allowed region of the cup on the part's face (CGAL), the
/// assignment of convex pieces to cups, the optimiser's multistart, the hand layouts it must
/// beat, and the exact feasibility check of the result.

#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/optimize/layout_optimizer.h"

namespace holdfast {

struct LayoutRunOptions {
  LayoutObjective objective = LayoutObjective::kHold;
  int count = 4;          ///< cups to place
  double margin = 0.005;  ///< m, footprint to the face's edges, holes and keep-outs
  double gap = 0.005;     ///< m, between footprints
  OptimizeOptions optimize;
  /// Angles (rad) a cup that is not round may take, each cup its own (CandidateAngles makes
  /// a set); empty: the cup's own angle only. Ignored for round cups.
  std::vector<double> angles;
  bool IsValid(std::string* why) const;
};

/// A simple layout a designer would draw by hand, evaluated by the model.
struct HandLayout {
  std::string name;              ///< "inset corners", "ring around G"
  std::vector<Cup> cups;         ///< placed
  bool feasible = false;         ///< CheckLayout passes
  LayoutValue value;             ///< when feasible
};

struct LayoutRun {
  OptimizeStatus status = OptimizeStatus::kNoFeasible;
  std::string message;
  std::vector<Cup> cups;         ///< the optimised cups, placed
  std::vector<double> angles;    ///< each cup's angle, rad (turned about its lip centre)
  LayoutValue value;             ///< the model's worst values there
  LayoutCheck check;             ///< exact feasibility of the result
  LayoutObjective objective = LayoutObjective::kHold;  ///< what was minimised
  std::string assignment;        ///< which piece assignment won
  /// How the layout was searched, for the report: "SLSQP (NLopt), 4 starts per assignment,
  /// seed 1; global phase: 500 ISRES evaluations, its best feasible point 0.1757".
  std::string search;
  std::vector<HandLayout> hands; ///< the baselines
  PlacementRegion region;        ///< where the cup's centre may go (at the winning angle)
  /// No layout, and every attempt (each assignment, with both solvers) failed in the solvers
  /// (errors, NaN rows, iteration limits): an internal failure, not a design that cannot hold.
  bool solver_failed = false;
  [[nodiscard]] bool ok() const { return status == OptimizeStatus::kSolved && check.feasible; }
};

/// True for a cup whose footprint does not change when it turns (a circular lip).
bool IsRound(const Cup& cup);

/// Angles (rad) that cover a cup's turns in steps of at most `step` (rad) over its symmetry
/// period: a quarter turn for square lips, a half turn for rectangles and ovals, a full turn
/// for polygons; {0} for round cups or step <= 0.
std::vector<double> CandidateAngles(const Cup& cup, double step);

/// "30 deg" for messages.
std::string FormatDegrees(double radians);

/// Places `options.count` copies of `cup` (its lip centred anywhere; it is moved) on `face`.
/// Pieces of the allowed region are assigned to cups nearest to each hand layout's positions
/// (two assignments), each solved with OptimizeLayout; the best feasible result wins. A cup
/// that is not round is first tried with every cup at each of `options.angles` (one region per
/// angle); then each cup in turn tries the other angles with the others kept (one local solve
/// each), keeping a turn when it lowers the objective. Throws
/// std::invalid_argument for invalid options.
LayoutRun RunLayout(const Face& face, const Cup& cup, double p_atm,
                    const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                    const Eigen::Vector3d& com, const LayoutRunOptions& options);

}  // namespace holdfast
