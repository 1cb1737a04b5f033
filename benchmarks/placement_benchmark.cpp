// Placement region and exact layout check (issue 4 item 2): cost against the face's vertex count.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/cup.h"

namespace {

using holdfast::Cup;
using holdfast::Face;
using holdfast::Lip;
using holdfast::Ring;

constexpr double kPi = std::numbers::pi;

// A wavy plate of radius about 0.3 m with `n` outline vertices (every one a real corner) and
// four round holes of 32 vertices each (clockwise).
Face WavyPlate(int n) {
  Face face;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    const double r = 0.3 * (1 + 0.05 * std::sin(12 * t) + 0.01 * std::sin(97 * t));
    face.outer.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  for (int h = 0; h < 4; ++h) {
    Ring hole;
    const Eigen::Vector2d c = 0.14 * Eigen::Vector2d(std::cos(h * kPi / 2), std::sin(h * kPi / 2));
    for (int k = 32; k > 0; --k) {
      const double t = 2 * kPi * k / 32;
      hole.push_back(c + 0.025 * Eigen::Vector2d(std::cos(t), std::sin(t)));
    }
    face.holes.push_back(hole);
  }
  return face;
}

// 0: round cup of lip radius 20 mm and rim 3 mm; 1: oval 70 x 30 mm with rim 3 mm at 0.4 rad.
Cup BenchmarkCup(int shape) {
  Cup cup = shape == 0 ? Cup(Lip::Circle(0.02, {0, 0}))
                       : Cup(Lip::RoundedRectangle({0.07, 0.03}, 0.015, {0, 0}, 0));
  cup.rim = 0.003;
  return cup;
}

void BM_PlacementRegion(benchmark::State& state) {
  const Face face = WavyPlate(static_cast<int>(state.range(0)));
  const Cup cup = BenchmarkCup(static_cast<int>(state.range(1)));
  holdfast::PlacementRegion region;
  for (auto _ : state) {
    region = holdfast::ComputePlacementRegion(face, cup, 0.4, 0.005);
    benchmark::DoNotOptimize(region);
  }
  if (region.empty()) state.SkipWithError(region.message.c_str());
  state.counters["pieces"] = static_cast<double>(region.pieces.size());
  state.counters["disc_sides"] = region.disc_sides;
}
BENCHMARK(BM_PlacementRegion)
    ->ArgsProduct({{250, 1000, 4000}, {0, 1}})
    ->ArgNames({"vertices", "oval"})
    ->Unit(benchmark::kMillisecond);

// Exact check of `cups` round cups on a ring of radius 0.2 m on the 1000-vertex plate.
void BM_CheckLayout(benchmark::State& state) {
  const Face face = WavyPlate(1000);
  const int n = static_cast<int>(state.range(0));
  std::vector<Cup> cups;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * (i + 0.5) / n;
    cups.push_back(holdfast::PlaceCup(BenchmarkCup(static_cast<int>(state.range(1))),
                                      0.22 * Eigen::Vector2d(std::cos(t), std::sin(t)), t));
  }
  holdfast::LayoutCheck check;
  for (auto _ : state) {
    check = holdfast::CheckLayout(face, cups, 0.002, 0.002);
    benchmark::DoNotOptimize(check);
  }
  state.counters["violations"] = static_cast<double>(check.violations.size());
}
BENCHMARK(BM_CheckLayout)
    ->ArgsProduct({{4, 16}, {0, 1}})
    ->ArgNames({"cups", "oval"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
