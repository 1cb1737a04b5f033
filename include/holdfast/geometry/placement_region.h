#pragma once
/// @file
/// Where a cup may go on the part's face (docs/model.md "Layout optimisation"), and the
/// exact check that a layout keeps every footprint on the face and the footprints apart.
///
/// Conventions (all lengths in metres, angles in radians):
///
/// - **Footprint.** The part of the face a cup covers: its lip region grown by its rim,
///   F = L (+) D(rim), with (+) the Minkowski sum and D(r) the closed disc of radius r about the
///   origin. Every lip of lip.h is "core grown by a disc": a circle of radius r is a point grown by
///   r, a rounded rectangle with corner radius r is the rectangle of its arc centres grown by r (a
///   segment for an oval), a polygon is itself grown by 0. So F = C (+) D(rho) with the core C a
///   point, a segment or a simple polygon, and rho = arc radius + rim: the *footprint radius*.
/// - **Reference point.** A cup's position is its lip's `Lip::center()`, the point the lip was
///   placed at (a circle's centre, a rectangle's centre, a polygon lip's `center` argument).
///   `PlaceCup(cup, p, angle)` moves a cup so that its centre is p and it is turned by `angle`
///   about its centre, relative to the cup as given.
/// - **Margin m.** Every footprint stays at least m away from the face's outline, from every hole
///   and from every keep-out: F (+) D(m) lies in outer \ (holes u keep-outs).
/// - **Gap g.** Footprints of different cups are at least g apart (with rim = 0: the lips).
///
/// The region of positions p at angle a where the footprint fits is
///
///   R = outer (-) S  minus  U_i (H_i (+) (-S)),   S = Q(a) (C (+) D(rho + m)),
///
/// with (-) the erosion ({p : p + S in outer}), Q(a) the rotation by a, H_i the holes and
/// keep-outs, -S the footprint with margin reflected through its
/// reference point. It is computed with CGAL's exact kernel (Minkowski sums by reduced
/// convolution, regularised Boolean operations) after one approximation: the disc D(rho + m) is
/// replaced by the circumscribed regular N-gon with edge normals at angles 2 pi k / N in the
/// cup's own frame (N a multiple of 4; for a round footprint in the face's frame, whatever the
/// angle), so the polygonal S contains the true one and R is
/// **inside** the true region. The N-gon lies within D((rho + m) sec(pi / N)), so R contains every
/// position whose exact clearance (as CheckLayout reports it) is at least
/// `PlacementRegion::polygon_excess` = (rho + m)(sec(pi / N) - 1) <= PlacementOptions::tolerance.
/// Segment lips and the face are exact (with rho + m = 0 there is no disc at all); the only
/// other errors are the roundings of the N-gon's vertices and of the results (vertices, a, b,
/// areas) to doubles, relative 1e-16.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/footprint.h"

namespace holdfast {

struct PlacementOptions {
  /// Largest amount (m) by which the polygonised disc may stick out of the true one: the
  /// region loses at most a band of positions whose exact clearance is below this.
  double tolerance = 1e-5;
  /// Merge the triangles of the decomposition into larger convex pieces (Hertel-Mehlhorn:
  /// remove a diagonal when both its ends stay convex, longest first; every diagonal left is
  /// essential, which for a region without holes means at most 4x the fewest convex pieces).
  bool merge_pieces = true;
  /// Fewest sides of the polygonised disc (rounded up to a multiple of 4, at least 8).
  int min_disc_sides = 8;

  /// True when every field is usable; otherwise `why` says which field is wrong and why.
  bool IsValid(std::string* why) const;
};

/// One convex piece of a placement region: p is in the piece iff a p <= b (row-wise).
struct ConvexPiece {
  /// k x 2, one row per edge: the unit outward normal of the edge (rows have norm 1).
  Eigen::MatrixX2d a;
  /// k, the edge's offset along its normal, m: a.row(e) . v = b(e) for the edge's vertices.
  Eigen::VectorXd b;
  /// The k vertices, counter-clockwise, no three collinear; edge e runs from vertex e to e+1.
  Ring vertices;
  /// Area, m^2.
  double area = 0.0;

  /// Largest a p - b over the rows, m: <= 0 inside, the distance outside along the worst row.
  [[nodiscard]] double Violation(const Eigen::Vector2d& p) const;
};

/// One connected component of a placement region: an outline with holes.
struct RegionComponent {
  Ring outer;               ///< counter-clockwise
  std::vector<Ring> holes;  ///< clockwise
};

/// The positions of a cup's reference point at one angle where its footprint fits on the face.
struct PlacementRegion {
  /// The region as polygons with holes (for pictures and reports).
  std::vector<RegionComponent> components;
  /// A decomposition of the region into convex pieces with disjoint interiors covering it,
  /// largest area first. Along a polygonised curve every edge needs its own piece (a convex
  /// piece cannot hold two edges of a convex obstacle), so curved holes bring many small pieces.
  std::vector<ConvexPiece> pieces;
  /// Area of the region, m^2 (exact area of the computed polygons, rounded once).
  double area = 0.0;
  /// Sides N of the polygonised disc and the excess (rho + m)(sec(pi / N) - 1), m (0 when the
  /// footprint and margin need no disc).
  int disc_sides = 0;
  double polygon_excess = 0.0;
  /// What was computed, or why there is nowhere to put the cup.
  std::string message;

  [[nodiscard]] bool empty() const { return pieces.empty(); }
  /// True when p lies in some piece (within `slack` m of it).
  [[nodiscard]] bool Contains(const Eigen::Vector2d& p, double slack = 0.0) const;
};

/// The lip moved so that its centre is `position` (m) and turned by `angle` (rad) about that
/// centre, relative to the lip as given: x -> position + R(angle) (x - lip.center()).
Lip PlaceLip(const Lip& lip, const Eigen::Vector2d& position, double angle);

/// A footprint, or a Cup or anything else built on one, moved by PlaceLip (the rest kept).
template <class F>
F PlaceCup(const F& cup, const Eigen::Vector2d& position, double angle) {
  F placed = cup;
  placed.lip = PlaceLip(cup.lip, position, angle);
  return placed;
}

/// Radius (m) of the smallest disc about the lip centre holding the footprint (lip grown by rim).
/// Two cups whose centres are at least FootprintBoundingRadius(a) + FootprintBoundingRadius(b) +
/// gap apart keep the gap whatever their angles: the smooth constraint |c_a - c_b|^2 >= (R_a +
/// R_b + g)^2 for the optimiser. For round cups R is the lip radius plus the rim and the
/// constraint is exact; for others it is conservative (CheckLayout is the exact test).
double FootprintBoundingRadius(const Footprint& cup);

/// The exclusion zone of two cups at fixed angles, for a linear gap constraint between non-round
/// cups: with d = c_a - c_b the difference of their centres (m), the footprints of `a` turned by
/// `angle_a` and `b` turned by `angle_b` come closer than `gap` only if d lies in the interior of
/// the zone Z = (C_a - C_b) (+) D(rho_a + rho_b + gap), C the cores (convex hulls of them for
/// non-convex polygon lips). The returned piece is the circumscribed polygon of Z (its disc an
/// N-gon within PlacementOptions::tolerance), so it holds Z: any row k with
/// a.row(k) d >= b(k) is a sufficient linear constraint (choose one row per pair, as one piece per
/// cup for containment). For two round cups Z is the disc |d| < R_a + R_b + gap.
ConvexPiece PairExclusionZone(const Footprint& a, double angle_a, const Footprint& b,
                              double angle_b, double gap, const PlacementOptions& options = {});

/// The region of `cup`'s reference point, turned by `angle` (rad) about its centre, where its
/// footprint keeps `margin` (m, >= 0) from the outline, the holes and the keep-outs of `face`
/// (simple rings, holes inside the outline, as after validation; any orientation: each ring is
/// taken counter-clockwise for the sums). An empty region is data (with a
/// message); negative margin or invalid options throw std::invalid_argument, a lip that is not
/// of the core-plus-disc form throws GeometryError.
PlacementRegion ComputePlacementRegion(const Face& face, const Footprint& cup, double angle,
                                       double margin, const PlacementOptions& options = {});

/// Result of CheckLayout.
struct LayoutCheck {
  /// Every footprint on the face with the margin and every pair apart by the gap, decided in
  /// exact arithmetic on the given double coordinates.
  bool feasible = true;
  /// Smallest signed clearance over every constraint, m: distance minus what is required
  /// (margin for outline, holes, keep-outs; gap for pairs). Positive when feasible. Where two
  /// shapes overlap it is minus the required amount, minus the footprint radii and minus how
  /// far the deepest core vertex lies across (a measure of violation, not a penetration depth).
  double worst_clearance = 0.0;
  /// Per cup, its own worst clearance, m (against the face and against the other cups).
  std::vector<double> cup_clearance;
  /// One sentence per violated constraint, cups, holes and keep-outs numbered from 0, e.g.
  /// "cup 2 comes within 1.2 mm of hole 0 (margin 5 mm)", "cups 1 and 3 are 0.8 mm apart
  /// (gap 5 mm)".
  std::vector<std::string> violations;

  [[nodiscard]] bool ok() const { return feasible; }
};

/// Exact feasibility of placed cups on `face` (validated: simple rings; inclusion tests do not
/// depend on orientation) with margin and gap (m).
/// Distances are between the footprints' cores (exact squared distances between segments in
/// CGAL's exact kernel), compared exactly with (rho + margin)^2 or (rho_a + rho_b + gap)^2;
/// a footprint crossing a boundary or containing an obstacle is found by exact intersection
/// and inclusion tests. Shapes whose cores touch count as overlapping, so with zero margin, gap
/// and rim a polygon lip touching the outline (or another polygon lip) is reported although it
/// keeps the required distance 0.
LayoutCheck CheckLayout(const Face& face, const std::vector<Footprint>& cups, double margin,
                        double gap);
/// The same for cups (or anything built on a Footprint).
template <class F>
LayoutCheck CheckLayout(const Face& face, const std::vector<F>& cups, double margin, double gap) {
  return CheckLayout(face, std::vector<Footprint>(cups.begin(), cups.end()), margin, gap);
}

}  // namespace holdfast
