#pragma once
/// @file
/// Feasibility on the whole allowed region: N cup centres placed in a placement
/// region (non-convex, with holes, in several components), pairwise at least a distance apart.
/// Many diverse packings, cheaply, as the starts of the global layout search.
///
/// Two methods. Greedy passes over candidate points (random points of the region, uniform by
/// area, and the corners of its convex pieces drawn in): farthest-point passes from each extreme
/// direction and from random points (spread layouts, good starts for the model), sweeps along a
/// direction (the extreme point first: tight, corner-first packings) and passes in random order.
/// When they find few packings, penalty relaxations: L-BFGS (NLopt) on the squared overlaps and
/// the squared depth outside the region (RegionBoundary::SignedDistance) from random starts.
/// Every packing returned is checked: each centre `clearance` inside the region, each pair
/// `distance` apart. Deterministic in the seed.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/region_query.h"
#include "holdfast/geometry/placement_region.h"

namespace holdfast {

struct PackingOptions {
  int packings = 16;     ///< distinct packings wanted (>= 1)
  int samples = 600;     ///< random candidate points in the region (>= 1)
  int relaxations = 16;  ///< penalty restarts at most, when the greedy passes find too few
  std::uint64_t seed = 1;
  /// m: every centre at least this far inside the region (the solvers' slack), >= 0.
  double clearance = 0.0;
  /// Says which field is wrong and why.
  bool IsValid(std::string* why) const;
};

/// One packing: the centres (m) and the pass that found it ("spread", "sweep", "random",
/// "relaxation").
struct Packing {
  std::vector<Eigen::Vector2d> centres;
  std::string method;
};

struct PackingResult {
  /// Distinct packings (no two with every centre within distance / 2 of a centre of the other),
  /// spread ones first. Empty when none was found (not a proof that none exists).
  std::vector<Packing> packings;
  int greedy_passes = 0;  ///< greedy passes run
  int relaxations = 0;    ///< penalty relaxations run
  int candidates = 0;     ///< candidate points of the greedy passes
  int most_placed = 0;    ///< most centres any pass placed (n when some packing was found)
  /// What was tried and found, one sentence.
  std::string message;
};

/// Packs `n` centres in `region` (its `boundary` made from it), pairwise at least `distance` (m)
/// apart. Throws std::invalid_argument for n < 1, a negative distance or invalid options.
PackingResult PackCentres(const PlacementRegion& region, const RegionBoundary& boundary, int n,
                          double distance, const PackingOptions& options);

}  // namespace holdfast
