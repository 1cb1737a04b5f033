#pragma once
/// @file
/// Queries on a whole placement region (non-convex, with holes, in several components), for the
/// global layout search: the signed distance of a point to the region's boundary, and the convex
/// piece of free space grown about a point.
///
/// The grown piece replaces the fixed convex decomposition as a cup's constraint during a local
/// solve: it is the intersection of half-planes, one per obstacle edge that would otherwise enter
/// it, each the tangent to that edge at its point nearest the seed (nearest edges first). So it
/// contains the seed's clearance disc, lies inside the region's component that holds the seed,
/// and a convex obstacle (a hole, a rounded notch) costs one row whatever its vertex count. A cup
/// that ends a solve against a row touching the boundary far from it ("a cut", not a wall) has
/// room beyond: the piece is grown again about where it ended (the search's piece hopping).
/// All lengths in metres, in the region's double coordinates.

#include <Eigen/Core>
#include <vector>

#include "holdfast/geometry/placement_region.h"

namespace holdfast {

/// The boundary of a placement region as segments, with the component each belongs to, for
/// repeated queries (built once per region: O(edges)).
class RegionBoundary {
 public:
  explicit RegionBoundary(const PlacementRegion& region);

  /// The component holding p (inside its outline, outside its holes), or -1.
  [[nodiscard]] int ComponentOf(const Eigen::Vector2d& p) const;
  /// Distance from p to the nearest boundary edge, positive inside the region, negative outside,
  /// m; `nearest` (if not null) gets the boundary point. -inf for an empty region.
  double SignedDistance(const Eigen::Vector2d& p, Eigen::Vector2d* nearest = nullptr) const;

  [[nodiscard]] int num_components() const { return static_cast<int>(first_.size()) - 1; }
  [[nodiscard]] int num_edges() const { return static_cast<int>(from_.size()); }
  /// Edge e from from(e) to to(e); the region lies to its left.
  [[nodiscard]] const Eigen::Vector2d& from(int e) const { return from_[e]; }
  [[nodiscard]] const Eigen::Vector2d& to(int e) const { return to_[e]; }
  /// Edges of component c are first(c) .. first(c + 1) - 1.
  [[nodiscard]] int first(int c) const { return first_[c]; }
  /// Bounding box of component c, m.
  [[nodiscard]] const Eigen::AlignedBox2d& box(int c) const { return boxes_[c]; }
  /// Diagonal of the whole region's bounding box, m (the scale of its tolerances).
  [[nodiscard]] double scale() const { return scale_; }

 private:
  std::vector<Eigen::Vector2d> from_, to_;
  std::vector<int> first_;  // num_components + 1 offsets into the edges
  std::vector<Eigen::AlignedBox2d> boxes_;
  std::vector<RegionComponent> components_;
  double scale_ = 0.0;
};

/// The convex polygon `poly` (counter-clockwise, m) clipped by the half-plane n . x <= c
/// (Sutherland-Hodgman); fewer than three vertices when the half-plane leaves nothing of it.
std::vector<Eigen::Vector2d> ClipConvexPolygon(const std::vector<Eigen::Vector2d>& poly,
                                               const Eigen::Vector2d& n, double c);

/// A convex piece of free space about a seed (see the file comment).
struct GrownPiece {
  /// Empty (no vertices) when the seed lies outside the region or on its boundary.
  ConvexPiece piece;
  /// Per row of `piece`: the boundary point its line touches, m (the nearest point of the edge
  /// that made it). A centre on the row far from this point is against a cut, not a wall.
  std::vector<Eigen::Vector2d> touch;
  int component = -1;  ///< the component holding the seed
  [[nodiscard]] bool empty() const { return piece.vertices.empty(); }
};

/// The convex piece of free space about `seed`: every point of it lies in the closed region, and
/// it holds the disc about the seed of its clearance (SignedDistance). O(E + k log E + k^2) for a
/// component of E edges and k rows.
GrownPiece GrowConvexPiece(const RegionBoundary& boundary, const Eigen::Vector2d& seed);

}  // namespace holdfast
