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
  LayoutValue value;             ///< the model's worst values there
  LayoutCheck check;             ///< exact feasibility of the result
  LayoutObjective objective = LayoutObjective::kHold;  ///< what was minimised
  std::string assignment;        ///< which piece assignment won
  std::vector<HandLayout> hands; ///< the baselines
  PlacementRegion region;        ///< where the cup's centre may go
  [[nodiscard]] bool ok() const { return status == OptimizeStatus::kSolved && check.feasible; }
};

/// Places `options.count` copies of `cup` (its lip centred anywhere; it is moved) on `face`.
/// Pieces of the allowed region are assigned to cups nearest to each hand layout's positions
/// (two assignments), each solved with OptimizeLayout; the best feasible result wins. Throws
/// std::invalid_argument for invalid options.
LayoutRun RunLayout(const Face& face, const Cup& cup, double p_atm,
                    const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                    const Eigen::Vector3d& com, const LayoutRunOptions& options);

}  // namespace holdfast
