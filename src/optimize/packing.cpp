#include "optimize/packing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace holdfast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Uniform in [0, 1) from the top 53 bits: the same numbers on every standard library.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::mt19937_64 Generator(std::uint64_t seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    stream, 0x9ac3u};
  return std::mt19937_64(seq);
}

Eigen::Vector2d Centroid(const ConvexPiece& piece) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& v : piece.vertices) {
    c += v;
  }
  return c / static_cast<double>(piece.vertices.size());
}

// A point uniform in a convex piece: a triangle of its fan by area, then uniform in it.
Eigen::Vector2d SampleInPiece(const ConvexPiece& piece, std::mt19937_64& rng) {
  const auto& v = piece.vertices;
  const int k = static_cast<int>(v.size());
  double total = 0.0;
  for (int i = 1; i + 1 < k; ++i) {
    total += 0.5 * std::abs((v[i] - v[0]).x() * (v[i + 1] - v[0]).y() -
                            (v[i] - v[0]).y() * (v[i + 1] - v[0]).x());
  }
  double pick = Uniform(rng) * total;
  int t = 1;
  for (; t + 2 < k; ++t) {
    const double a = 0.5 * std::abs((v[t] - v[0]).x() * (v[t + 1] - v[0]).y() -
                                    (v[t] - v[0]).y() * (v[t + 1] - v[0]).x());
    if (pick < a) {
      break;
    }
    pick -= a;
  }
  double r1 = Uniform(rng), r2 = Uniform(rng);
  if (r1 + r2 > 1.0) {
    r1 = 1.0 - r1;
    r2 = 1.0 - r2;
  }
  return v[0] + r1 * (v[t] - v[0]) + r2 * (v[t + 1] - v[0]);
}

struct Candidates {
  std::vector<Eigen::Vector2d> points;
};

// Random points of the region (pieces by area) and each piece's corners drawn towards its
// centroid until `clearance` inside the piece; every point at least `clearance` inside.
Candidates MakeCandidates(const PlacementRegion& region, const PackingOptions& options) {
  Candidates c;
  std::vector<double> cumulative;
  double total = 0.0;
  for (const auto& p : region.pieces) {
    cumulative.push_back(total += p.area);
  }
  std::mt19937_64 rng = Generator(options.seed, 1);
  const double clear = options.clearance;
  for (int s = 0; s < options.samples && total > 0.0; ++s) {
    const double u = Uniform(rng) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t k = std::min<std::size_t>(it - cumulative.begin(), region.pieces.size() - 1);
    const Eigen::Vector2d p = SampleInPiece(region.pieces[k], rng);
    if (region.pieces[k].Violation(p) <= -clear) {
      c.points.push_back(p);
    }
  }
  for (const auto& piece : region.pieces) {
    const Eigen::Vector2d g = Centroid(piece);
    for (const auto& v : piece.vertices) {
      const double d = (g - v).norm();
      if (d <= 0.0) {
        continue;
      }
      for (double s = std::max(2.0 * clear / d, 1e-9); s <= 0.5; s *= 2.0) {
        const Eigen::Vector2d p = v + s * (g - v);
        if (piece.Violation(p) <= -clear) {
          c.points.push_back(p);
          break;
        }
      }
    }
  }
  return c;
}

// Greedy over `order`: each candidate taken when `distance` from every one taken.
std::vector<Eigen::Vector2d> GreedyInOrder(const std::vector<Eigen::Vector2d>& pts,
                                           const std::vector<int>& order, int n, double distance) {
  std::vector<Eigen::Vector2d> chosen;
  const double d2 = distance * distance;
  for (int i : order) {
    bool ok = true;
    for (const auto& q : chosen) {
      ok = ok && (pts[i] - q).squaredNorm() >= d2;
    }
    if (ok) {
      chosen.push_back(pts[i]);
    }
    if (static_cast<int>(chosen.size()) == n) {
      break;
    }
  }
  return chosen;
}

// Farthest-point greedy from candidate `first`: each next centre the candidate farthest from
// those taken, among those `distance` from all of them.
std::vector<Eigen::Vector2d> Spread(const std::vector<Eigen::Vector2d>& pts, int first, int n,
                                    double distance) {
  std::vector<Eigen::Vector2d> chosen = {pts[first]};
  std::vector<double> near(pts.size(), kInf);
  const double d2 = distance * distance;
  while (static_cast<int>(chosen.size()) < n) {
    int best = -1;
    double best_d = -1.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      near[i] = std::min(near[i], (pts[i] - chosen.back()).squaredNorm());
      if (near[i] >= d2 && near[i] > best_d) {
        best_d = near[i];
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      break;
    }
    chosen.push_back(pts[best]);
  }
  return chosen;
}

bool SamePacking(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                 double tol) {
  std::vector<bool> used(b.size(), false);
  for (const auto& p : a) {
    int hit = -1;
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (!used[j] && (b[j] - p).norm() <= tol) {
        hit = static_cast<int>(j);
        break;
      }
    }
    if (hit < 0) {
      return false;
    }
    used[hit] = true;
  }
  return true;
}

struct Relaxation {
  const RegionBoundary* boundary;
  int n;
  double distance, clearance, scale;
};

// Squared overlaps and squared depth below the clearance, over scale^2; exact gradient.
double Penalty(unsigned dim, const double* x, double* grad, void* data) {
  const auto& r = *static_cast<Relaxation*>(data);
  if (grad) {
    std::fill(grad, grad + dim, 0.0);
  }
  double f = 0.0;
  const double s2 = r.scale * r.scale;
  for (int i = 0; i < r.n; ++i) {
    const Eigen::Vector2d ci(x[2 * i], x[2 * i + 1]);
    for (int j = i + 1; j < r.n; ++j) {
      const Eigen::Vector2d d = ci - Eigen::Vector2d(x[2 * j], x[2 * j + 1]);
      const double len = d.norm();
      const double over = r.distance - len;
      if (over <= 0.0) {
        continue;
      }
      f += over * over / s2;
      if (grad && len > 0.0) {
        const Eigen::Vector2d g = -2.0 * over / s2 * d / len;
        grad[2 * i] += g.x();
        grad[2 * i + 1] += g.y();
        grad[2 * j] -= g.x();
        grad[2 * j + 1] -= g.y();
      }
    }
    Eigen::Vector2d q;
    const double sd = r.boundary->SignedDistance(ci, &q);
    const double depth = r.clearance - sd;
    if (depth <= 0.0) {
      continue;
    }
    f += depth * depth / s2;
    const double len = (q - ci).norm();
    if (grad && len > 0.0) {
      // d sd / d c = (c - q) / |c - q| inside, (q - c) / |q - c| outside.
      const Eigen::Vector2d dir = (sd >= 0.0 ? (ci - q) : (q - ci)) / len;
      grad[2 * i] += -2.0 * depth / s2 * dir.x();
      grad[2 * i + 1] += -2.0 * depth / s2 * dir.y();
    }
  }
  return f;
}

bool Feasible(const std::vector<Eigen::Vector2d>& c, const RegionBoundary& boundary,
              double distance, double clearance) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (boundary.SignedDistance(c[i]) < clearance) {
      return false;
    }
    for (std::size_t j = i + 1; j < c.size(); ++j) {
      if ((c[i] - c[j]).norm() < distance) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

bool PackingOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) {
      *why = m;
    }
    return false;
  };
  if (packings < 1) {
    return fail("packings must be at least 1");
  }
  if (samples < 1) {
    return fail("samples must be at least 1");
  }
  if (relaxations < 0) {
    return fail("relaxations must be >= 0");
  }
  if (!(clearance >= 0.0 && std::isfinite(clearance))) {
    return fail("clearance must be >= 0");
  }
  return true;
}

PackingResult PackCentres(const PlacementRegion& region, const RegionBoundary& boundary, int n,
                          double distance, const PackingOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("PackingOptions: " + why);
  }
  if (n < 1) {
    throw std::invalid_argument("PackCentres: n must be at least 1");
  }
  if (!(distance >= 0.0 && std::isfinite(distance))) {
    throw std::invalid_argument("PackCentres: distance must be >= 0");
  }
  PackingResult result;
  if (region.empty()) {
    result.message = "the region is empty";
    return result;
  }
  const Candidates cand = MakeCandidates(region, options);
  const auto& pts = cand.points;
  result.candidates = static_cast<int>(pts.size());
  const double tol = 0.5 * std::max(distance, 1e-9 * boundary.scale());
  // The wanted packings are taken from the passes in this order; more are run than wanted so
  // that duplicates still leave enough.
  std::vector<Packing> found;
  auto offer = [&](std::vector<Eigen::Vector2d> c, const char* method) {
    ++result.greedy_passes;
    result.most_placed = std::max(result.most_placed, static_cast<int>(c.size()));
    if (static_cast<int>(c.size()) < n) {
      return;
    }
    for (const auto& f : found) {
      if (SamePacking(f.centres, c, tol)) {
        return;
      }
    }
    found.push_back({std::move(c), method});
  };
  if (!pts.empty()) {
    constexpr int kDirections = 8;
    std::mt19937_64 rng = Generator(options.seed, 2);
    std::vector<int> order(pts.size());
    for (int k = 0; k < kDirections && static_cast<int>(found.size()) < options.packings; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kDirections;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      int extreme = 0;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (pts[i].dot(dir) > pts[extreme].dot(dir)) {
          extreme = static_cast<int>(i);
        }
      }
      offer(Spread(pts, extreme, n, distance), "spread");
    }
    for (int k = 0; k < kDirections && static_cast<int>(found.size()) < options.packings; ++k) {
      const int first = static_cast<int>(Uniform(rng) * static_cast<double>(pts.size()));
      offer(Spread(pts, std::min<int>(first, static_cast<int>(pts.size()) - 1), n, distance),
            "spread");
    }
    for (int k = 0; k < kDirections && static_cast<int>(found.size()) < options.packings; ++k) {
      const double a = 2.0 * std::numbers::pi * (k + 0.5) / kDirections;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](int i, int j) { return pts[i].dot(dir) < pts[j].dot(dir); });
      offer(GreedyInOrder(pts, order, n, distance), "sweep");
    }
    for (int k = 0; k < 2 * kDirections && static_cast<int>(found.size()) < options.packings; ++k) {
      std::iota(order.begin(), order.end(), 0);
      for (std::size_t i = order.size(); i > 1; --i) {
        std::swap(order[i - 1], order[static_cast<std::size_t>(Uniform(rng) * i)]);
      }
      offer(GreedyInOrder(pts, order, n, distance), "random");
    }
  }
  // Penalty relaxations while the greedy passes found too few.
  const int enough = std::max(1, options.packings / 4);
  if (static_cast<int>(found.size()) < enough && options.relaxations > 0 && n > 1) {
    Relaxation data{&boundary, n, distance * (1.0 + 1e-6) + 1e-9 * boundary.scale(),
                    2.0 * options.clearance + 1e-9 * boundary.scale(), boundary.scale()};
    std::mt19937_64 rng = Generator(options.seed, 3);
    for (int r = 0; r < options.relaxations && static_cast<int>(found.size()) < enough; ++r) {
      ++result.relaxations;
      std::vector<double> x(2 * n);
      for (int i = 0; i < n; ++i) {
        Eigen::Vector2d p = pts.empty() ? boundary.box(0).center()
                                        : pts[static_cast<std::size_t>(Uniform(rng) * pts.size())];
        x[2 * i] = p.x();
        x[2 * i + 1] = p.y();
      }
      try {
        nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(2 * n));
        opt.set_min_objective(Penalty, &data);
        opt.set_maxeval(400);
        opt.set_stopval(1e-30);
        opt.set_ftol_abs(1e-32);
        double f = 0.0;
        opt.optimize(x, f);
      } catch (const std::exception&) {
        // roundoff or a failed line search: x holds the last point; it is checked below
      }
      std::vector<Eigen::Vector2d> c;
      c.reserve(n);
      for (int i = 0; i < n; ++i) {
        c.emplace_back(x[2 * i], x[2 * i + 1]);
      }
      if (Feasible(c, boundary, distance, options.clearance)) {
        for (const auto& f : found) {
          if (SamePacking(f.centres, c, tol)) {
            goto next;
          }
        }
        found.push_back({std::move(c), "relaxation"});
        result.most_placed = n;
      }
    next:;
    }
  }
  if (static_cast<int>(found.size()) > options.packings) {
    found.resize(options.packings);
  }
  result.packings = std::move(found);
  std::ostringstream os;
  os << result.packings.size() << " distinct packing(s) of " << n << " from "
     << result.greedy_passes << " greedy passes over " << result.candidates << " points";
  if (result.relaxations > 0) {
    os << " and " << result.relaxations << " penalty relaxations";
  }
  if (result.packings.empty()) {
    os << "; the most placed was " << result.most_placed;
  }
  result.message = os.str();
  return result;
}

}  // namespace holdfast
