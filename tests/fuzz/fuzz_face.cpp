// libFuzzer target: face validation (ValidateFace) against a brute-force reference.
//
// The bytes decode to a face of up to 4 holes and 2 keep-outs, rings of up to 12 vertices,
// mostly on a coarse grid (so that collinear edges, shared vertices, touching and overlapping
// rings are common) and sometimes non-finite or huge. The reference below restates
// ValidateFace's rules (face.h) with O(n^2) pairwise tests on CGAL's exact predicates:
// repeated consecutive vertices are dropped, then a ring needs finite coordinates within the
// bound, 3 distinct vertices and non-zero area; no two edges of the outer ring and the holes
// meet except consecutive edges at their shared vertex (and those must not fold back); every
// hole lies inside the outer ring and inside no other hole; keep-outs are simple. The verdicts
// must agree; an accepted face must come out oriented (outer and keep-outs counter-clockwise,
// holes clockwise) with the same vertex cycles, and be accepted again without remarks.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "holdfast/geometry/face.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;
using holdfast::Ring;

constexpr double kBound = 1e6;  // FaceCheckOptions::max_abs_coordinate's default

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "fuzz_face: %s\n", what);
  std::abort();
}

double Coordinate(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 15)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return in.ConsumeBool() ? INFINITY : -INFINITY;
    case 2:
      return in.ConsumeBool() ? 1e12 : -2e6;
    case 3:
      return in.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
    default:
      return 0.25 * in.ConsumeIntegralInRange<int>(-8, 8);
  }
}

Ring MakeRing(FuzzedDataProvider& in) {
  Ring r(in.ConsumeIntegralInRange<std::size_t>(0, 12));
  for (auto& p : r) {
    p.x() = Coordinate(in);
    p.y() = Coordinate(in);
  }
  return r;
}

Ring Deduplicated(const Ring& ring) {
  Ring kept;
  for (const auto& p : ring)
    if (kept.empty() || p != kept.back()) kept.push_back(p);
  while (kept.size() > 1 && kept.back() == kept.front()) kept.pop_back();
  return kept;
}

Point P(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
Segment Edge(const Ring& r, std::size_t i) { return {P(r[i]), P(r[(i + 1) % r.size()])}; }

bool RingUsable(const Ring& r) {
  for (const auto& p : r)
    if (!p.allFinite() || std::abs(p.x()) > kBound || std::abs(p.y()) > kBound) return false;
  if (r.size() < 3) return false;
  for (std::size_t i = 2; i < r.size(); ++i)
    if (!CGAL::collinear(P(r[0]), P(r[1]), P(r[i]))) return true;
  return false;  // zero area
}

// Edges i and j of one ring (i != j) meet where they must not.
bool SelfContact(const Ring& r, std::size_t i, std::size_t j) {
  const std::size_t n = r.size();
  const Segment a = Edge(r, i), b = Edge(r, j);
  if ((i + 1) % n == j || (j + 1) % n == i) {
    // Consecutive: they share a vertex; they may overlap only in it (no fold back).
    const auto x = CGAL::intersection(a, b);
    return x && boost::get<Segment>(&*x) != nullptr;
  }
  return CGAL::do_intersect(a, b);
}

bool Simple(const Ring& r) {
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = i + 1; j < r.size(); ++j)
      if (SelfContact(r, i, j)) return false;
  return true;
}

bool RingsMeet(const Ring& a, const Ring& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (CGAL::do_intersect(Edge(a, i), Edge(b, j))) return true;
  return false;
}

CGAL::Bounded_side Side(const Ring& ring, const Eigen::Vector2d& q) {
  std::vector<Point> pts;
  for (const auto& p : ring) pts.push_back(P(p));
  return CGAL::bounded_side_2(pts.begin(), pts.end(), P(q), K());
}

bool ReferenceValid(const holdfast::Face& face) {
  std::vector<Ring> rings{Deduplicated(face.outer)};
  for (const auto& h : face.holes) rings.push_back(Deduplicated(h));
  std::vector<Ring> keep_outs;
  for (const auto& k : face.keep_outs) keep_outs.push_back(Deduplicated(k));
  for (const auto& r : rings)
    if (!RingUsable(r) || !Simple(r)) return false;
  for (const auto& r : keep_outs)
    if (!RingUsable(r) || !Simple(r)) return false;
  for (std::size_t a = 0; a < rings.size(); ++a)
    for (std::size_t b = a + 1; b < rings.size(); ++b)
      if (RingsMeet(rings[a], rings[b])) return false;
  // No boundaries meet: one vertex decides where a ring lies.
  for (std::size_t h = 1; h < rings.size(); ++h) {
    if (Side(rings[0], rings[h].front()) != CGAL::ON_BOUNDED_SIDE) return false;
    for (std::size_t o = 1; o < rings.size(); ++o)
      if (o != h && Side(rings[o], rings[h].front()) == CGAL::ON_BOUNDED_SIDE) return false;
  }
  return true;
}

bool Ccw(const Ring& r) {
  std::vector<Point> pts;
  for (const auto& p : r) pts.push_back(P(p));
  return CGAL::orientation_2(pts.begin(), pts.end(), K()) == CGAL::COUNTERCLOCKWISE;
}

// `b` is `a` (deduplicated), possibly reversed: the same cycle of vertices.
bool SameCycle(const Ring& a, const Ring& b) {
  const Ring d = Deduplicated(a);
  if (d.size() != b.size()) return false;
  const std::size_t n = d.size();
  for (std::size_t s = 0; s < n; ++s)
    for (int dir : {1, -1}) {
      bool same = true;
      for (std::size_t i = 0; i < n && same; ++i)
        same = d[(s + dir * static_cast<long>(i) + 2 * n) % n] == b[i];
      if (same) return true;
    }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  holdfast::Face face;
  face.outer = MakeRing(in);
  face.holes.resize(in.ConsumeIntegralInRange<std::size_t>(0, 4));
  for (auto& h : face.holes) h = MakeRing(in);
  face.keep_outs.resize(in.ConsumeIntegralInRange<std::size_t>(0, 2));
  for (auto& k : face.keep_outs) k = MakeRing(in);

  const bool expected = ReferenceValid(face);
  holdfast::Face checked = face;
  const holdfast::FaceCheck check = holdfast::ValidateFace(&checked);
  if (check.ok() != expected)
    Finding(expected ? "ValidateFace rejects a face the reference accepts"
                     : "ValidateFace accepts a face the reference rejects");
  if (!check.ok()) {
    if (check.field.empty() || check.problem.empty() ||
        check.problem.find('\n') != std::string::npos)
      Finding("a rejection without a field or with a problem not on one line");
    return 0;
  }
  if (!Ccw(checked.outer)) Finding("outer ring not counter-clockwise");
  if (!SameCycle(face.outer, checked.outer)) Finding("outer ring changed");
  for (std::size_t i = 0; i < face.holes.size(); ++i) {
    if (Ccw(checked.holes[i])) Finding("hole not clockwise");
    if (!SameCycle(face.holes[i], checked.holes[i])) Finding("hole changed");
  }
  for (std::size_t i = 0; i < face.keep_outs.size(); ++i) {
    if (!Ccw(checked.keep_outs[i])) Finding("keep-out not counter-clockwise");
    if (!SameCycle(face.keep_outs[i], checked.keep_outs[i])) Finding("keep-out changed");
  }
  holdfast::Face again = checked;
  const holdfast::FaceCheck twice = holdfast::ValidateFace(&again);
  if (!twice.ok() || !twice.warnings.empty() || again.outer != checked.outer ||
      again.holes != checked.holes || again.keep_outs != checked.keep_outs)
    Finding("a validated face is not accepted unchanged again");
  return 0;
}
