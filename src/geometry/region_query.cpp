#include "geometry/region_query.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace holdfast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The point of segment [a, b] nearest to p.
Eigen::Vector2d NearestOnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return a + s * d;
}

// Crossings of the horizontal ray from p to +x with the ring (even-odd rule).
bool InsideRing(const Ring& ring, const Eigen::Vector2d& p) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

std::vector<Eigen::Vector2d> ClipConvexPolygon(const std::vector<Eigen::Vector2d>& poly,
                                               const Eigen::Vector2d& n, double c) {
  std::vector<Eigen::Vector2d> out;
  const std::size_t k = poly.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % k];
    const double fp = n.dot(p) - c, fq = n.dot(q) - c;
    if (fp <= 0.0) {
      out.push_back(p);
    }
    if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) {
      out.push_back(p + (fp / (fp - fq)) * (q - p));
    }
  }
  return out;
}

namespace {

// Whether segment [a, b] enters the polygon shrunk by `tol` (Cyrus-Beck against each edge).
bool SegmentEnters(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b, double tol) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  const std::size_t k = poly.size();
  for (std::size_t i = 0; i < k && t0 <= t1; ++i) {
    const Eigen::Vector2d e = poly[(i + 1) % k] - poly[i];
    const double len = e.norm();
    if (len == 0.0) {
      continue;
    }
    const Eigen::Vector2d n(e.y() / len, -e.x() / len);  // outward
    const double c = n.dot(poly[i]) - tol;
    const double fa = n.dot(a) - c, fd = n.dot(d);
    if (fd == 0.0) {
      if (fa > 0.0) {
        return false;
      }
    } else {
      const double t = -fa / fd;
      if (fd > 0.0) {
        t1 = std::min(t1, t);
      } else {
        t0 = std::max(t0, t);
      }
    }
  }
  return t0 < t1;
}

}  // namespace

RegionBoundary::RegionBoundary(const PlacementRegion& region) {
  first_.push_back(0);
  Eigen::AlignedBox2d all;
  for (const auto& comp : region.components) {
    Eigen::AlignedBox2d box;
    auto add = [&](const Ring& ring) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        from_.push_back(ring[i]);
        to_.push_back(ring[(i + 1) % ring.size()]);
        box.extend(ring[i]);
      }
    };
    add(comp.outer);
    for (const auto& h : comp.holes) {
      add(h);
    }
    first_.push_back(static_cast<int>(from_.size()));
    boxes_.push_back(box);
    all.extend(box);
  }
  scale_ = all.isEmpty() ? 0.0 : all.diagonal().norm();
  components_ = region.components;
}

int RegionBoundary::ComponentOf(const Eigen::Vector2d& p) const {
  for (int c = 0; c < num_components(); ++c) {
    if (!boxes_[c].contains(p)) {
      continue;
    }
    const RegionComponent& comp = components_[c];
    if (!InsideRing(comp.outer, p)) {
      continue;
    }
    bool in_hole = false;
    for (const auto& h : comp.holes) {
      in_hole = in_hole || InsideRing(h, p);
    }
    if (!in_hole) {
      return c;
    }
  }
  return -1;
}

double RegionBoundary::SignedDistance(const Eigen::Vector2d& p, Eigen::Vector2d* nearest) const {
  double best = kInf;
  Eigen::Vector2d q = p;
  for (int e = 0; e < num_edges(); ++e) {
    const Eigen::Vector2d r = NearestOnSegment(p, from_[e], to_[e]);
    const double d = (r - p).squaredNorm();
    if (d < best) {
      best = d;
      q = r;
    }
  }
  if (nearest) {
    *nearest = q;
  }
  if (!std::isfinite(best)) {
    return -kInf;
  }
  const double d = std::sqrt(best);
  return ComponentOf(p) >= 0 ? d : -d;
}

GrownPiece GrowConvexPiece(const RegionBoundary& boundary, const Eigen::Vector2d& seed) {
  GrownPiece out;
  const int c = boundary.ComponentOf(seed);
  if (c < 0) {
    return out;
  }
  const double tol = 1e-12 * boundary.scale();
  // The component's box, a little enlarged, clipped edge by edge (nearest first).
  const Eigen::AlignedBox2d& box = boundary.box(c);
  const Eigen::Vector2d lo = box.min().array() - 1e-6 * boundary.scale();
  const Eigen::Vector2d hi = box.max().array() + 1e-6 * boundary.scale();
  std::vector<Eigen::Vector2d> poly = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  std::vector<std::pair<Eigen::Vector2d, double>> lines;  // n . x <= c
  std::vector<Eigen::Vector2d> touch;
  using Item = std::pair<double, int>;
  std::vector<Item> heap;
  for (int e = boundary.first(c); e < boundary.first(c + 1); ++e) {
    heap.emplace_back((NearestOnSegment(seed, boundary.from(e), boundary.to(e)) - seed).norm(), e);
  }
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  auto radius = [&] {
    double r = 0.0;
    for (const auto& v : poly) {
      r = std::max(r, (v - seed).norm());
    }
    return r;
  };
  double reach = radius();
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const auto [d, e] = heap.back();
    heap.pop_back();
    if (d > reach) {
      break;  // every edge left is farther than any point of the piece
    }
    const Eigen::Vector2d& a = boundary.from(e);
    const Eigen::Vector2d& b = boundary.to(e);
    if (!SegmentEnters(poly, a, b, tol)) {
      continue;
    }
    const Eigen::Vector2d q = NearestOnSegment(seed, a, b);
    Eigen::Vector2d n = q - seed;
    if (n.norm() <= tol) {
      return out;  // the seed lies on the boundary
    }
    n.normalize();
    poly = ClipConvexPolygon(poly, n, n.dot(q));
    if (poly.size() < 3) {
      return out;
    }
    lines.emplace_back(n, n.dot(q));
    touch.push_back(q);
    reach = radius();
  }
  // Drop repeated and collinear vertices, then one row per edge with the line that made it.
  std::vector<Eigen::Vector2d> clean;
  for (const auto& v : poly) {
    if (clean.empty() || (v - clean.back()).norm() > tol) {
      clean.push_back(v);
    }
  }
  while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= tol) {
    clean.pop_back();
  }
  bool changed = true;
  while (changed && clean.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < clean.size(); ++i) {
      const auto& p = clean[(i + clean.size() - 1) % clean.size()];
      const auto& q = clean[(i + 1) % clean.size()];
      if (std::abs(Cross(clean[i] - p, q - clean[i])) <= tol * (q - p).norm()) {
        clean.erase(clean.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  if (clean.size() < 3) {
    return out;
  }
  const int k = static_cast<int>(clean.size());
  ConvexPiece& piece = out.piece;
  piece.a.resize(k, 2);
  piece.b.resize(k);
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d d = clean[(i + 1) % k] - clean[i];
    const Eigen::Vector2d n = Eigen::Vector2d(d.y(), -d.x()).normalized();
    piece.a.row(i) = n.transpose();
    piece.b(i) = n.dot(clean[i]);
    piece.area += 0.5 * Cross(clean[i], clean[(i + 1) % k]);
    // The touching point of the line this edge lies on; the box's own sides touch nothing
    // (they are never active: the component lies inside them).
    Eigen::Vector2d t(kInf, kInf);
    for (std::size_t l = 0; l < lines.size(); ++l) {
      if (std::abs(lines[l].first.dot(clean[i]) - lines[l].second) <= 1e3 * tol &&
          lines[l].first.dot(n) > 1.0 - 1e-9) {
        t = touch[l];
        break;
      }
    }
    out.touch.push_back(t);
  }
  piece.vertices = std::move(clean);
  out.component = c;
  return out;
}

}  // namespace holdfast
