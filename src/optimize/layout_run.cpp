#include "holdfast/optimize/layout_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  for (double a : angles)
    if (!std::isfinite(a)) return fail("angles must be finite");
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

std::vector<Cup> Placed(const Cup& cup, const std::vector<Eigen::Vector2d>& centres,
                        const std::vector<double>& angles) {
  std::vector<Cup> cups;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    cups.push_back(PlaceCup(cup, centres[i], angles[i]));
    if (cups.back().name.empty() || centres.size() > 1)
      cups.back().name = (cup.name.empty() ? std::string("cup") : cup.name) + "-" +
                         std::to_string(i + 1);
  }
  return cups;
}

// A layout under way: each cup's angle (index into the angle list), its convex piece of that
// angle's region, and its centre.
struct Layout {
  std::vector<int> angle;
  std::vector<int> piece;
  std::vector<Eigen::Vector2d> centre;
  OptimizeResult result;
  bool solved = false;
};

class Runner {
 public:
  Runner(const Face& face, const Cup& cup, double p_atm, const std::vector<LoadCase>& loads,
         const HoldCriteria& hold, const LayoutRunOptions& options,
         const std::vector<double>& angles, const std::vector<PlacementRegion>& regions)
      : face_(face), cup_(cup), p_atm_(p_atm), loads_(loads), hold_(hold), options_(options),
        angles_(angles), regions_(regions) {}

  LayoutProblem Problem(const Layout& l) const {
    const int n = static_cast<int>(l.angle.size());
    LayoutProblemData data;
    for (int i = 0; i < n; ++i)
      data.cups.push_back(PlaceCup(cup_, Eigen::Vector2d::Zero(), angles_[l.angle[i]]));
    data.p_atm = p_atm_;
    data.loads = loads_;
    data.hold = hold_;
    // The solver meets its constraints to its feasibility tolerance: a micrometre of slack on
    // the region and the gap keeps its optimum feasible in the exact check.
    data.gap = options_.gap + kSlack;
    data.objective = options_.objective;
    data.threads = options_.optimize.threads > 0 ? options_.optimize.threads : 1;
    for (int i = 0; i < n; ++i) {
      const ConvexPiece& piece = regions_[l.angle[i]].pieces[l.piece[i]];
      data.regions.push_back({piece.a, piece.b.array() - kSlack});
    }
    return LayoutProblem(std::move(data));
  }

  std::vector<double> Angles(const Layout& l) const {
    std::vector<double> a;
    for (int k : l.angle) a.push_back(angles_[k]);
    return a;
  }

  std::vector<Cup> Cups(const Layout& l) const { return Placed(cup_, l.centre, Angles(l)); }

  // Optimises the centres of `l` from its centres (the first start when feasible, or always
  // with `force_initial`), retrying with the other solver when every start fails. On success
  // the centres are the solver's and the layout passed the exact check; else `why` says what
  // went wrong.
  bool Solve(Layout* l, const OptimizeOptions& base, bool force_initial, std::string* why) const {
    const LayoutProblem problem = Problem(*l);
    const int n = static_cast<int>(l->centre.size());
    Eigen::VectorXd x0(2 * n);
    for (int i = 0; i < n; ++i) x0.segment<2>(2 * i) = l->centre[i];
    OptimizeOptions opt = base;
    if (force_initial ||
        problem.MaxViolation(problem.StartPoint(x0)) <= opt.feasibility_tolerance)
      opt.initial = x0;
    OptimizeResult res = OptimizeLayout(problem, opt);
    if (!res.ok()) {
      // Every start failed with this solver: retry with the other one before giving up.
      const std::string first = res.message;
      opt.solver = opt.solver == LayoutSolver::kIpopt ? LayoutSolver::kNlopt : LayoutSolver::kIpopt;
      const bool first_failed = res.solver_failed();
      res = OptimizeLayout(problem, opt);
      if (!res.ok()) {
        *why = first + "; and " + res.message;
        if (first_failed && res.solver_failed()) *why = "the solvers failed: " + *why;
        return false;
      }
    }
    Layout out = *l;
    for (int i = 0; i < n; ++i) out.centre[i] = res.centres.segment<2>(2 * i);
    const LayoutCheck check = CheckLayout(face_, Cups(out), options_.margin, options_.gap);
    if (!check.feasible) {
      *why = "the solver's layout fails the exact check: " +
             (check.violations.empty() ? std::string() : check.violations.front());
      return false;
    }
    out.result = std::move(res);
    out.solved = true;
    *l = std::move(out);
    return true;
  }

 private:
  const Face& face_;
  const Cup& cup_;
  double p_atm_;
  const std::vector<LoadCase>& loads_;
  const HoldCriteria& hold_;
  const LayoutRunOptions& options_;
  const std::vector<double>& angles_;
  const std::vector<PlacementRegion>& regions_;
};

}  // namespace

bool IsRound(const Cup& cup) { return cup.lip.shape() == LipShape::kCircle; }

std::vector<double> CandidateAngles(const Cup& cup, double step) {
  if (IsRound(cup) || !(step > 0.0)) return {0.0};
  double period = 2.0 * std::numbers::pi;
  const Eigen::Vector2d size = cup.lip.BoundingBox().sizes();
  switch (cup.lip.shape()) {
    case LipShape::kSquare:
      period = 0.5 * std::numbers::pi;
      break;
    case LipShape::kRectangle:
    case LipShape::kRoundedRectangle:
      // Centrally symmetric; a square one also repeats every quarter turn.
      period = std::abs(size.x() - size.y()) <= 1e-12 * size.maxCoeff() ? 0.5 * std::numbers::pi
                                                                       : std::numbers::pi;
      break;
    default:
      break;
  }
  const int count = std::max(1, static_cast<int>(std::ceil(period / step - 1e-9)));
  std::vector<double> angles;
  for (int k = 0; k < count; ++k) angles.push_back(period * k / count);
  return angles;
}

LayoutRun RunLayout(const Face& face, const Cup& cup, double p_atm,
                    const std::vector<LoadCase>& loads, const HoldCriteria& hold,
                    const Eigen::Vector3d& com, const LayoutRunOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("LayoutRunOptions: " + why);
  LayoutRun run;
  run.objective = options.objective;
  const Cup at_origin = PlaceCup(cup, Eigen::Vector2d::Zero(), 0.0);
  const std::vector<double> angles =
      IsRound(cup) ? std::vector<double>{0.0}
                   : (options.angles.empty() ? std::vector<double>{0.0} : options.angles);
  std::vector<PlacementRegion> regions;
  int first_fit = -1;
  for (std::size_t k = 0; k < angles.size(); ++k) {
    regions.push_back(ComputePlacementRegion(face, at_origin, angles[k], options.margin));
    if (first_fit < 0 && !regions.back().empty()) first_fit = static_cast<int>(k);
  }
  if (first_fit < 0) {
    run.region = regions.front();
    run.message = "the cup does not fit on the face with the margin" +
                  std::string(angles.size() > 1 ? " at any of the angles tried: " : ": ") +
                  regions.front().message;
    return run;
  }
  const int n = options.count;
  const Runner runner(face, at_origin, p_atm, loads, hold, options, angles, regions);

  // Phase 1: every cup at the same angle, from each hand layout's piece assignment.
  Layout best;
  int attempts = 0, solver_failures = 0;
  double best_value = std::numeric_limits<double>::infinity();
  std::string best_plan;
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const PlacementRegion& region = regions[k];
    if (region.empty()) continue;
    struct Plan {
      std::string name;
      std::vector<Eigen::Vector2d> targets;
    };
    const std::vector<Plan> plans = {{"inset corners", BoxTargets(region, n)},
                                     {"ring around G", RingTargets(region, com.head<2>(), n)}};
    for (const auto& plan : plans) {
      const Assignment asg = Assign(region, plan.targets);
      Layout l;
      l.angle.assign(n, static_cast<int>(k));
      l.piece = asg.piece;
      l.centre = asg.start;
      if (static_cast<int>(k) == first_fit) {
        // The hand layout: the targets snapped onto the face, as a designer would place them.
        HandLayout hand;
        hand.name = plan.name;
        hand.cups = runner.Cups(l);
        hand.feasible = CheckLayout(face, hand.cups, options.margin, options.gap).feasible;
        if (hand.feasible) {
          Eigen::VectorXd x0(2 * n);
          for (int i = 0; i < n; ++i) x0.segment<2>(2 * i) = l.centre[i];
          hand.value = runner.Problem(l).EvaluateLayout(x0);
        }
        run.hands.push_back(hand);
      }
      const std::string name =
          angles.size() > 1 ? plan.name + " at " + FormatDegrees(angles[k]) : plan.name;
      ++attempts;
      if (!runner.Solve(&l, options.optimize, false, &why)) {
        if (why.rfind("the solvers failed", 0) == 0) ++solver_failures;
        if (run.message.empty()) run.message = name + ": " + why;
        continue;
      }
      if (l.result.objective < best_value) {
        best_value = l.result.objective;
        best = std::move(l);
        best_plan = name;
        run.region = region;
      }
    }
  }
  if (!best.solved) {
    run.region = regions[first_fit];
    run.solver_failed = attempts > 0 && solver_failures == attempts;
    return run;
  }
  // Phase 2 (cups that are not round): each cup in turn tries the other angles, the others
  // kept, its centre moved into the nearest piece of that angle's region; a change is kept
  // when the re-optimised layout is better.
  int turned = 0;
  if (angles.size() > 1) {
    OptimizeOptions one = options.optimize;
    one.starts = 1;
    one.global_evaluations = 0;
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < static_cast<int>(angles.size()); ++k) {
        if (k == best.angle[i] || regions[k].empty()) continue;
        Layout trial = best;
        const Assignment asg = Assign(regions[k], {best.centre[i]});
        trial.angle[i] = k;
        trial.piece[i] = asg.piece[0];
        trial.centre[i] = asg.start[0];
        if (runner.Solve(&trial, one, true, &why) &&
            trial.result.objective < best_value - 1e-9 * std::max(1.0, std::abs(best_value))) {
          best_value = trial.result.objective;
          best = std::move(trial);
          ++turned;
        }
      }
    }
  }
  run.status = OptimizeStatus::kSolved;
  run.cups = runner.Cups(best);
  run.angles = runner.Angles(best);
  run.value = best.result.value;
  run.check = CheckLayout(face, run.cups, options.margin, options.gap);
  run.assignment = best_plan;
  const OptimizeOptions& o = options.optimize;
  run.search = o.solver == LayoutSolver::kNlopt ? "SLSQP (NLopt)" : "Ipopt";
  run.search += ", " + std::to_string(o.starts) + (o.starts == 1 ? " start" : " starts") +
                " per assignment, seed " + std::to_string(o.seed);
  if (o.global_evaluations > 0) {
    run.search += "; global phase: " + std::to_string(o.global_evaluations) +
                  " ISRES evaluations, ";
    // The winning assignment's global phase (each assignment runs its own).
    const double g = best.result.global_objective;
    char buf[64];
    std::snprintf(buf, sizeof buf, "its best feasible point %.6g", g);
    run.search += std::isfinite(g) ? std::string(buf) : std::string("no feasible point found");
  }
  run.message = "optimised from the " + best_plan + " assignment";
  if (turned > 0) run.message += ", then " + std::to_string(turned) + " cup turns";
  return run;
}

std::string FormatDegrees(double radians) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g deg", radians * 180.0 / std::numbers::pi);
  return buf;
}

}  // namespace holdfast
