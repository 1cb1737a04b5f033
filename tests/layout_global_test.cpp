// Independent checks of the layout optimiser (RunLayout) on faces where a search confined to a
// few piece assignments can miss the best layout or miss a layout altogether: an L, a deep U, a
// T, a curved strip (an annular sector), a lobed outline, a plate with a dozen round holes, and
// a dumbbell whose allowed region has two components.
//
// The reference is an exhaustive grid search written here, not using the optimiser:
// - GridOptimum (detach objective, 2 and 3 round cups): candidate centres on a grid over the
//   face's box, kept where one cup is feasible by CheckLayout; every pair of the grid (2 cups)
//   or every triple of a coarser grid (3 cups) whose centres keep the gap (exact for round
//   cups: |c_a - c_b| >= 2 (r + rim) + gap), evaluated by the model directly (Gripper and
//   MinimumVacuum per load case: the worst vl_min); then a joint pattern search on ever finer
//   lattices (every cup moved by {-s, 0, s}^2 at once) from the best few distinct layouts. The
//   winner is confirmed by CheckLayout and by EvaluateCases + FindWorst. It is a feasible
//   layout, so the grid optimum is an UPPER BOUND on the true optimum: the optimiser must do at
//   least as well, within 0.5 % (the grid's winner sits within a lattice step of the true
//   optimum; the optimiser meets its constraints with a micrometre of slack).
// - TightPacking (N = 2, 3, 4 round cups): the largest cup diameter at which a grid packer
//   (farthest-point greedy from many starts, then a bounded backtracking search) still places N
//   cups, by bisection on the diameter, times 0.97. At that diameter the packer's layout is
//   feasible by CheckLayout (a packing at a diameter stays one at a smaller diameter), so a
//   layout exists: RunLayout must find one.
//
// RunLayout runs with its default options except count, objective, margin and gap. Each test
// prints a line "[global] ..." with the optimiser's and the grid's numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/detachment.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/gripper.h"
#include "holdfast/model/load_case.h"
#include "holdfast/optimize/layout_run.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPatm = 101325.0;
constexpr double kG = 9.81;
constexpr double kInf = std::numeric_limits<double>::infinity();

using V2 = Eigen::Vector2d;
using Layout = std::vector<V2>;

// ---- faces --------------------------------------------------------------------------------

Ring Poly(std::initializer_list<std::pair<double, double>> pts) {
  Ring r;
  for (const auto& [x, y] : pts) r.emplace_back(x, y);
  return r;
}

Ring Circle(const V2& c, double r, int n, bool clockwise) {
  Ring ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n * (clockwise ? -1.0 : 1.0);
    ring.push_back(c + r * V2(std::cos(t), std::sin(t)));
  }
  return ring;
}

// The problem of one face: the face, the cup (its lip radius, rim), margin, gap, the part.
struct Problem {
  std::string name;
  Face face;
  double radius = 0.02;  ///< m, lip radius of the detach checks
  double rim = 0.002;    ///< m
  double margin = 0.004;
  double gap = 0.004;
  V2 com_offset{0.0, 0.0};  ///< m, the centre of mass from the face's centroid (in the plane)
};

Problem MakeProblem(const std::string& name) {
  Problem p;
  p.name = name;
  Face& f = p.face;
  if (name == "L") {
    // Arms 0.12 m wide, 0.4 m long.
    f.outer = Poly({{0, 0}, {0.4, 0}, {0.4, 0.12}, {0.12, 0.12}, {0.12, 0.4}, {0, 0.4}});
    p.radius = 0.025;
    p.com_offset = {0.05, -0.02};
  } else if (name == "U") {
    // 0.36 m wide, arms 0.1 m wide and 0.3 m deep above a 0.1 m base.
    f.outer = Poly({{0, 0},
                    {0.36, 0},
                    {0.36, 0.4},
                    {0.26, 0.4},
                    {0.26, 0.1},
                    {0.1, 0.1},
                    {0.1, 0.4},
                    {0, 0.4}});
    p.radius = 0.022;
    p.com_offset = {0.03, 0.04};
  } else if (name == "T") {
    // A 0.4 x 0.1 m bar on a 0.1 x 0.3 m stem.
    f.outer = Poly({{0.15, 0},
                    {0.25, 0},
                    {0.25, 0.3},
                    {0.4, 0.3},
                    {0.4, 0.4},
                    {0, 0.4},
                    {0, 0.3},
                    {0.15, 0.3}});
    p.radius = 0.022;
    p.com_offset = {-0.04, -0.03};
  } else if (name == "arc") {
    // Annular sector: radii 0.2 to 0.3 m over 150 degrees, 60 vertices per arc.
    const int n = 60;
    const double a0 = 0.0, a1 = 150.0 * kPi / 180.0;
    for (int k = 0; k < n; ++k) {
      const double t = a0 + (a1 - a0) * k / (n - 1);
      f.outer.emplace_back(0.3 * std::cos(t), 0.3 * std::sin(t));
    }
    for (int k = n - 1; k >= 0; --k) {
      const double t = a0 + (a1 - a0) * k / (n - 1);
      f.outer.emplace_back(0.2 * std::cos(t), 0.2 * std::sin(t));
    }
    p.radius = 0.022;
    p.com_offset = {0.03, 0.02};
  } else if (name == "lobed") {
    // r(t) = R (1 + 0.3 cos 5t), R = 0.2 m, 200 vertices.
    for (int k = 0; k < 200; ++k) {
      const double t = 2.0 * kPi * k / 200;
      const double r = 0.2 * (1.0 + 0.3 * std::cos(5.0 * t));
      f.outer.emplace_back(r * std::cos(t), r * std::sin(t));
    }
    p.radius = 0.025;
    p.com_offset = {0.04, 0.025};
  } else if (name == "holes") {
    // 0.5 x 0.35 m plate, 12 round holes (24-gons) of radius 15 to 26 mm on a jittered 4 x 3
    // grid.
    f.outer = Poly({{-0.25, -0.175}, {0.25, -0.175}, {0.25, 0.175}, {-0.25, 0.175}});
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) {
        const int k = 3 * i + j;
        const V2 c(-0.18 + 0.12 * i + 0.012 * std::sin(1.7 * k),
                   -0.11 + 0.11 * j + 0.010 * std::cos(2.3 * k));
        f.holes.push_back(Circle(c, 0.015 + 0.001 * ((5 * k) % 12), 24, true));
      }
    p.radius = 0.022;
    p.com_offset = {0.06, -0.03};
  } else if (name == "dumbbell") {
    // Two 0.16 m squares joined by a 0.18 m long, 0.03 m wide neck: narrower than a footprint
    // (2 x 20 mm) plus the margins, so the allowed region has two components.
    f.outer = Poly({{-0.25, -0.08},
                    {-0.09, -0.08},
                    {-0.09, -0.015},
                    {0.09, -0.015},
                    {0.09, -0.08},
                    {0.25, -0.08},
                    {0.25, 0.08},
                    {0.09, 0.08},
                    {0.09, 0.015},
                    {-0.09, 0.015},
                    {-0.09, 0.08},
                    {-0.25, 0.08}});
    p.radius = 0.018;
    p.com_offset = {0.07, 0.02};
  }
  f.source = "layout_global_test " + name;
  return p;
}

const std::vector<std::string> kFaces = {"L", "U", "T", "arc", "lobed", "holes", "dumbbell"};

Cup RoundCup(double radius, double rim) {
  Cup c(Lip::Circle(radius, {0, 0}));
  c.rim = rim;
  c.name = "round";
  return c;
}

// The part: 4 kg, centre of mass 30 mm below the face, offset in the plane from the face's
// centroid. Three cases where placement matters for detachment: hanging still (the offset
// makes a moment), a lateral acceleration (tangential force at G below the face: moments about
// both in-plane axes), and a tilted pose.
struct Loads {
  PartProperties part;
  std::vector<LoadCase> cases;
  HoldCriteria hold;
};

Loads MakeLoads(const Problem& p) {
  Loads l;
  l.part.mass = 4.0;
  const V2 g = Centroid(p.face) + p.com_offset;
  l.part.com = Eigen::Vector3d(g.x(), g.y(), -0.03);
  PoseSpec hang;
  l.cases.push_back(MakePoseCase("hang", l.part, hang, kG));
  PoseSpec lateral;
  lateral.acceleration = Eigen::Vector3d(6.0, -4.0, 2.0);
  l.cases.push_back(MakePoseCase("lateral", l.part, lateral, kG));
  PoseSpec tilt;
  tilt.axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  tilt.angle_deg = 50.0;
  l.cases.push_back(MakePoseCase("tilt", l.part, tilt, kG));
  l.hold.vacuum_level = 0.64;
  return l;
}

// ---- independent geometry: distance to the face's boundary ---------------------------------

// Even-odd rule over every ring of the outline and the holes.
bool Inside(const Face& f, const V2& p) {
  bool in = false;
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
      if ((r[i].y() > p.y()) != (r[j].y() > p.y()) &&
          p.x() < (r[j].x() - r[i].x()) * (p.y() - r[i].y()) / (r[j].y() - r[i].y()) + r[i].x())
        in = !in;
  };
  ring(f.outer);
  for (const auto& h : f.holes) ring(h);
  return in;
}

// Distance (m) from p to the nearest edge of the outline or a hole.
double BoundaryDistance(const Face& f, const V2& p) {
  double best = kInf;
  const auto ring = [&](const Ring& r) {
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
      const V2 e = r[i] - r[j];
      const double t = std::clamp((p - r[j]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (r[j] + t * e)).norm());
    }
  };
  ring(f.outer);
  for (const auto& h : f.holes) ring(h);
  return best;
}

// ---- the model, directly ------------------------------------------------------------------

std::vector<Cup> Place(const Cup& cup, const Layout& centres) {
  std::vector<Cup> cups;
  for (const auto& c : centres) cups.push_back(PlaceCup(cup, c, 0.0));
  return cups;
}

// Worst vl_min over the cases: Gripper and MinimumVacuum (the detachment of EvaluateCase).
double WorstVlMin(const Cup& cup, const Layout& centres, const std::vector<LoadCase>& cases) {
  const Gripper g(Place(cup, centres), kPatm);
  double worst = -kInf;
  for (const auto& c : cases) worst = std::max(worst, MinimumVacuum(g, c.wrench).vl_min);
  return worst;
}

// ---- the grid -----------------------------------------------------------------------------

// Points (i + 1/2) h from the box's min corner, i = 0, 1, ...: the grid's lattice index of a
// point is (i, j) scaled so that every refinement step of the pattern search stays on it.
struct Lattice {
  V2 origin;
  double unit = 0.0;  // the finest step, m
  [[nodiscard]] std::int64_t Key(const V2& p) const {
    const auto i = static_cast<std::int64_t>(std::llround((p.x() - origin.x()) / unit));
    const auto j = static_cast<std::int64_t>(std::llround((p.y() - origin.y()) / unit));
    return (i << 32) ^ (j & 0xffffffff);
  }
};

// Single-cup feasibility by CheckLayout, memoised on the lattice.
class SingleFeasible {
 public:
  SingleFeasible(const Face& face, const Cup& cup, double margin, double gap,
                 const Lattice& lattice)
      : face_(face), cup_(cup), margin_(margin), gap_(gap), lattice_(lattice) {}
  bool operator()(const V2& p) {
    const std::int64_t key = lattice_.Key(p);
    const auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    // 1 nm of clearance to spare: points reached by different steps share a lattice key but
    // may differ in the last bit, and some lie exactly at the margin.
    // Both CheckLayout and the distance to the boundary computed here must agree (CheckLayout
    // misses edges for some centres: see CheckLayoutOfOneRoundCupIsItsDistanceToTheBoundary).
    const LayoutCheck c = CheckLayout(face_, {PlaceCup(cup_, p, 0.0)}, margin_, gap_);
    const double need = cup_.lip.Radius() + cup_.rim + margin_;
    const bool ok = c.feasible && c.worst_clearance > 1e-9 && Inside(face_, p) &&
                    BoundaryDistance(face_, p) > need + 1e-9;
    memo_.emplace(key, ok);
    return ok;
  }

 private:
  const Face& face_;
  const Cup& cup_;
  double margin_, gap_;
  Lattice lattice_;
  std::unordered_map<std::int64_t, bool> memo_;
};

std::vector<V2> GridPoints(const Eigen::AlignedBox2d& box, double h) {
  std::vector<V2> pts;
  const int nx = static_cast<int>(std::floor(box.sizes().x() / h));
  const int ny = static_cast<int>(std::floor(box.sizes().y() / h));
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) pts.push_back(box.min() + V2((i + 0.5) * h, (j + 0.5) * h));
  return pts;
}

// Round cups keep the gap when their centres are 2 (r + rim) + gap apart (1 nm to spare).
bool Apart(const V2& a, const V2& b, double min_distance) {
  return (a - b).norm() >= min_distance + 1e-9;
}

bool KeepsGap(const Layout& l, double min_distance) {
  for (std::size_t a = 0; a < l.size(); ++a)
    for (std::size_t b = a + 1; b < l.size(); ++b)
      if (!Apart(l[a], l[b], min_distance)) return false;
  return true;
}

struct Scored {
  double value = kInf;
  Layout centres;
};

// True when every cup of `a` is within `tol` of some cup of `b` (the same layout up to the order).
bool Near(const Layout& a, const Layout& b, double tol) {
  for (const auto& p : a) {
    bool found = false;
    for (const auto& q : b) found = found || (p - q).norm() <= tol;
    if (!found) return false;
  }
  return true;
}

// Keeps the best `capacity` layouts seen (unsorted, with the worst's value as the threshold).
class Best {
 public:
  explicit Best(std::size_t capacity) : capacity_(capacity) {}
  [[nodiscard]] double threshold() const {
    return items_.size() < capacity_ ? kInf : items_[worst_].value;
  }
  void Offer(double value, const Layout& l) {
    if (!(value < threshold())) return;
    if (items_.size() < capacity_) {
      items_.push_back({value, l});
    } else {
      items_[worst_] = {value, l};
    }
    worst_ = 0;
    for (std::size_t i = 1; i < items_.size(); ++i)
      if (items_[i].value > items_[worst_].value) worst_ = i;
  }
  // The best `k` mutually distinct layouts (no two within `tol` cup by cup), best first.
  [[nodiscard]] std::vector<Scored> Distinct(int k, double tol) const {
    std::vector<Scored> sorted = items_;
    std::sort(sorted.begin(), sorted.end(),
              [](const Scored& a, const Scored& b) { return a.value < b.value; });
    std::vector<Scored> out;
    for (const auto& s : sorted) {
      if (static_cast<int>(out.size()) >= k) break;
      bool dup = false;
      for (const auto& o : out) dup = dup || Near(s.centres, o.centres, tol);
      if (!dup) out.push_back(s);
    }
    return out;
  }

 private:
  std::size_t capacity_;
  std::vector<Scored> items_;
  std::size_t worst_ = 0;
};

// The exhaustive grid search of the file comment for `n` = 2 or 3 cups.
struct GridResult {
  Scored best;
  int candidates = 0;  // grid points where one cup fits
  double spacing = 0;  // m, of the enumerated grid
  long evaluated = 0;  // layouts evaluated by the model
};

GridResult GridSearch(const Problem& p, const Cup& cup, const std::vector<LoadCase>& cases, int n) {
  const Eigen::AlignedBox2d box = BoundingBox(p.face);
  const double size = box.sizes().maxCoeff();
  const double fine = 0.015 * size;  // the pair grid; the finest pattern step is fine / 32
  Lattice lattice{box.min(), fine / 32.0};
  SingleFeasible feasible(p.face, cup, p.margin, p.gap, lattice);
  const double min_d = 2.0 * (cup.lip.Radius() + cup.rim) + p.gap;

  GridResult res;
  // 2 cups: the fine grid; 3 cups: the coarsest grid multiple of `fine` that leaves at most
  // ~110 candidate points (C(110, 3) = 215 820 triples).
  std::vector<V2> cand;
  double h = fine;
  for (int mult = (n == 2 ? 1 : 2);; mult *= 2) {
    h = fine * mult;
    cand.clear();
    for (const V2& q : GridPoints(box, h))
      if (feasible(q)) cand.push_back(q);
    if (n == 2 || cand.size() <= 110 || mult >= 16) break;
  }
  res.candidates = static_cast<int>(cand.size());
  res.spacing = h;
  Best best(3000);
  const int m = static_cast<int>(cand.size());
  Layout l(n);
  if (n == 2) {
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b) {
        if (!Apart(cand[a], cand[b], min_d)) continue;
        l[0] = cand[a];
        l[1] = cand[b];
        ++res.evaluated;
        best.Offer(WorstVlMin(cup, l, cases), l);
      }
  } else {
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b) {
        if (!Apart(cand[a], cand[b], min_d)) continue;
        for (int c = b + 1; c < m; ++c) {
          if (!Apart(cand[a], cand[c], min_d) || !Apart(cand[b], cand[c], min_d)) continue;
          l[0] = cand[a];
          l[1] = cand[b];
          l[2] = cand[c];
          ++res.evaluated;
          best.Offer(WorstVlMin(cup, l, cases), l);
        }
      }
  }
  // Joint pattern search from the best distinct layouts: every cup moved by {-s, 0, s}^2 at
  // once (9^n neighbours), to the best feasible neighbour while it improves; then s halves,
  // down to fine / 32.
  for (Scored s : best.Distinct(6, 2.0 * h)) {
    for (double step = h / 2.0; step >= lattice.unit * (1 - 1e-9); step /= 2.0) {
      for (int iter = 0; iter < 200; ++iter) {
        Scored move = s;
        const int combos = n == 2 ? 81 : 729;
        for (int code = 1; code < combos; ++code) {
          Layout t = s.centres;
          int c = code;
          bool ok = true;
          for (int i = 0; i < n && ok; ++i) {
            const int dx = c % 3 - 1;
            c /= 3;
            const int dy = c % 3 - 1;
            c /= 3;
            if (dx == 0 && dy == 0) continue;
            t[i] += step * V2(dx, dy);
            ok = feasible(t[i]);
          }
          if (!ok || !KeepsGap(t, min_d)) continue;
          ++res.evaluated;
          const double v = WorstVlMin(cup, t, cases);
          if (v < move.value) move = {v, t};
        }
        if (!(move.value < s.value - 1e-12)) break;
        s = move;
      }
    }
    if (s.value < res.best.value) res.best = s;
  }
  return res;
}

// ---- the packer ---------------------------------------------------------------------------

// Distance (m) from each grid point on the material to the face's boundary (outline, holes),
// computed here (BoundaryDistance); the packing found is confirmed by CheckLayout.
struct DistanceField {
  std::vector<V2> points;
  std::vector<double> distance;
};

DistanceField MakeDistanceField(const Face& face, double h) {
  DistanceField f;
  for (const V2& q : GridPoints(BoundingBox(face), h)) {
    if (!Inside(face, q)) continue;
    f.points.push_back(q);
    f.distance.push_back(BoundaryDistance(face, q));
  }
  return f;
}

// N points of `pts` pairwise at least `d` apart, or empty: farthest-point greedy from up to
// 300 starts, then a backtracking search of at most `budget` pair tests.
Layout Pack(const std::vector<V2>& pts, int n, double d, long budget) {
  const int m = static_cast<int>(pts.size());
  if (m < n) return {};
  if (n == 1) return {pts[0]};
  const double d2 = d * d;
  const int stride = std::max(1, m / 300);
  for (int s = 0; s < m; s += stride) {
    std::vector<int> chosen = {s};
    std::vector<double> nearest(m);
    for (int k = 0; k < m; ++k) nearest[k] = (pts[k] - pts[s]).squaredNorm();
    while (static_cast<int>(chosen.size()) < n) {
      const int far =
          static_cast<int>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
      if (nearest[far] < d2) break;
      chosen.push_back(far);
      for (int k = 0; k < m; ++k)
        nearest[k] = std::min(nearest[k], (pts[k] - pts[far]).squaredNorm());
    }
    if (static_cast<int>(chosen.size()) == n) {
      Layout out;
      for (int k : chosen) out.push_back(pts[k]);
      return out;
    }
  }
  // Backtracking over the points in order, each level keeping the candidates compatible with
  // every point chosen so far.
  long nodes = 0;
  Layout out;
  std::function<bool(const std::vector<int>&, Layout&)> dfs = [&](const std::vector<int>& c,
                                                                  Layout& chosen) {
    if (static_cast<int>(chosen.size()) == n) return true;
    if (static_cast<int>(chosen.size() + c.size()) < n) return false;
    for (std::size_t i = 0; i < c.size(); ++i) {
      nodes += static_cast<long>(c.size() - i);
      if (nodes > budget) return false;
      std::vector<int> next;
      for (std::size_t j = i + 1; j < c.size(); ++j)
        if ((pts[c[j]] - pts[c[i]]).squaredNorm() >= d2) next.push_back(c[j]);
      chosen.push_back(pts[c[i]]);
      if (dfs(next, chosen)) return true;
      chosen.pop_back();
    }
    return false;
  };
  std::vector<int> all(m);
  for (int k = 0; k < m; ++k) all[k] = k;
  Layout chosen;
  if (dfs(all, chosen)) return chosen;
  return {};
}

// The packer at footprint radius rf: grid points where the footprint keeps the margin, N of
// them pairwise 2 rf + gap apart. Strict by 1 um so that CheckLayout agrees.
Layout PackAt(const DistanceField& f, int n, double rf, double margin, double gap) {
  constexpr double kStrict = 1e-6;
  std::vector<std::pair<double, V2>> ok;
  for (std::size_t k = 0; k < f.points.size(); ++k)
    if (f.distance[k] >= rf + margin + kStrict) ok.push_back({f.distance[k], f.points[k]});
  // Boundary-hugging points first: the backtracking finds packings of large cups sooner.
  std::sort(ok.begin(), ok.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<V2> pts;
  for (const auto& [dist, q] : ok) pts.push_back(q);
  return Pack(pts, n, 2.0 * rf + gap + kStrict, 20000000);
}

// ---- the tests ----------------------------------------------------------------------------

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LayoutRunOptions RunOptions(const Problem& p, int n) {
  LayoutRunOptions o;  // the defaults, but for these four
  o.count = n;
  o.objective = LayoutObjective::kDetach;
  o.margin = p.margin;
  o.gap = p.gap;
  return o;
}

struct Case {
  std::string face;
  int cups;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.face << ", " << c.cups << " cups"; }

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  return info.param.face + "_" + std::to_string(info.param.cups) + "cups";
}

class GridOptimum : public ::testing::TestWithParam<Case> {};

TEST_P(GridOptimum, OptimiserIsNoWorseThanTheGrid) {
  const auto t0 = std::chrono::steady_clock::now();
  Problem p = MakeProblem(GetParam().face);
  const int n = GetParam().cups;
  const FaceCheck fc = ValidateFace(&p.face);
  ASSERT_TRUE(fc.ok()) << fc.problem;
  const Cup cup = RoundCup(p.radius, p.rim);
  const Loads loads = MakeLoads(p);

  const GridResult grid = GridSearch(p, cup, loads.cases, n);
  ASSERT_TRUE(std::isfinite(grid.best.value)) << "the grid placed no " << n << " cups";
  // The grid's winner is a feasible layout (exact check), and its value is the model's.
  const std::vector<Cup> grid_cups = Place(cup, grid.best.centres);
  const LayoutCheck gc = CheckLayout(p.face, grid_cups, p.margin, p.gap);
  ASSERT_TRUE(gc.feasible) << (gc.violations.empty() ? "" : gc.violations.front()) << " clearance "
                           << gc.worst_clearance << " at " << grid.best.centres[0].transpose()
                           << "; " << grid.best.centres[1].transpose();
  const WorstCase gw = FindWorst(EvaluateCases(Gripper(grid_cups, kPatm), loads.cases, loads.hold));
  ASSERT_NEAR(gw.vl_min, grid.best.value, 1e-12 * std::max(1.0, std::abs(gw.vl_min)));
  const double t_grid = Seconds(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const LayoutRun run =
      RunLayout(p.face, cup, kPatm, loads.cases, loads.hold, loads.part.com, RunOptions(p, n));
  const double t_run = Seconds(t1);
  std::printf(
      "[global] %s %d cups: optimiser %s, grid %.4f (%d points at %.1f mm, %ld layouts, "
      "%.1f s), ratio %s; RunLayout %.1f s\n",
      p.name.c_str(), n, run.ok() ? std::to_string(run.value.objective).c_str() : "no layout",
      grid.best.value, grid.candidates, 1000.0 * grid.spacing, grid.evaluated, t_grid,
      run.ok() ? std::to_string(run.value.objective / grid.best.value).c_str() : "-", t_run);
  ASSERT_TRUE(run.ok()) << "the grid has a layout of " << n
                        << " cups, the optimiser none: " << run.message;
  // Independently of the optimiser's own check: feasible, and its value is the model's.
  const LayoutCheck rc = CheckLayout(p.face, run.cups, p.margin, p.gap);
  EXPECT_TRUE(rc.feasible) << (rc.violations.empty() ? "" : rc.violations.front());
  const WorstCase rw = FindWorst(EvaluateCases(Gripper(run.cups, kPatm), loads.cases, loads.hold));
  EXPECT_NEAR(run.value.objective, rw.vl_min, 1e-9 * std::max(1.0, std::abs(rw.vl_min)));
  // Checked against an exhaustive grid search: the grid's optimum is a feasible layout, an
  // upper bound on the true optimum; 0.5 % for the grid's last step.
  EXPECT_LE(run.value.objective, grid.best.value + 0.005 * std::abs(grid.best.value))
      << "ratio " << run.value.objective / grid.best.value << "; " << run.message;
}

std::vector<Case> GridCases() {
  std::vector<Case> c;
  for (const auto& f : kFaces)
    for (int n : {2, 3}) c.push_back({f, n});
  return c;
}
INSTANTIATE_TEST_SUITE_P(Faces, GridOptimum, ::testing::ValuesIn(GridCases()), CaseName);

class TightPacking : public ::testing::TestWithParam<Case> {};

TEST_P(TightPacking, OptimiserPlacesWhatTheGridPacks) {
  const auto t0 = std::chrono::steady_clock::now();
  Problem p = MakeProblem(GetParam().face);
  const int n = GetParam().cups;
  const FaceCheck fc = ValidateFace(&p.face);
  ASSERT_TRUE(fc.ok()) << fc.problem;
  const Loads loads = MakeLoads(p);
  const double size = BoundingBox(p.face).sizes().maxCoeff();
  const DistanceField field = MakeDistanceField(p.face, 0.01 * size);
  ASSERT_FALSE(field.points.empty());
  // Bisection on the footprint radius rf = r + rim: lo packs, hi does not.
  double lo = p.rim + 1e-4;
  double hi = *std::max_element(field.distance.begin(), field.distance.end()) - p.margin;
  ASSERT_FALSE(PackAt(field, n, lo, p.margin, p.gap).empty());
  while (hi - lo > 1e-5) {
    const double mid = 0.5 * (lo + hi);
    (PackAt(field, n, mid, p.margin, p.gap).empty() ? hi : lo) = mid;
  }
  const double r_max = lo - p.rim;  // lip radius
  const double r = 0.97 * r_max;
  const Cup cup = RoundCup(r, p.rim);
  // A packing at the larger size is one at this size too: the grid's layout exists, exactly.
  const Layout packed = PackAt(field, n, lo, p.margin, p.gap);
  ASSERT_EQ(static_cast<int>(packed.size()), n);
  const LayoutCheck pc = CheckLayout(p.face, Place(cup, packed), p.margin, p.gap);
  ASSERT_TRUE(pc.feasible) << (pc.violations.empty() ? "" : pc.violations.front());
  const double t_grid = Seconds(t0);

  const auto t1 = std::chrono::steady_clock::now();
  const LayoutRun run =
      RunLayout(p.face, cup, kPatm, loads.cases, loads.hold, loads.part.com, RunOptions(p, n));
  std::printf(
      "[global] %s tight %d cups: grid packs lip diameter %.1f mm (%zu points, %.1f s); "
      "at %.1f mm the optimiser %s (%.1f s)%s%s\n",
      p.name.c_str(), n, 2000.0 * r_max, field.points.size(), t_grid, 2000.0 * r,
      run.ok() ? "places them" : "finds NO layout", Seconds(t1), run.ok() ? "" : ": ",
      run.ok() ? "" : run.message.c_str());
  std::string where;
  for (const V2& c : packed)
    where += " (" + std::to_string(1000.0 * c.x()) + ", " + std::to_string(1000.0 * c.y()) + ")";
  EXPECT_TRUE(run.ok()) << "a grid packing of " << n << " cups of lip diameter " << 2000.0 * r
                        << " mm exists, centres (mm)" << where << ", clearance "
                        << 1000.0 * pc.worst_clearance << " mm; " << run.message;
  if (run.ok()) {
    const LayoutCheck rc = CheckLayout(p.face, run.cups, p.margin, p.gap);
    EXPECT_TRUE(rc.feasible) << (rc.violations.empty() ? "" : rc.violations.front());
  }
}

std::vector<Case> TightCases() {
  std::vector<Case> c;
  for (const auto& f : kFaces)
    for (int n : {2, 3, 4}) c.push_back({f, n});
  return c;
}
INSTANTIATE_TEST_SUITE_P(Faces, TightPacking, ::testing::ValuesIn(TightCases()), CaseName);

// CheckLayout of one round cup against the distance from its centre to the face's boundary
// computed here (point to segment, exact up to rounding): feasible exactly when the centre is
// on the material and that distance exceeds r + rim + margin, and then its clearance is the
// difference. On the grid of points (i + 1/2) h over each face's box; some of them share an x
// or y coordinate with a vertex of the face.
class CheckLayoutAgrees : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckLayoutAgrees, CheckLayoutOfOneRoundCupIsItsDistanceToTheBoundary) {
  Problem p = MakeProblem(GetParam());
  ASSERT_TRUE(ValidateFace(&p.face).ok());
  const Cup cup = RoundCup(p.radius, p.rim);
  const double need = p.radius + p.rim + p.margin;
  int wrong = 0, tested = 0;
  std::string first;
  for (const V2& q :
       GridPoints(BoundingBox(p.face), 0.01 * BoundingBox(p.face).sizes().maxCoeff())) {
    if (!Inside(p.face, q)) continue;
    const double clearance = BoundaryDistance(p.face, q) - need;
    if (std::abs(clearance) < 1e-9) continue;  // too close to call
    ++tested;
    const LayoutCheck c = CheckLayout(p.face, {PlaceCup(cup, q, 0.0)}, p.margin, p.gap);
    const bool agree = c.feasible == (clearance > 0) &&
                       (!c.feasible || std::abs(c.worst_clearance - clearance) < 1e-9);
    if (!agree && wrong++ == 0)
      first = "at (" + std::to_string(q.x()) + ", " + std::to_string(q.y()) + ") m: CheckLayout " +
              (c.feasible ? "feasible" : "infeasible") + ", clearance " +
              std::to_string(1000.0 * c.worst_clearance) + " mm; distance to the boundary " +
              "minus r + rim + margin: " + std::to_string(1000.0 * clearance) + " mm";
  }
  std::printf("[global] %s CheckLayout vs distance: %d of %d centres disagree%s%s\n",
              p.name.c_str(), wrong, tested, wrong ? "; first " : "", first.c_str());
  EXPECT_EQ(wrong, 0) << first;
}

INSTANTIATE_TEST_SUITE_P(Faces, CheckLayoutAgrees, ::testing::ValuesIn(kFaces),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace holdfast
