#include "holdfast/optimize/layout_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace holdfast {

bool LayoutRunOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (count < 1) return fail("count must be at least 1");
  if (!(margin >= 0.0 && std::isfinite(margin))) return fail("margin must be >= 0");
  if (!(gap >= 0.0 && std::isfinite(gap))) return fail("gap must be >= 0");
  return optimize.IsValid(why);
}

namespace {

constexpr double kSlack = 1e-6;  // m

Eigen::AlignedBox2d RegionBox(const PlacementRegion& region) {
  Eigen::AlignedBox2d box;
  for (const auto& p : region.pieces)
    for (const auto& v : p.vertices) box.extend(v);
  return box;
}

// Target positions of the hand layouts: the inset bounding box of the allowed region (corners
// for 4 cups, else evenly round its perimeter) and a ring around G's projection.
std::vector<Eigen::Vector2d> BoxTargets(const PlacementRegion& region, int n) {
  const Eigen::AlignedBox2d box = RegionBox(region);
  const Eigen::Vector2d lo = box.min(), hi = box.max();
  std::vector<Eigen::Vector2d> t;
  if (n == 1) return {box.center()};
  const Eigen::Vector2d d = hi - lo;
  const double perimeter = 2.0 * (d.x() + d.y());
  for (int i = 0; i < n; ++i) {
    // Start at a corner and walk the perimeter counter-clockwise: 4 cups land on the corners.
    double s = perimeter * i / n;
    Eigen::Vector2d p;
    if (n == 4) s = std::array<double, 4>{0, d.x(), d.x() + d.y(), 2 * d.x() + d.y()}[i];
    if (s <= d.x()) p = lo + Eigen::Vector2d(s, 0);
    else if (s <= d.x() + d.y()) p = Eigen::Vector2d(hi.x(), lo.y() + s - d.x());
    else if (s <= 2 * d.x() + d.y()) p = Eigen::Vector2d(hi.x() - (s - d.x() - d.y()), hi.y());
    else p = Eigen::Vector2d(lo.x(), hi.y() - (s - 2 * d.x() - d.y()));
    t.push_back(p);
  }
  return t;
}

std::vector<Eigen::Vector2d> RingTargets(const PlacementRegion& region, const Eigen::Vector2d& g,
                                         int n) {
  const double r = 0.35 * RegionBox(region).sizes().minCoeff();
  std::vector<Eigen::Vector2d> t;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + 0.5) / n;
    t.push_back(n == 1 ? g : Eigen::Vector2d(g + r * Eigen::Vector2d(std::cos(a), std::sin(a))));
  }
  return t;
}

// The point of a convex piece nearest to `p` (p itself when inside), then moved 2 kSlack towards
// the piece's centroid so that a point on the region's boundary (exactly at the margin) stays
// feasible in the exact check despite rounding.
Eigen::Vector2d Snap(const ConvexPiece& piece, const Eigen::Vector2d& p) {
  Eigen::Vector2d best = p;
  const int n = static_cast<int>(piece.vertices.size());
  if (piece.Violation(p) > 0.0) {
    best = piece.vertices.front();
    for (int i = 0; i < n; ++i) {  // nearest point on each edge
      const Eigen::Vector2d a = piece.vertices[i], b = piece.vertices[(i + 1) % n];
      const double len2 = (b - a).squaredNorm();
      const double s = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d q = a + s * (b - a);
      if ((q - p).norm() < (best - p).norm()) best = q;
    }
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& v : piece.vertices) c += v;
  c /= n;
  const double d = (c - best).norm();
  return d > 4.0 * kSlack ? Eigen::Vector2d(best + 2.0 * kSlack * (c - best) / d) : c;
}

// Each target to the piece nearest to it; the target snapped into its piece.
struct Assignment {
  std::vector<int> piece;
  std::vector<Eigen::Vector2d> start;
};

Assignment Assign(const PlacementRegion& region, const std::vector<Eigen::Vector2d>& targets) {
  Assignment a;
  for (const auto& t : targets) {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < static_cast<int>(region.pieces.size()); ++k) {
      const double d = (Snap(region.pieces[k], t) - t).norm();
      if (d < best_d - 1e-12) {
        best_d = d;
        best = k;
      }
    }
    a.piece.push_back(best);
    a.start.push_back(Snap(region.pieces[best], t));
  }
  return a;
}

std::vector<Cup> Placed(const Cup& cup, const std::vector<Eigen::Vector2d>& centres) {
  std::vector<Cup> cups;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    cups.push_back(PlaceCup(cup, centres[i], 0.0));
    if (cups.back().name.empty() || centres.size() > 1)
      cups.back().name = (cup.name.empty() ? std::string("cup") : cup.name) + "-" +
                         std::to_string(i + 1);
  }
  return cups;
}

}  // namespace

LayoutRun RunLayout(const Face& face, const Cup& cup, double p_atm,
                    const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                    const Eigen::Vector3d& com, const LayoutRunOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("LayoutRunOptions: " + why);
  LayoutRun run;
  run.objective = options.objective;
  const Cup at_origin = PlaceCup(cup, Eigen::Vector2d::Zero(), 0.0);
  run.region = ComputePlacementRegion(face, at_origin, 0.0, options.margin);
  if (run.region.empty()) {
    run.message = "the cup does not fit on the face with the margin: " + run.region.message;
    return run;
  }
  const int n = options.count;
  struct Plan {
    std::string name;
    std::vector<Eigen::Vector2d> targets;
  };
  const std::vector<Plan> plans = {{"inset corners", BoxTargets(run.region, n)},
                                   {"ring around G", RingTargets(run.region, com.head<2>(), n)}};

  double best = std::numeric_limits<double>::infinity();
  for (const auto& plan : plans) {
    const Assignment asg = Assign(run.region, plan.targets);
    // The hand layout: the targets snapped onto the face, as a designer would place them.
    HandLayout hand;
    hand.name = plan.name;
    hand.cups = Placed(cup, asg.start);
    hand.feasible = CheckLayout(face, hand.cups, options.margin, options.gap).feasible;

    LayoutProblemData data;
    data.cups.assign(n, at_origin);
    data.p_atm = p_atm;
    data.loads = loads;
    data.hold = hold;
    // The solver meets its constraints to its feasibility tolerance: a micrometre of slack on
    // the region and the gap keeps its optimum feasible in the exact check.
    data.gap = options.gap + kSlack;
    data.objective = options.objective;
    for (int i = 0; i < n; ++i)
      data.regions.push_back({run.region.pieces[asg.piece[i]].a,
                              run.region.pieces[asg.piece[i]].b.array() - kSlack});
    const LayoutProblem problem(std::move(data));
    Eigen::VectorXd x0(2 * n);
    for (int i = 0; i < n; ++i) x0.segment<2>(2 * i) = asg.start[i];
    if (hand.feasible) hand.value = problem.EvaluateLayout(x0);
    run.hands.push_back(hand);

    OptimizeOptions opt = options.optimize;
    if (problem.MaxViolation(problem.StartPoint(x0)) <= opt.feasibility_tolerance) opt.initial = x0;
    OptimizeResult res = OptimizeLayout(problem, opt);
    if (!res.ok()) {
      // Every start failed with this solver: retry with the other one before giving up.
      const std::string first = res.message;
      opt.solver = opt.solver == LayoutSolver::kIpopt ? LayoutSolver::kNlopt : LayoutSolver::kIpopt;
      res = OptimizeLayout(problem, opt);
      if (!res.ok()) {
        if (run.message.empty()) run.message = plan.name + ": " + first + "; and " + res.message;
        continue;
      }
    }
    std::vector<Eigen::Vector2d> centres;
    for (int i = 0; i < n; ++i) centres.push_back(res.centres.segment<2>(2 * i));
    std::vector<Cup> cups = Placed(cup, centres);
    LayoutCheck check = CheckLayout(face, cups, options.margin, options.gap);
    if (!check.feasible) {
      if (run.message.empty())
        run.message = plan.name + ": the solver's layout fails the exact check: " +
                      (check.violations.empty() ? std::string() : check.violations.front());
      continue;
    }
    if (res.objective < best) {
      best = res.objective;
      run.status = OptimizeStatus::kSolved;
      run.cups = std::move(cups);
      run.value = res.value;
      run.check = std::move(check);
      run.assignment = plan.name;
      run.message = "optimised from the " + plan.name + " assignment";
    }
  }
  return run;
}

}  // namespace holdfast
