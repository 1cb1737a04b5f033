// attack_no_layout: a second packing method against the batch's "no layout" verdicts.
//
//   attack_no_layout OUT [--seconds S] [--cups N] [--all]
//
// For every part of a `holdfast batch` output folder OUT whose record.json says "no_layout",
// reads the part's instance.json with holdfast's own instance reader (the face, the envelope,
// the cup types, the count, margin and gap as the batch ran them) and tries to place the cups
// by a method that shares nothing with the optimiser but the allowed region:
//   candidate centres = a fine grid over the allowed region (ComputePlacementRegion) plus the
//   region's vertices moved 1 um inside; a greedy over several orderings of the candidates
//   (by x, by y, along both diagonals, boundary first, and farthest-point from many starts),
//   then a backtracking search bounded by time, for N centres pairwise at least
//   2 FootprintBoundingRadius + gap apart (exact for round cups, conservative otherwise);
//   every layout found is confirmed by CheckLayout, the exact test, before it counts.
// The count tried is the instance's optimize.count (the low end of a range: the easiest;
// batch --cups overrides it, so pass the same --cups here). Cups that are not round are tried
// with every cup at each of CandidateAngles(cup, optimize.angle_step_deg).
//
// --all also attacks every part that has a layout (a check of the packer itself: it should
// place those too); they do not count in the exit status. --seconds bounds each part's
// packing searches (default 3). Prints one line per part and a summary. Exit status: 1 when some
// part the batch called no_layout was placed here (a false "no layout"), 0 when none was, 2 on a
// usage error, an OUT without records, or a record or instance that cannot be read.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/io/instance.h"
#include "holdfast/optimize/layout_run.h"

namespace fs = std::filesystem;
using holdfast::Cup;
using holdfast::Face;
using V2 = Eigen::Vector2d;
using Clock = std::chrono::steady_clock;

namespace {

Eigen::AlignedBox2d RegionBox(const holdfast::PlacementRegion& region) {
  Eigen::AlignedBox2d box;
  for (const auto& comp : region.components)
    for (const auto& v : comp.outer) box.extend(v);
  return box;
}

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Candidate centres for one angle: the region's vertices inset, then grid points of step
// `h` (m) inside the region.
std::vector<V2> Candidates(const holdfast::PlacementRegion& region, double h) {
  std::vector<V2> pts;
  constexpr double kInset = 1e-6;  // m, off the region's edges (the region is exact to 1e-16)
  for (const auto& comp : region.components) {
    std::vector<const holdfast::Ring*> rings = {&comp.outer};
    for (const auto& h : comp.holes) rings.push_back(&h);
    for (const holdfast::Ring* ring : rings) {
      // Outer counter-clockwise, holes clockwise: the region is left of every edge.
      const std::size_t n = ring->size();
      for (std::size_t i = 0; i < n; ++i) {
        const V2& prev = (*ring)[(i + n - 1) % n];
        const V2& v = (*ring)[i];
        const V2& next = (*ring)[(i + 1) % n];
        const V2 e1 = (v - prev).normalized(), e2 = (next - v).normalized();
        V2 in = V2(-e1.y(), e1.x()) + V2(-e2.y(), e2.x());
        if (in.norm() < 1e-12) in = V2(-e1.y(), e1.x());
        const V2 q = v + kInset * in.normalized();
        if (region.Contains(q)) pts.push_back(q);
      }
    }
  }
  const Eigen::AlignedBox2d box = RegionBox(region);
  if (box.isEmpty()) return pts;
  const int nx = static_cast<int>(box.sizes().x() / h), ny = static_cast<int>(box.sizes().y() / h);
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      const V2 q = box.min() + V2((i + 0.5) * h, (j + 0.5) * h);
      if (region.Contains(q)) pts.push_back(q);
    }
  return pts;
}

// N of `pts` pairwise at least `d` apart, or empty, before `deadline`.
class Packer {
 public:
  Packer(const std::vector<V2>& pts, int n, double d, Clock::time_point deadline)
      : pts_(pts), n_(n), d2_(d * d), deadline_(deadline) {}

  std::vector<int> Run() {
    const int m = static_cast<int>(pts_.size());
    if (m < n_) return {};
    // Greedy in several orders: take each point compatible with those taken.
    std::vector<std::vector<int>> orders;
    std::vector<int> idx(m);
    for (int k = 0; k < m; ++k) idx[k] = k;
    const auto by = [&](auto key) {
      std::vector<int> o = idx;
      std::stable_sort(o.begin(), o.end(),
                       [&](int a, int b) { return key(pts_[a]) < key(pts_[b]); });
      orders.push_back(o);
      std::reverse(o.begin(), o.end());
      orders.push_back(o);
    };
    by([](const V2& p) { return p.x(); });
    by([](const V2& p) { return p.y(); });
    by([](const V2& p) { return p.x() + p.y(); });
    by([](const V2& p) { return p.x() - p.y(); });
    for (const auto& o : orders) {
      std::vector<int> chosen;
      for (int k : o) {
        if (Compatible(k, chosen)) chosen.push_back(k);
        if (static_cast<int>(chosen.size()) == n_) return chosen;
      }
    }
    // Farthest-point greedy from up to 500 starts (the region's vertices come first in pts).
    const int stride = std::max(1, m / 500);
    std::vector<double> nearest(m);
    for (int s = 0; s < m && Clock::now() < deadline_; s += stride) {
      std::vector<int> chosen = {s};
      for (int k = 0; k < m; ++k) nearest[k] = (pts_[k] - pts_[s]).squaredNorm();
      while (static_cast<int>(chosen.size()) < n_) {
        const int far =
            static_cast<int>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
        if (nearest[far] < d2_) break;
        chosen.push_back(far);
        for (int k = 0; k < m; ++k)
          nearest[k] = std::min(nearest[k], (pts_[k] - pts_[far]).squaredNorm());
      }
      if (static_cast<int>(chosen.size()) == n_) return chosen;
    }
    // Backtracking over the candidates until the deadline.
    std::vector<int> chosen;
    if (Dfs(idx, &chosen)) return chosen;
    return {};
  }

 private:
  bool Compatible(int k, const std::vector<int>& chosen) const {
    for (int c : chosen)
      if ((pts_[k] - pts_[c]).squaredNorm() < d2_) return false;
    return true;
  }
  bool Dfs(const std::vector<int>& cand, std::vector<int>* chosen) {
    if (static_cast<int>(chosen->size()) == n_) return true;
    if (static_cast<int>(chosen->size() + cand.size()) < n_) return false;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      if (timed_out_ || ((++nodes_ & 255) == 0 && Clock::now() >= deadline_)) {
        timed_out_ = true;
        return false;
      }
      if (static_cast<int>(chosen->size() + cand.size() - i) < n_) return false;
      std::vector<int> next;
      for (std::size_t j = i + 1; j < cand.size(); ++j)
        if ((pts_[cand[j]] - pts_[cand[i]]).squaredNorm() >= d2_) next.push_back(cand[j]);
      chosen->push_back(cand[i]);
      if (Dfs(next, chosen)) return true;
      chosen->pop_back();
    }
    return false;
  }
  const std::vector<V2>& pts_;
  int n_;
  double d2_;
  Clock::time_point deadline_;
  long nodes_ = 0;
  bool timed_out_ = false;

 public:
  /// The backtracking stopped at the deadline (else it tried every subset: no packing on
  /// these candidates).
  [[nodiscard]] bool timed_out() const { return timed_out_; }
};

// The least diameter of n points pairwise at least 1 apart (Bateman and Erdos; n <= 7), 0 when
// not known here: a region whose candidates spread less than d times it holds no n centres.
double LeastDiameter(int n) {
  static const double k[] = {
      0, 0, 1.0, 1.0, 1.4142135623730951, 1.618033988749895, 1.902113032590307, 2.0};
  return n >= 2 && n <= 7 ? k[n] : 0.0;
}

struct Attempt {
  bool placed = false;
  std::string what;  // "4 x flat-40 at 0 deg" or why not
};

Attempt Attack(const holdfast::Instance& inst, int count, double seconds) {
  Attempt out;
  if (!inst.face || !inst.optimize) {
    out.what = "instance has no face or no optimize block";
    return out;
  }
  Face face = *inst.face;
  face.envelope = inst.optimize->envelope;
  std::vector<Cup> types = inst.optimize->types;
  if (types.empty() && inst.optimize->cup) types.push_back(*inst.optimize->cup);
  const double margin = inst.optimize->margin, gap = inst.optimize->gap;
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(seconds));
  std::ostringstream tried;
  for (std::size_t t = 0; t < types.size(); ++t) {
    const Cup cup = holdfast::PlaceCup(types[t], V2::Zero(), 0.0);
    const std::string name =
        cup.catalog_id.empty() ? (cup.name.empty() ? "cup" : cup.name) : cup.catalog_id;
    const double rf = holdfast::FootprintBoundingRadius(cup);
    const std::vector<double> angles = holdfast::CandidateAngles(cup, inst.optimize->angle_step);
    for (const double angle : angles) {
      if (Clock::now() >= deadline) break;
      const holdfast::PlacementRegion region =
          holdfast::ComputePlacementRegion(face, cup, angle, margin);
      if (region.empty()) {
        tried << name << " at " << holdfast::FormatDegrees(angle) << ": no room for one cup; ";
        continue;
      }
      const Clock::time_point t_c = Clock::now();
      // Fine: about 150 steps across the region's box, no coarser than a quarter footprint.
      // Coarse (about 15 steps), searched first: its backtracking ends on most regions.
      const double size = std::max(RegionBox(region).sizes().maxCoeff(), 1e-9);
      const std::vector<V2> coarse = Candidates(region, size / 15.0);
      const std::vector<V2> fine =
          Candidates(region, std::min(size / 150.0, std::max(rf / 4.0, size / 400.0)));
      const double t_cand = Since(t_c);
      const double d_min = 2.0 * rf + gap + 1e-7;
      const Clock::time_point half = Clock::now() + (deadline - Clock::now()) / 2;
      Packer coarse_packer(coarse, count, d_min, std::min(half, deadline));
      std::vector<int> idx = coarse_packer.Run();
      const std::vector<V2>* used = &coarse;
      Packer packer(fine, count, d_min, deadline);
      if (idx.empty()) {
        idx = packer.Run();
        used = &fine;
      }
      const std::vector<V2>& pts = *used;
      if (idx.empty()) {
        // The most points pairwise apart found, and the region's widest spread (a bound: no
        // two centres can be further apart than the region's diameter).
        // The region's diameter is reached at two vertices of its outlines.
        std::vector<V2> corners;
        for (const auto& comp : region.components)
          corners.insert(corners.end(), comp.outer.begin(), comp.outer.end());
        double spread = 0.0;
        for (std::size_t a = 0; a < corners.size(); ++a)
          for (std::size_t b = a + 1; b < corners.size(); ++b)
            spread = std::max(spread, (corners[a] - corners[b]).norm());
        const double d = 2.0 * rf + gap;
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%s at %s: region of %zu components, %.1f cm^2, %zu pieces; %zu candidates "
                      "(%.2f s), region diameter %.1f mm for centres %.1f mm apart (%s); ",
                      name.c_str(), holdfast::FormatDegrees(angle).c_str(),
                      region.components.size(), 1e4 * region.area, region.pieces.size(), pts.size(),
                      t_cand, 1000.0 * spread, 1000.0 * d,
                      spread < LeastDiameter(count) * d
                          ? "too narrow for any packing"
                          : (packer.timed_out() ? "search stopped at the time limit"
                                                : "every subset of the candidates tried"));
        tried << buf << "coarse grid: " << coarse.size() << " candidates, "
              << (coarse_packer.timed_out() ? "stopped at the time limit" : "every subset tried")
              << "; ";
        continue;
      }
      std::vector<Cup> cups;
      for (int k : idx) cups.push_back(holdfast::PlaceCup(cup, pts[k], angle));
      const holdfast::LayoutCheck check = holdfast::CheckLayout(face, cups, margin, gap);
      if (check.feasible) {
        out.placed = true;
        std::ostringstream s;
        s << count << " x " << name << " at " << holdfast::FormatDegrees(angle)
          << ", centres (mm):";
        for (int k : idx)
          s << " (" << std::lround(1000 * pts[k].x()) << ", " << std::lround(1000 * pts[k].y())
            << ")";
        s << ", clearance " << 1000.0 * check.worst_clearance << " mm";
        out.what = s.str();
        return out;
      }
      tried << name << " at " << holdfast::FormatDegrees(angle) << ": packing failed CheckLayout ("
            << (check.violations.empty() ? "" : check.violations.front()) << "); ";
    }
  }
  out.what = tried.str() + "no packing of " + std::to_string(count) + " found";
  return out;
}

int Usage() {
  std::cerr << "usage: attack_no_layout OUT [--seconds S] [--cups N] [--all]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return Usage();
  fs::path out = argv[1];
  double seconds = 3.0;
  int cups_override = 0;
  bool all = false;  // also the parts with a layout: a check of the packer itself
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::stod(argv[++i]);
    } else if (a == "--all") {
      all = true;
    } else if (a == "--cups" && i + 1 < argc) {
      cups_override = std::stoi(argv[++i]);
    } else {
      return Usage();
    }
  }
  std::error_code ec;
  if (!fs::is_directory(out, ec)) {
    std::cerr << "attack_no_layout: " << out << " is not a folder\n";
    return 2;
  }
  std::vector<fs::path> records;
  for (auto it = fs::recursive_directory_iterator(out, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (it->is_regular_file() && it->path().filename() == "record.json")
      records.push_back(it->path());
  }
  std::sort(records.begin(), records.end());
  if (records.empty()) {
    std::cerr << "attack_no_layout: no record.json under " << out << "\n";
    return 2;
  }
  int no_layout = 0, placed = 0, errors = 0;
  const Clock::time_point t_all = Clock::now();
  for (const fs::path& rec : records) {
    nlohmann::json j;
    try {
      std::ifstream in(rec);
      j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      std::cout << "error   " << rec << ": " << e.what() << "\n";
      ++errors;
      continue;
    }
    const bool is_no_layout = j.value("status", "") == "no_layout";
    if (!is_no_layout && !(all && j.value("cups", 0) > 0)) continue;
    no_layout += is_no_layout;
    const std::string name = j.value("name", rec.parent_path().filename().string());
    const Clock::time_point t0 = Clock::now();
    try {
      const holdfast::Instance inst = holdfast::LoadInstance(rec.parent_path() / "instance.json");
      const int count =
          cups_override > 0 ? cups_override : (inst.optimize ? inst.optimize->count : 0);
      const Attempt a = Attack(inst, count, seconds);
      placed += a.placed && is_no_layout;
      char t[32];
      std::snprintf(t, sizeof t, "%.2f s", Since(t0));
      std::cout << (a.placed ? "PLACED  " : "not placed ")
                << (is_no_layout ? "" : "[has a layout] ") << name << " (" << t << "): " << a.what
                << "\n";
    } catch (const std::exception& e) {
      std::cout << "error   " << name << ": " << e.what() << "\n";
      ++errors;
    }
  }
  std::printf(
      "attack_no_layout: %d no_layout parts of %zu records; %d placed by the grid packer "
      "(false \"no layout\"), %d errors; %.1f s\n",
      no_layout, records.size(), placed, errors, Since(t_all));
  if (placed > 0) return 1;
  return errors > 0 ? 2 : 0;
}
