// ValidateFace: the one translation unit of the face that includes CGAL (it compiles slowly).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <tuple>

#include "geometry/exact_polygon.h"
#include "holdfast/geometry/face.h"
#include "holdfast/geometry/lip.h"  // GeometryError
#include "text/number_text.h"

namespace holdfast {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using Segment = K::Segment_2;
// One box per edge; the info is the edge's global number (see Rings::edge_start).
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;

// One ring being validated: where it lives in the face, its name in messages and, for each
// remaining vertex, its index in the ring as given (messages quote those).
struct RingInfo {
  FaceRing kind;
  int index;  // among holes or keep-outs; -1 for outer
  std::string field;
  Ring* ring;
  std::vector<std::size_t> original;
};

// A pair of edges that meet where they must not.
struct Contact {
  std::size_t ring_a, edge_a, ring_b, edge_b;  // ring_a <= ring_b; edge_a < edge_b if same ring
  enum Kind { kCross, kTouch, kFold } kind;
  Point where;
  auto key() const { return std::tie(ring_b, ring_a, edge_a, edge_b); }
};

class Validator {
 public:
  Validator(Face* face, const FaceCheckOptions& options) : face_(face), options_(options) {
    rings_.push_back({FaceRing::kOuter, -1, "outer", &face->outer, {}});
    for (std::size_t i = 0; i < face->holes.size(); ++i) {
      rings_.push_back({FaceRing::kHole,
                        static_cast<int>(i),
                        "holes[" + std::to_string(i) + "]",
                        &face->holes[i],
                        {}});
    }
    for (std::size_t i = 0; i < face->keep_outs.size(); ++i) {
      rings_.push_back({FaceRing::kKeepOut,
                        static_cast<int>(i),
                        "keep_out[" + std::to_string(i) + "]",
                        &face->keep_outs[i],
                        {}});
    }
  }

  FaceCheck Run() {
    for (RingInfo& r : rings_) {
      if (!CheckCoordinates(r) || !Deduplicate(r) || !CheckExtent(r)) {
        return std::move(check_);
      }
    }
    if (!CheckContacts()) {
      return std::move(check_);
    }
    for (RingInfo& r : rings_) {
      Orient(r);
    }
    if (!CheckHoles()) {
      return std::move(check_);
    }
    return std::move(check_);
  }

 private:
  bool Fail(const RingInfo& r, std::string problem) {
    check_.valid = false;
    check_.ring = r.kind;
    check_.index = r.index;
    check_.field = r.field;
    check_.problem = std::move(problem);
    return false;
  }

  std::string At(const Eigen::Vector2d& p) const {
    std::string s(1, '(');  // appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on that
    s += text::Significant(p.x() / options_.message_unit, 6);
    s += ", ";
    s += text::Significant(p.y() / options_.message_unit, 6);
    s += ')';
    return s;
  }
  std::string At(const Point& p) const { return At(Eigen::Vector2d(p.x(), p.y())); }

  bool CheckCoordinates(const RingInfo& r) {
    const double bound = options_.max_abs_coordinate;
    for (std::size_t i = 0; i < r.ring->size(); ++i) {
      const Eigen::Vector2d& p = (*r.ring)[i];
      if (!p.allFinite()) {
        return Fail(r, "vertex " + std::to_string(i) + " is not finite " + At(p));
      }
      if (std::abs(p.x()) > bound || std::abs(p.y()) > bound) {
        return Fail(r, "vertex " + std::to_string(i) + " at " + At(p) + " lies beyond +-" +
                           text::Significant(bound / options_.message_unit, 6) +
                           " (the bound on coordinates, " + text::Significant(bound, 6) + " m)");
      }
    }
    return true;
  }

  // Drops each vertex equal to its predecessor (cyclically: a closing repeat of the first).
  bool Deduplicate(RingInfo& r) {
    Ring& ring = *r.ring;
    const std::size_t n = ring.size();
    Ring kept;
    kept.reserve(n);
    r.original.reserve(n);
    std::vector<std::size_t> removed;
    for (std::size_t i = 0; i < n; ++i) {
      if (!kept.empty() && ring[i] == kept.back()) {
        removed.push_back(i);
        continue;
      }
      kept.push_back(ring[i]);
      r.original.push_back(i);
    }
    while (kept.size() > 1 && kept.back() == kept.front()) {
      removed.push_back(r.original.back());
      kept.pop_back();
      r.original.pop_back();
    }
    if (!removed.empty()) {
      std::sort(removed.begin(), removed.end());
      std::string list;
      for (std::size_t k = 0; k < removed.size() && k < 5; ++k) {
        list += (k ? ", " : "") + std::to_string(removed[k]);
      }
      if (removed.size() > 5) {
        list += ", ...";
      }
      check_.warnings.push_back(r.field + ": " + std::to_string(removed.size()) +
                                (removed.size() == 1 ? " repeated consecutive vertex"
                                                     : " repeated consecutive vertices") +
                                " removed (vertex " + list + ")");
    }
    ring.swap(kept);
    if (ring.size() < 3) {
      return Fail(r, "has " + std::to_string(ring.size()) +
                         " distinct vertices: a polygon needs at least 3");
    }
    return true;
  }

  // Zero area: every vertex on the line of the first two (exact).
  bool CheckExtent(const RingInfo& r) {
    const Ring& ring = *r.ring;
    const Point a(ring[0].x(), ring[0].y()), b(ring[1].x(), ring[1].y());
    for (std::size_t i = 2; i < ring.size(); ++i) {
      if (!CGAL::collinear(a, b, Point(ring[i].x(), ring[i].y()))) {
        return true;
      }
    }
    return Fail(r, "has zero area: all its vertices lie on one line");
  }

  Segment Edge(std::size_t ring, std::size_t edge) const {
    const Ring& v = *rings_[ring].ring;
    const Eigen::Vector2d& p = v[edge];
    const Eigen::Vector2d& q = v[(edge + 1) % v.size()];
    return {Point(p.x(), p.y()), Point(q.x(), q.y())};
  }

  // The edges of every ring meet only where consecutive edges share their vertex; outer and
  // holes do not meet each other at all. Keep-outs are checked against themselves only.
  bool CheckContacts() {
    std::vector<std::size_t> edge_start(rings_.size() + 1, 0);
    for (std::size_t r = 0; r < rings_.size(); ++r) {
      edge_start[r + 1] = edge_start[r] + rings_[r].ring->size();
    }
    std::vector<Box> boxes;
    boxes.reserve(edge_start.back());
    std::vector<std::size_t> ring_of(edge_start.back());
    for (std::size_t r = 0; r < rings_.size(); ++r) {
      for (std::size_t e = 0; e < rings_[r].ring->size(); ++e) {
        boxes.emplace_back(Edge(r, e).bbox(), edge_start[r] + e);
        ring_of[edge_start[r] + e] = r;
      }
    }
    std::optional<Contact> first;
    // Overlapping boxes are pairs to examine: few on a drawn face, but a drawing of many
    // coincident loops (an array of circles at one place) makes every pair overlap. Once a
    // contact is known, kEnoughPairs more pairs end the search (the fault reported is then the
    // least of those examined, still deterministic); with none known, kMostPairs pairs are as
    // many as the check examines.
    constexpr std::size_t kEnoughPairs = 100000, kMostPairs = 20000000;
    struct Stop {};
    std::size_t pairs = 0;
    bool too_many = false;
    auto report = [&](const Box& ba, const Box& bb) {
      if (++pairs > kMostPairs || (first && pairs > kEnoughPairs)) {
        too_many = !first;
        throw Stop{};
      }
      std::size_t ga = ba.info(), gb = bb.info();
      if (ga > gb) {
        std::swap(ga, gb);
      }
      const std::size_t ra = ring_of[ga], rb = ring_of[gb];
      const bool keep_out_a = rings_[ra].kind == FaceRing::kKeepOut;
      const bool keep_out_b = rings_[rb].kind == FaceRing::kKeepOut;
      if (ra != rb && (keep_out_a || keep_out_b)) {
        return;
      }
      const std::size_t ea = ga - edge_start[ra], eb = gb - edge_start[rb];
      const auto c = Meet(ra, ea, rb, eb);
      if (c && (!first || c->key() < first->key())) {
        first = c;
      }
    };
    try {
      CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
    } catch (const Stop&) {
      if (too_many) {
        return Fail(rings_.front(), "has too many overlapping edges to check (more than " +
                                        std::to_string(kMostPairs) +
                                        " pairs of edges whose boxes overlap, with the holes)");
      }
    }
    if (!first) {
      return true;
    }
    const Contact& c = *first;
    const RingInfo& a = rings_[c.ring_a];
    const RingInfo& b = rings_[c.ring_b];
    const std::string where = At(c.where);
    if (c.ring_a == c.ring_b) {
      const std::string ea = std::to_string(a.original[c.edge_a]);
      const std::string eb = std::to_string(a.original[c.edge_b]);
      const char* verb = c.kind == Contact::kCross  ? " cross at "
                         : c.kind == Contact::kFold ? " fold back onto each other at "
                                                    : " touch at ";
      return Fail(a, "is self-intersecting: edges " + ea + " and " + eb + verb + where +
                         " (edge i runs from vertex i to the next)");
    }
    const char* verb = c.kind == Contact::kCross ? " crosses " : " touches ";
    if (a.kind == FaceRing::kOuter) {
      return Fail(b, std::string("hole") + verb + "the outline at " + where);
    }
    return Fail(b, std::string("hole") + verb + a.field + " at " + where);
  }

  // How edges (ra, ea) and (rb, eb) meet, if they may not.
  std::optional<Contact> Meet(std::size_t ra, std::size_t ea, std::size_t rb,
                              std::size_t eb) const {
    const Segment sa = Edge(ra, ea), sb = Edge(rb, eb);
    if (ra == rb) {
      if (ea == eb) {
        return std::nullopt;
      }
      const std::size_t n = rings_[ra].ring->size();
      // Consecutive edges share a vertex and meet only there unless they fold back.
      const auto fold = [&](std::size_t first, std::size_t second) -> std::optional<Contact> {
        const Segment f = Edge(ra, first), g = Edge(ra, second);
        const Point &p = f.source(), &v = f.target(), &q = g.target();
        if (CGAL::collinear(p, v, q) && !CGAL::collinear_are_strictly_ordered_along_line(p, v, q)) {
          return Contact{ra, std::min(ea, eb), rb, std::max(ea, eb), Contact::kFold, v};
        }
        return std::nullopt;
      };
      const bool a_then_b = (ea + 1) % n == eb, b_then_a = (eb + 1) % n == ea;
      if (a_then_b || b_then_a) {
        if (a_then_b) {
          if (auto c = fold(ea, eb)) {
            return c;
          }
        }
        if (b_then_a) {
          if (auto c = fold(eb, ea)) {
            return c;
          }
        }
        return std::nullopt;
      }
    }
    if (!CGAL::do_intersect(sa, sb)) {
      return std::nullopt;
    }
    Contact c{ra, ea, rb, eb, Contact::kTouch, sa.source()};
    const auto o1 = CGAL::orientation(sa.source(), sa.target(), sb.source());
    const auto o2 = CGAL::orientation(sa.source(), sa.target(), sb.target());
    const auto o3 = CGAL::orientation(sb.source(), sb.target(), sa.source());
    const auto o4 = CGAL::orientation(sb.source(), sb.target(), sa.target());
    if (int(o1) * int(o2) < 0 && int(o3) * int(o4) < 0) {
      c.kind = Contact::kCross;
    }
    if (const auto x = CGAL::intersection(sa, sb)) {
      if (const Point* p = boost::get<Point>(&*x)) {
        c.where = *p;
      }
      if (const Segment* s = boost::get<Segment>(&*x)) {
        c.where = s->source();
      }
    }
    return c;
  }

  void Orient(RingInfo& r) {
    Ring& ring = *r.ring;
    std::vector<Point> pts;
    pts.reserve(ring.size());
    for (const auto& p : ring) {
      pts.emplace_back(p.x(), p.y());
    }
    const bool ccw = CGAL::orientation_2(pts.begin(), pts.end(), K()) == CGAL::COUNTERCLOCKWISE;
    const bool want_ccw = r.kind != FaceRing::kHole;
    if (ccw != want_ccw) {
      std::reverse(ring.begin(), ring.end());
      std::reverse(r.original.begin(), r.original.end());
    }
  }

  // For each query point, whether it lies inside `ring`; no query lies on the ring (no
  // boundaries meet: CheckContacts). Crossing parity of a ray to +x, every edge tested against
  // the queries in its half-open y range only (queries sorted by y, exact orientation tests):
  // O((n + q) log q) plus the edge-query pairs in range, about n + q for a sensible face, where
  // one point location per query would cost n q (a million-vertex outline, 10^4 holes).
  static std::vector<bool> InsideAll(const Ring& ring,
                                     const std::vector<Eigen::Vector2d>& queries) {
    std::vector<std::size_t> order(queries.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      order[i] = i;
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return queries[a].y() < queries[b].y(); });
    std::vector<double> ys(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      ys[k] = queries[order[k]].y();
    }
    std::vector<bool> inside(queries.size(), false);
    for (std::size_t e = 0; e < ring.size(); ++e) {
      Eigen::Vector2d lo = ring[e], hi = ring[(e + 1) % ring.size()];
      if (lo.y() == hi.y()) {
        continue;
      }
      if (lo.y() > hi.y()) {
        std::swap(lo, hi);
      }
      const auto first = std::lower_bound(ys.begin(), ys.end(), lo.y());
      const auto last = std::lower_bound(first, ys.end(), hi.y());
      for (auto it = first; it != last; ++it) {
        const std::size_t q = order[it - ys.begin()];
        if (CGAL::orientation(Point(lo.x(), lo.y()), Point(hi.x(), hi.y()),
                              Point(queries[q].x(), queries[q].y())) == CGAL::LEFT_TURN) {
          inside[q] = !inside[q];
        }
      }
    }
    return inside;
  }

  // No boundaries meet (CheckContacts), so one vertex decides on which side a ring lies.
  bool CheckHoles() {
    const std::size_t h = face_->holes.size();
    std::vector<Eigen::Vector2d> fronts(h);
    for (std::size_t i = 0; i < h; ++i) {
      fronts[i] = face_->holes[i].front();
    }
    const std::vector<bool> in_outer = InsideAll(face_->outer, fronts);
    for (std::size_t i = 0; i < h; ++i) {
      if (!in_outer[i]) {
        return Fail(rings_[1 + i], "hole lies outside the outline");
      }
    }
    std::vector<Eigen::AlignedBox2d> box(h);
    for (std::size_t i = 0; i < h; ++i) {
      box[i] = BoundingBox(face_->holes[i]);
    }
    std::vector<std::size_t> order(h);
    for (std::size_t i = 0; i < h; ++i) {
      order[i] = i;
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return box[a].min().x() < box[b].min().x(); });
    // Sweep in x over the boxes: only a hole whose box holds another's is a candidate to hold
    // it; the candidates of each hole are then located in it together.
    std::vector<std::vector<std::size_t>> candidates(h);  // candidates[outer] = inner holes
    for (std::size_t k = 0; k < h; ++k) {
      for (std::size_t l = k + 1; l < h && box[order[l]].min().x() <= box[order[k]].max().x();
           ++l) {
        const std::size_t a = order[k], b = order[l];
        if (!box[a].intersects(box[b])) {
          continue;
        }
        if (box[b].contains(box[a])) {
          candidates[b].push_back(a);
        }
        if (box[a].contains(box[b])) {
          candidates[a].push_back(b);
        }
      }
    }
    std::optional<std::pair<std::size_t, std::size_t>> worst;  // (inner, outer), by key
    const auto key = [](const std::pair<std::size_t, std::size_t>& p) {
      return std::pair{std::max(p.first, p.second), std::min(p.first, p.second)};
    };
    for (std::size_t b = 0; b < h; ++b) {
      if (candidates[b].empty()) {
        continue;
      }
      std::vector<Eigen::Vector2d> points;
      for (const std::size_t a : candidates[b]) {
        points.push_back(fronts[a]);
      }
      const std::vector<bool> inside = InsideAll(face_->holes[b], points);
      for (std::size_t j = 0; j < inside.size(); ++j) {
        const std::pair<std::size_t, std::size_t> found{candidates[b][j], b};
        if (inside[j] && (!worst || key(found) < key(*worst))) {
          worst = found;
        }
      }
    }
    if (!worst) {
      return true;
    }
    const auto [inner, outer] = *worst;
    if (inner > outer) {
      return Fail(rings_[1 + inner], "hole lies inside " + rings_[1 + outer].field);
    }
    return Fail(rings_[1 + outer], "hole contains " + rings_[1 + inner].field);
  }

  Face* face_;
  FaceCheckOptions options_;
  std::vector<RingInfo> rings_;
  FaceCheck check_;
};

}  // namespace

FaceCheck ValidateFace(Face* face, const FaceCheckOptions& options) {
  return Validator(face, options).Run();
}

// The exact Boolean difference (CGAL's Polygon_set_2), then rounded to doubles.
MaterialPieces SubtractHoles(const Ring& outer, const std::vector<Ring>& holes) {
  using exact::CounterClockwise;
  const exact::Polygon outline = CounterClockwise(outer);
  if (!outline.is_simple()) {
    throw GeometryError("SubtractHoles: the outline is not simple");
  }
  exact::PolygonSet set(outline);
  for (const Ring& h : holes) {
    const exact::Polygon p = CounterClockwise(h);
    if (!p.is_simple()) {
      throw GeometryError("SubtractHoles: a hole is not simple");
    }
    set.difference(p);
  }
  std::vector<exact::PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  MaterialPieces out;
  out.pieces = parts.size();
  double best = -1.0;
  for (const auto& part : parts) {
    double area = CGAL::to_double(part.outer_boundary().area());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      area -= std::abs(CGAL::to_double(h->area()));
    }
    out.total_area += area;
    if (area <= best) {
      continue;
    }
    best = area;
    out.largest = Face{};
    out.largest.outer = exact::ToRing(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      out.largest.holes.push_back(exact::ToRing(*h));
    }
  }
  // The exact result rounded to doubles: where a cut passes within rounding error of a drawn
  // vertex it leaves an edge of about 1e-15 of the part's size, and rounding may turn it across
  // its neighbours. Vertices closer than 1e-9 of the part's size to the last one kept go.
  const double snap = 1e-9 * BoundingBox(outer).diagonal().norm();
  auto drop_close = [snap](Ring& ring) {
    Ring kept;
    kept.reserve(ring.size());
    for (const Eigen::Vector2d& v : ring) {
      if (kept.empty() || (v - kept.back()).norm() > snap) {
        kept.push_back(v);
      }
    }
    while (kept.size() > 1 && (kept.front() - kept.back()).norm() <= snap) {
      kept.pop_back();
    }
    ring = std::move(kept);
  };
  drop_close(out.largest.outer);
  for (Ring& h : out.largest.holes) {
    drop_close(h);
  }
  std::erase_if(out.largest.holes, [](const Ring& h) { return h.size() < 3; });
  out.area = std::max(best, 0.0);
  return out;
}

}  // namespace holdfast
