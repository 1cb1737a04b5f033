#pragma once
// Exact-kernel polygons (internal), shared by the geometry layer's two CGAL translation units:
// placement_region.cpp (Minkowski sums, convex pieces) and face_cgal.cpp (validation, and the
// Boolean cut of holes out of an outline, SubtractHoles).

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <Eigen/Core>

#include "holdfast/geometry/face.h"

namespace holdfast::exact {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = Kernel::FT;
using Point = Kernel::Point_2;
using Segment = Kernel::Segment_2;
using Polygon = CGAL::Polygon_2<Kernel>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
using PolygonSet = CGAL::Polygon_set_2<Kernel>;

inline Point ToPoint(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

inline Eigen::Vector2d ToEigen(const Point& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y())};
}

/// The ring as an exact polygon, counter-clockwise whatever its given orientation (the face is
/// meant to arrive validated, but a clockwise outline would silently invert every sum).
inline Polygon CounterClockwise(const Ring& ring) {
  Polygon p;
  for (const auto& v : ring) {
    p.push_back(ToPoint(v));
  }
  if (p.orientation() == CGAL::CLOCKWISE) {
    p.reverse_orientation();
  }
  return p;
}

/// The polygon's vertices rounded to doubles.
inline Ring ToRing(const Polygon& p) {
  Ring r;
  r.reserve(p.size());
  for (const auto& v : p.container()) {
    r.push_back(ToEigen(v));
  }
  return r;
}

}  // namespace holdfast::exact
