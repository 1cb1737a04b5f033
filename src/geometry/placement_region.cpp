// Placement regions and the exact layout check (issue 4 item 2). The only translation unit that
// includes CGAL's Minkowski sums, Boolean set operations and triangulations: they compile slowly.
#include "holdfast/geometry/placement_region.h"

#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_triangulation_decomposition_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry/exact_polygon.h"
#include "text/number_text.h"

namespace holdfast {
namespace detail {
namespace {

using exact::CounterClockwise;
using exact::FT;
using exact::Kernel;
using exact::Point;
using exact::Polygon;
using exact::PolygonSet;
using exact::PolygonWithHoles;
using exact::Segment;
using exact::ToEigen;
using exact::ToPoint;
using exact::ToRing;

constexpr double kPi = std::numbers::pi;

Eigen::Matrix2d Rotation(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix2d q;
  q << c, -s, s, c;
  return q;
}

// ---------------------------------------------------------------------------------------------
// The footprint as a core grown by a disc (header, "Footprint").

struct Core {
  std::vector<Eigen::Vector2d> points;  // 1: a point, 2: a segment, >= 3: a CCW simple polygon
  double radius = 0.0;                  // arc radius + rim, m
};

Core FootprintCore(const Lip& lip, double rim) {
  if (!(std::isfinite(rim) && rim >= 0.0)) {
    throw std::invalid_argument("cup rim must be finite and >= 0 (got " + std::to_string(rim) +
                                ")");
  }
  Core core;
  core.radius = rim;
  double arc_radius = -1.0;
  for (const auto& p : lip.pieces()) {
    if (p.kind == LipPiece::Kind::kArc) {
      if (!(p.sweep > 0.0)) {
        throw GeometryError("placement: a lip with concave arcs is not a core grown by a disc");
      }
      if (arc_radius < 0.0) {
        arc_radius = p.radius;
      }
      if (std::abs(p.radius - arc_radius) > 1e-12 * arc_radius) {
        throw GeometryError(
            "placement: a lip with arcs of different radii is not a core grown "
            "by a disc");
      }
      // Consecutive arcs of an oval share their centre: keep one.
      if (core.points.empty() || (core.points.back() - p.center).norm() > 1e-12 * p.radius) {
        core.points.push_back(p.center);
      }
    }
  }
  if (arc_radius < 0.0) {
    core.points = lip.Vertices();
    return core;
  }
  if (core.points.size() > 1 &&
      (core.points.front() - core.points.back()).norm() <= 1e-12 * arc_radius) {
    core.points.pop_back();
  }
  core.radius += arc_radius;
  return core;
}

// Sides of the circumscribed regular polygon for a disc of radius d: the smallest multiple of 4
// (at least min_sides) with d (sec(pi / N) - 1) <= tolerance.
int DiscSides(double d, const PlacementOptions& options) {
  int n = std::max(8, 4 * ((options.min_disc_sides + 3) / 4));
  while (n < (1 << 14) && d * (1.0 / std::cos(kPi / n) - 1.0) > options.tolerance) {
    n += 4;
  }
  return n;
}

// The regular N-gon circumscribing the disc of radius d about the origin, edge normals at
// angle + 2 pi k / N; vertices at d sec(pi / N) in the bisecting directions. CCW.
std::vector<Eigen::Vector2d> CircumscribedPolygon(double d, int n, double angle) {
  std::vector<Eigen::Vector2d> v;
  const double r = d / std::cos(kPi / n);
  for (int k = 0; k < n; ++k) {
    const double t = angle + (2 * k + 1) * kPi / n;
    v.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return v;
}

// S = core (+) N-gon(d) as an exact polygon (CCW), with the core in the placed frame.
Polygon GrownCore(const Core& core, double d, int n, double angle) {
  if (d == 0.0) {
    if (core.points.size() < 3) {
      throw GeometryError("placement: footprint of zero area");
    }
    Polygon p;
    for (const auto& v : core.points) {
      p.push_back(ToPoint(v));
    }
    return p;
  }
  const std::vector<Eigen::Vector2d> disc = CircumscribedPolygon(d, n, angle);
  Polygon core_polygon;
  for (const auto& v : core.points) {
    core_polygon.push_back(ToPoint(v));
  }
  if (core.points.size() < 3 || core_polygon.is_convex()) {
    // Convex core: the sum is the hull of the disc polygon translated to every core vertex.
    std::vector<Point> pts;
    for (const auto& c : core.points) {
      for (const auto& v : disc) {
        pts.push_back(ToPoint(c) + (ToPoint(v) - CGAL::ORIGIN));
      }
    }
    Polygon hull;
    CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull.container()));
    return hull;
  }
  Polygon disc_polygon;
  for (const auto& v : disc) {
    disc_polygon.push_back(ToPoint(v));
  }
  // Holes of the sum (pockets of a very non-convex lip) are left filled: a larger S is safe.
  return CGAL::minkowski_sum_2(core_polygon, disc_polygon).outer_boundary();
}

Polygon Reflected(const Polygon& p) {
  Polygon r;
  for (const auto& v : p.container()) {
    r.push_back(Point(-v.x(), -v.y()));
  }
  return r;  // a point reflection is a half turn: still CCW
}

// ---------------------------------------------------------------------------------------------
// Convex pieces: triangulate, then merge triangles across diagonals whose ends stay convex.

std::vector<std::vector<Point>> MergedConvexPieces(const PolygonWithHoles& pwh, bool merge) {
  std::vector<Polygon> triangles;
  CGAL::Polygon_triangulation_decomposition_2<Kernel> decompose;
  decompose(pwh, std::back_inserter(triangles));

  std::vector<Point> points;
  std::map<Point, int> ids;
  auto id_of = [&](const Point& p) {
    auto [it, inserted] = ids.emplace(p, static_cast<int>(points.size()));
    if (inserted) {
      points.push_back(p);
    }
    return it->second;
  };
  std::vector<std::vector<int>> pieces;
  for (auto& t : triangles) {
    if (t.orientation() == CGAL::CLOCKWISE) {
      t.reverse_orientation();
    }
    pieces.push_back({id_of(t[0]), id_of(t[1]), id_of(t[2])});
  }
  if (merge) {
    std::map<std::pair<int, int>, std::vector<int>> owners;
    for (int t = 0; t < static_cast<int>(pieces.size()); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int u = pieces[t][k], v = pieces[t][(k + 1) % 3];
        owners[{std::min(u, v), std::max(u, v)}].push_back(t);
      }
    }
    // Longest diagonals first: fewer, rounder pieces.
    std::vector<std::pair<double, std::pair<int, int>>> diagonals;
    for (const auto& [edge, who] : owners) {
      if (who.size() == 2) {
        diagonals.push_back(
            {-(ToEigen(points[edge.first]) - ToEigen(points[edge.second])).squaredNorm(), edge});
      }
    }
    std::sort(diagonals.begin(), diagonals.end());
    std::vector<int> parent(pieces.size());
    for (size_t i = 0; i < parent.size(); ++i) {
      parent[i] = static_cast<int>(i);
    }
    auto find = [&](int i) {
      while (parent[i] != i) {
        i = parent[i] = parent[parent[i]];
      }
      return i;
    };
    for (const auto& [len, edge] : diagonals) {
      const auto& who = owners[edge];
      const int p = find(who[0]), q = find(who[1]);
      if (p == q) {
        continue;
      }
      std::vector<int>& a = pieces[p];
      std::vector<int>& b = pieces[q];
      const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
      // In a the directed edge s -> e; in b it runs e -> s.
      int i = 0;
      while (i < na && !((a[i] == edge.first || a[i] == edge.second) &&
                         (a[(i + 1) % na] == edge.first || a[(i + 1) % na] == edge.second))) {
        ++i;
      }
      if (i == na) {
        continue;
      }
      const int s = a[i], e = a[(i + 1) % na];
      int j = 0;
      while (j < nb && !(b[j] == e && b[(j + 1) % nb] == s)) {
        ++j;
      }
      if (j == nb) {
        continue;
      }
      std::vector<int> merged;
      for (int k = 1; k <= na; ++k) {
        merged.push_back(a[(i + k) % na]);  // e ... s
      }
      for (int k = 2; k < nb; ++k) {
        merged.push_back(b[(j + k) % nb]);  // after s, before e
      }
      const int m = static_cast<int>(merged.size());
      auto convex_at = [&](int k) {
        return CGAL::orientation(points[merged[(k + m - 1) % m]], points[merged[k]],
                                 points[merged[(k + 1) % m]]) != CGAL::RIGHT_TURN;
      };
      if (!convex_at(na - 1) || !convex_at(0)) {
        continue;  // s sits at na - 1, e at 0
      }
      a = std::move(merged);
      pieces[q].clear();
      parent[q] = p;
    }
  }
  std::vector<std::vector<Point>> out;
  for (const auto& piece : pieces) {
    if (piece.empty()) {
      continue;
    }
    std::vector<Point> v;
    const int n = static_cast<int>(piece.size());
    for (int k = 0; k < n; ++k) {
      if (CGAL::orientation(points[piece[(k + n - 1) % n]], points[piece[k]],
                            points[piece[(k + 1) % n]]) != CGAL::COLLINEAR) {
        v.push_back(points[piece[k]]);
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

ConvexPiece MakePiece(const std::vector<Point>& exact) {
  ConvexPiece piece;
  const int n = static_cast<int>(exact.size());
  piece.area = CGAL::to_double(CGAL::polygon_area_2(exact.begin(), exact.end(), Kernel()));
  piece.a.resize(n, 2);
  piece.b.resize(n);
  for (const auto& p : exact) {
    piece.vertices.push_back(ToEigen(p));
  }
  for (int e = 0; e < n; ++e) {
    const Eigen::Vector2d d = piece.vertices[(e + 1) % n] - piece.vertices[e];
    const Eigen::Vector2d normal = Eigen::Vector2d(d.y(), -d.x()).normalized();
    piece.a.row(e) = normal.transpose();
    piece.b(e) = normal.dot(piece.vertices[e]);
  }
  return piece;
}

// ---------------------------------------------------------------------------------------------
// The exact layout check.

// A core or a face ring in exact form, with its double copy for the distance filter.
struct Shape {
  std::vector<Point> points;
  std::vector<Eigen::Vector2d> approx;
  bool region = false;  // a polygon (>= 3 points): inclusion tests apply
};

Shape MakeShape(const std::vector<Eigen::Vector2d>& points) {
  Shape s;
  s.approx = points;
  for (const auto& p : points) {
    s.points.push_back(ToPoint(p));
  }
  s.region = points.size() >= 3;
  return s;
}

int EdgeCount(const Shape& s) {
  const int n = static_cast<int>(s.points.size());
  return n == 1 ? 1 : (n == 2 ? 1 : n);  // a point is one degenerate edge
}

double SquaredDistanceApprox(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                             const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - p).squaredNorm();
}

bool SegmentsCrossApprox(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  const bool a_point = a == b, c_point = c == d;
  // A point meets a segment only on its line; then, as collinear segments do, where the boxes
  // meet (a point on the segment's line but off the segment is no crossing).
  if ((a_point && d3 != 0) || (c_point && d1 != 0)) {
    return false;
  }
  if (a_point || c_point || (d1 == 0 && d2 == 0)) {
    return std::max(std::min(a.x(), b.x()), std::min(c.x(), d.x())) <=
               std::min(std::max(a.x(), b.x()), std::max(c.x(), d.x())) &&
           std::max(std::min(a.y(), b.y()), std::min(c.y(), d.y())) <=
               std::min(std::max(a.y(), b.y()), std::max(c.y(), d.y()));
  }
  return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) &&
         ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
}

double EdgeDistanceApprox(const Shape& a, int i, const Shape& b, int j) {
  const int na = static_cast<int>(a.approx.size()), nb = static_cast<int>(b.approx.size());
  const Eigen::Vector2d& a0 = a.approx[i];
  const Eigen::Vector2d& a1 = a.approx[(i + 1) % na];
  const Eigen::Vector2d& b0 = b.approx[j];
  const Eigen::Vector2d& b1 = b.approx[(j + 1) % nb];
  if (SegmentsCrossApprox(a0, a1, b0, b1)) {
    return 0.0;
  }
  return std::min({SquaredDistanceApprox(a0, b0, b1), SquaredDistanceApprox(a1, b0, b1),
                   SquaredDistanceApprox(b0, a0, a1), SquaredDistanceApprox(b1, a0, a1)});
}

FT EdgeDistanceExact(const Shape& a, int i, const Shape& b, int j) {
  const int na = static_cast<int>(a.points.size()), nb = static_cast<int>(b.points.size());
  const Point& a0 = a.points[i];
  const Point& a1 = a.points[(i + 1) % na];
  const Point& b0 = b.points[j];
  const Point& b1 = b.points[(j + 1) % nb];
  const bool pa = na == 1, pb = nb == 1;
  if (pa && pb) {
    return CGAL::squared_distance(a0, b0);
  }
  if (pa) {
    return CGAL::squared_distance(a0, Segment(b0, b1));
  }
  if (pb) {
    return CGAL::squared_distance(b0, Segment(a0, a1));
  }
  return CGAL::squared_distance(Segment(a0, a1), Segment(b0, b1));
}

// Exact squared distance between the boundaries of two shapes. Pairs are first ranked by the
// double distance; only those within a rounding slack of the best are evaluated exactly.
FT BoundarySquaredDistance(const Shape& a, const Shape& b, double scale) {
  const int ea = EdgeCount(a), eb = EdgeCount(b);
  std::vector<double> approx(static_cast<size_t>(ea) * eb);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < ea; ++i) {
    for (int j = 0; j < eb; ++j) {
      best = std::min(best, approx[i * eb + j] = EdgeDistanceApprox(a, i, b, j));
    }
  }
  // Double distances are within ~1e-15 scale of the truth; 1e-9 scale leaves ample room.
  const double slack = 1e-9 * scale;
  const double limit = std::pow(std::sqrt(best) + slack, 2);
  bool any = false;
  FT exact = 0;
  for (int i = 0; i < ea; ++i) {
    for (int j = 0; j < eb; ++j) {
      if (approx[i * eb + j] > limit) {
        continue;
      }
      const FT d = EdgeDistanceExact(a, i, b, j);
      if (!any || d < exact) {
        exact = d;
      }
      any = true;
    }
  }
  return exact;
}

bool Inside(const Shape& region, const Point& p) {
  return CGAL::bounded_side_2(region.points.begin(), region.points.end(), p, Kernel()) ==
         CGAL::ON_BOUNDED_SIDE;
}

// How far the deepest point of `a` lies inside (inside = true) or outside `region`, m (double).
double Depth(const Shape& a, const Shape& region, bool inside) {
  double depth = 0.0;
  for (size_t k = 0; k < a.points.size(); ++k) {
    const auto side =
        CGAL::bounded_side_2(region.points.begin(), region.points.end(), a.points[k], Kernel());
    if ((side == CGAL::ON_BOUNDED_SIDE) != inside || side == CGAL::ON_BOUNDARY) {
      continue;
    }
    double d = std::numeric_limits<double>::infinity();
    const int n = static_cast<int>(region.approx.size());
    for (int e = 0; e < n; ++e) {
      d = std::min(
          d, SquaredDistanceApprox(a.approx[k], region.approx[e], region.approx[(e + 1) % n]));
    }
    depth = std::max(depth, std::sqrt(d));
  }
  return depth;
}

struct Relation {
  bool violated = false;
  bool overlap = false;    // the shapes cross or one holds the other
  double distance = 0.0;   // between the grown shapes, m (when not overlapping)
  double clearance = 0.0;  // distance minus the requirement, m
};

// `a` grown by ra must keep `need` from `b` grown by rb. `b_is_container`: a must lie inside b
// (the outline); otherwise the two must be disjoint (a hole, a keep-out, another cup).
Relation Relate(const Shape& a, double ra, const Shape& b, double rb, double need,
                bool b_is_container, double scale) {
  Relation r;
  const FT d2 = BoundarySquaredDistance(a, b, scale);
  const FT required = FT(ra) + FT(rb) + FT(need);
  const double total = ra + rb + need;
  double depth = 0.0;
  if (d2 == 0) {
    r.overlap = true;
  } else if (b_is_container) {
    if (!Inside(b, a.points[0])) {
      r.overlap = true;
      depth = Depth(a, b, false);
    }
  } else if ((b.region && Inside(b, a.points[0])) || (a.region && Inside(a, b.points[0]))) {
    r.overlap = true;
    depth = std::max(b.region ? Depth(a, b, true) : 0.0, a.region ? Depth(b, a, true) : 0.0);
  }
  if (r.overlap) {
    r.violated = true;
    r.clearance = -total - depth;
    return r;
  }
  const double d = std::sqrt(CGAL::to_double(d2));
  r.violated = d2 < required * required;
  r.distance = d - ra - rb;
  r.clearance = d - total;
  return r;
}

std::string CupLabel(const std::vector<Footprint>& cups, size_t i) {
  std::string s = "cup " + std::to_string(i);
  if (!cups[i].name.empty()) {
    s += " (" + cups[i].name + ")";
  }
  return s;
}

}  // namespace
}  // namespace detail

// -----------------------------------------------------------------------------------------------

bool PlacementOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& text) {
    if (why) {
      *why = text;
    }
    return false;
  };
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    return fail("tolerance must be a positive length in metres (got " + std::to_string(tolerance) +
                ")");
  }
  if (min_disc_sides < 3 || min_disc_sides > 4096) {
    return fail("min_disc_sides must be in 3..4096 (got " + std::to_string(min_disc_sides) + ")");
  }
  return true;
}

double ConvexPiece::Violation(const Eigen::Vector2d& p) const { return (a * p - b).maxCoeff(); }

bool PlacementRegion::Contains(const Eigen::Vector2d& p, double slack) const {
  for (const auto& piece : pieces) {
    if (piece.Violation(p) <= slack) {
      return true;
    }
  }
  return false;
}

Lip PlaceLip(const Lip& lip, const Eigen::Vector2d& position, double angle) {
  const Eigen::Matrix2d q = detail::Rotation(angle);
  return lip.Transformed(q, position - q * lip.center());
}

double FootprintBoundingRadius(const Footprint& cup) {
  const detail::Core core = detail::FootprintCore(cup.lip, cup.rim);
  double r = 0.0;
  for (const auto& p : core.points) {
    r = std::max(r, (p - cup.lip.center()).norm());
  }
  return r + core.radius;
}

ConvexPiece PairExclusionZone(const Footprint& a, double angle_a, const Footprint& b,
                              double angle_b, double gap, const PlacementOptions& options) {
  using namespace detail;
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("PlacementOptions: " + why);
  }
  if (!(std::isfinite(gap) && gap >= 0.0)) {
    throw std::invalid_argument("gap must be finite and >= 0 m (got " + std::to_string(gap) + ")");
  }
  const Core core_a = FootprintCore(PlaceCup(a, Eigen::Vector2d::Zero(), angle_a).lip, a.rim);
  const Core core_b = FootprintCore(PlaceCup(b, Eigen::Vector2d::Zero(), angle_b).lip, b.rim);
  // C_a - C_b is the hull of the vertex differences (the cores' hulls, for concave polygons).
  std::vector<Point> differences;
  for (const auto& p : core_a.points) {
    for (const auto& q : core_b.points) {
      differences.push_back(ToPoint(p) + (CGAL::ORIGIN - ToPoint(q)));
    }
  }
  std::vector<Point> hull;
  CGAL::convex_hull_2(differences.begin(), differences.end(), std::back_inserter(hull));
  Core zone;
  for (const auto& p : hull) {
    zone.points.push_back(ToEigen(p));
  }
  const double grow = core_a.radius + core_b.radius + gap;
  const Polygon polygon = GrownCore(zone, grow, grow > 0.0 ? DiscSides(grow, options) : 0, 0.0);
  return MakePiece(std::vector<Point>(polygon.vertices_begin(), polygon.vertices_end()));
}

PlacementRegion ComputePlacementRegion(const Face& face, const Footprint& cup, double angle,
                                       double margin, const PlacementOptions& options) {
  using namespace detail;
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("PlacementOptions: " + why);
  }
  if (!(std::isfinite(margin) && margin >= 0.0)) {
    throw std::invalid_argument("margin must be finite and >= 0 m (got " + std::to_string(margin) +
                                ")");
  }
  if (!std::isfinite(angle)) {
    throw std::invalid_argument("angle must be finite");
  }
  if (face.outer.size() < 3) {
    throw std::invalid_argument("face outline needs >= 3 vertices");
  }

  // The footprint with the margin, reference point at the origin, turned by the angle.
  const Footprint at_origin = PlaceCup(cup, Eigen::Vector2d::Zero(), angle);
  const Core core = FootprintCore(at_origin.lip, at_origin.rim);
  const double grow = core.radius + margin;
  PlacementRegion region;
  if (grow > 0.0) {
    region.disc_sides = DiscSides(grow, options);
    region.polygon_excess = grow * (1.0 / std::cos(kPi / region.disc_sides) - 1.0);
  }
  // A round footprint's N-gon keeps its edges normal to the axes whatever the angle: exact
  // insets of axis-parallel edges.
  const double ngon_angle = core.points.size() == 1 ? 0.0 : angle;
  const Polygon minus_s = Reflected(GrownCore(core, grow, region.disc_sides, ngon_angle));

  // ring (-) S: the holes of (frame \ ring) (+) (-S), the frame well clear of everything.
  auto inset = [&](const Ring& ring) {
    Eigen::AlignedBox2d ring_box;
    for (const auto& v : ring) {
      ring_box.extend(v);
    }
    double reach = 0.0;
    for (const auto& v : minus_s.container()) {
      reach = std::max(reach, ToEigen(v).norm());
    }
    const Eigen::Vector2d pad = Eigen::Vector2d::Constant(2.0 * reach + ring_box.diagonal().norm());
    const Eigen::Vector2d lo = ring_box.min() - pad, hi = ring_box.max() + pad;
    const Ring frame = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
    PolygonWithHoles outside(CounterClockwise(frame));
    Polygon outline = CounterClockwise(ring);
    outline.reverse_orientation();  // a hole of the frame
    outside.add_hole(outline);
    const PolygonWithHoles outside_grown = CGAL::minkowski_sum_2(outside, minus_s);
    PolygonSet inside;
    for (auto h = outside_grown.holes_begin(); h != outside_grown.holes_end(); ++h) {
      Polygon p = *h;
      p.reverse_orientation();
      inside.join(p);
    }
    return inside;
  };
  Eigen::AlignedBox2d box;
  for (const auto& v : face.outer) {
    box.extend(v);
  }
  PolygonSet allowed = inset(face.outer);
  const auto face_size = box.sizes();
  auto footprint_size = [&] {
    const auto s = CGAL::bbox_2(minus_s.vertices_begin(), minus_s.vertices_end());
    return text::Millimetres(s.xmax() - s.xmin()) + " x " + text::Millimetres(s.ymax() - s.ymin());
  };
  if (allowed.is_empty()) {
    region.message = "the footprint with the margin (" + footprint_size() +
                     " at this angle) does not fit inside the outline" +
                     (face.source.empty() ? std::string() : " of " + face.source) + " (" +
                     text::Millimetres(face_size.x()) + " x " + text::Millimetres(face_size.y()) +
                     ")";
    return region;
  }
  if (face.envelope.size() >= 3) {
    const PolygonSet within = inset(face.envelope);
    const Eigen::Vector2d env = BoundingBox(face.envelope).sizes();
    if (within.is_empty()) {
      region.message = "the footprint with the margin (" + footprint_size() +
                       " at this angle) does not fit inside the gripper envelope (" +
                       text::Millimetres(env.x()) + " x " + text::Millimetres(env.y()) + ")";
      return region;
    }
    allowed.intersection(within);
    if (allowed.is_empty()) {
      region.message =
          "no position keeps the footprint with the margin both on the face and inside the "
          "gripper envelope: the envelope does not overlap the face's usable part";
      return region;
    }
  }

  // Minus every hole and keep-out grown by -S.
  std::vector<PolygonWithHoles> blocked;
  for (const auto& h : face.holes) {
    blocked.push_back(CGAL::minkowski_sum_2(CounterClockwise(h), minus_s));
  }
  for (const auto& k : face.keep_outs) {
    blocked.push_back(CGAL::minkowski_sum_2(CounterClockwise(k), minus_s));
  }
  if (!blocked.empty()) {
    PolygonSet obstacles;
    obstacles.join(blocked.begin(), blocked.end());
    allowed.difference(obstacles);
  }
  std::vector<PolygonWithHoles> parts;
  allowed.polygons_with_holes(std::back_inserter(parts));
  if (parts.empty()) {
    region.message =
        "the outline leaves room for the footprint with the margin, but the holes "
        "and keep-outs (grown by the footprint and margin) cover all of it";
    return region;
  }
  FT area = 0;
  for (const auto& part : parts) {
    RegionComponent component;
    component.outer = ToRing(part.outer_boundary());
    area += part.outer_boundary().area();
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      component.holes.push_back(ToRing(*h));
      area += h->area();  // negative: holes are clockwise
    }
    region.components.push_back(std::move(component));
    for (const auto& piece : MergedConvexPieces(part, options.merge_pieces)) {
      region.pieces.push_back(MakePiece(piece));
    }
  }
  // Largest first: the optimiser tries the roomiest pieces before the slivers along curves.
  std::stable_sort(region.pieces.begin(), region.pieces.end(),
                   [](const ConvexPiece& a, const ConvexPiece& b) { return a.area > b.area; });
  region.area = CGAL::to_double(area);
  std::ostringstream msg;
  msg << region.components.size() << " component(s), " << region.pieces.size()
      << " convex piece(s), area " << region.area * 1e6 << " mm^2";
  if (region.disc_sides > 0) {
    msg << "; disc as a " << region.disc_sides << "-gon (excess "
        << text::Millimetres(region.polygon_excess) << ")";
  }
  region.message = msg.str();
  return region;
}

LayoutCheck CheckLayout(const Face& face, const std::vector<Footprint>& cups, double margin,
                        double gap) {
  using namespace detail;
  if (!(std::isfinite(margin) && margin >= 0.0 && std::isfinite(gap) && gap >= 0.0)) {
    throw std::invalid_argument("margin and gap must be finite and >= 0 m");
  }
  if (face.outer.size() < 3) {
    throw std::invalid_argument("face outline needs >= 3 vertices");
  }
  Eigen::AlignedBox2d box;
  for (const auto& v : face.outer) {
    box.extend(v);
  }
  const double scale = box.diagonal().norm();

  const Shape outer = MakeShape(face.outer);
  std::vector<Shape> holes, keep_outs;
  for (const auto& h : face.holes) {
    holes.push_back(MakeShape(h));
  }
  for (const auto& k : face.keep_outs) {
    keep_outs.push_back(MakeShape(k));
  }
  std::optional<Shape> envelope;
  if (face.envelope.size() >= 3) {
    envelope = MakeShape(face.envelope);
  }
  std::vector<Shape> cores;
  std::vector<double> radii;
  for (const auto& cup : cups) {
    const Core core = FootprintCore(cup.lip, cup.rim);
    cores.push_back(MakeShape(core.points));
    radii.push_back(core.radius);
  }

  LayoutCheck check;
  check.cup_clearance.assign(cups.size(), std::numeric_limits<double>::infinity());
  check.worst_clearance = std::numeric_limits<double>::infinity();
  const std::string margin_text = " (margin " + text::Millimetres(margin) + ")";
  const std::string gap_text = " (gap " + text::Millimetres(gap) + ")";
  // One relation between cup i (and cup j for a pair, else j == i) and something; the sentence
  // is written only for a violation: "<who> overlaps <what>" or "<who> comes within <d> of <what>".
  auto record = [&](const Relation& r, size_t i, size_t j, const std::string& what) {
    check.cup_clearance[i] = std::min(check.cup_clearance[i], r.clearance);
    check.cup_clearance[j] = std::min(check.cup_clearance[j], r.clearance);
    check.worst_clearance = std::min(check.worst_clearance, r.clearance);
    if (!r.violated) {
      return;
    }
    check.feasible = false;
    std::string sentence;
    if (i == j) {
      sentence = CupLabel(cups, i);
      const bool outline = what == "the outline" || what == "the gripper envelope";
      sentence += r.overlap ? (outline ? " crosses or leaves " : " overlaps ")
                            : " comes within " + text::Millimetres(r.distance) + " of ";
      sentence += what;
      sentence += margin_text;
    } else {
      sentence = "cups " + std::to_string(i);
      sentence += " and " + std::to_string(j);
      sentence += r.overlap ? " overlap" : " are " + text::Millimetres(r.distance) + " apart";
      sentence += gap_text;
    }
    check.violations.push_back(std::move(sentence));
  };
  for (size_t i = 0; i < cups.size(); ++i) {
    record(Relate(cores[i], radii[i], outer, 0.0, margin, true, scale), i, i, "the outline");
    for (size_t k = 0; k < holes.size(); ++k) {
      record(Relate(cores[i], radii[i], holes[k], 0.0, margin, false, scale), i, i,
             "hole " + std::to_string(k));
    }
    for (size_t k = 0; k < keep_outs.size(); ++k) {
      record(Relate(cores[i], radii[i], keep_outs[k], 0.0, margin, false, scale), i, i,
             "keep-out " + std::to_string(k));
    }
    if (envelope) {
      record(Relate(cores[i], radii[i], *envelope, 0.0, margin, true, scale), i, i,
             "the gripper envelope");
    }
  }
  for (size_t i = 0; i < cups.size(); ++i) {
    for (size_t j = i + 1; j < cups.size(); ++j) {
      record(Relate(cores[i], radii[i], cores[j], radii[j], gap, false, scale), i, j, {});
    }
  }
  return check;
}

}  // namespace holdfast
