// Feasibility on the whole region (issue 12 item 1): the cost of the packer and of the convex
// piece grown about a point, on faces of about 1000 vertices.
//
// The face: a lobed outline r(t) = R (1 + 0.25 cos 7t), R = 0.4 m, with 880 vertices, and eight
// round holes of 15 mm radius with 16 vertices each on a ring of 0.22 m (1008 vertices in all);
// round cups of lip radius 20 mm, rim 3 mm, margin and gap 5 mm. The placement region is
// computed once (CGAL, not timed); each iteration is one PackCentres of N cups with the
// optimiser's settings (16 packings wanted), or one GrowConvexPiece about a fixed point.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "geometry/region_query.h"
#include "holdfast/geometry/face.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/cup.h"
#include "optimize/packing.h"

namespace {

using holdfast::Ring;

holdfast::Face LobedFace() {
  holdfast::Face face;
  constexpr int kOuter = 880;
  for (int k = 0; k < kOuter; ++k) {
    const double t = 2.0 * std::numbers::pi * k / kOuter;
    const double r = 0.4 * (1.0 + 0.25 * std::cos(7.0 * t));
    face.outer.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  for (int h = 0; h < 8; ++h) {
    const double a = 2.0 * std::numbers::pi * h / 8;
    const Eigen::Vector2d c(0.22 * std::cos(a), 0.22 * std::sin(a));
    Ring hole;
    for (int k = 0; k < 16; ++k) {
      const double t = -2.0 * std::numbers::pi * k / 16;
      hole.push_back(c + 0.015 * Eigen::Vector2d(std::cos(t), std::sin(t)));
    }
    face.holes.push_back(hole);
  }
  holdfast::ValidateFace(&face);
  return face;
}

struct Fixture {
  holdfast::PlacementRegion region;
  holdfast::RegionBoundary boundary;
  double distance;
  static Fixture Make() {
    holdfast::Cup cup(holdfast::Lip::Circle(0.02, {0, 0}));
    cup.rim = 0.003;
    holdfast::PlacementRegion region =
        holdfast::ComputePlacementRegion(LobedFace(), cup, 0.0, 0.005);
    holdfast::RegionBoundary boundary(region);
    return {std::move(region), std::move(boundary), 2 * 0.023 + 0.005 + 3e-6};
  }
};

const Fixture& Get() {
  static const Fixture f = Fixture::Make();
  return f;
}

void BM_PackCentres(benchmark::State& state) {
  const Fixture& f = Get();
  holdfast::PackingOptions options;
  options.packings = 16;
  options.clearance = 2e-6;
  int found = 0;
  for (auto _ : state) {
    const auto r = holdfast::PackCentres(f.region, f.boundary, static_cast<int>(state.range(0)),
                                         f.distance, options);
    found = static_cast<int>(r.packings.size());
    benchmark::DoNotOptimize(found);
  }
  state.counters["packings"] = found;
  state.counters["region_edges"] = f.boundary.num_edges();
}
BENCHMARK(BM_PackCentres)->Arg(3)->Arg(6)->Arg(12)->Unit(benchmark::kMillisecond);

void BM_GrowConvexPiece(benchmark::State& state) {
  const Fixture& f = Get();
  const Eigen::Vector2d seed(0.30, 0.0);  // in a lobe, between two holes
  int rows = 0;
  for (auto _ : state) {
    const auto g = holdfast::GrowConvexPiece(f.boundary, seed);
    rows = static_cast<int>(g.piece.b.size());
    benchmark::DoNotOptimize(rows);
  }
  state.counters["rows"] = rows;
}
BENCHMARK(BM_GrowConvexPiece)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
