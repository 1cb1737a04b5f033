// Single-cup evaluation cost (issue 2): normal solve, vl_min and the K solve for one load case.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "holdfast/model/evaluate.h"

namespace {

using holdfast::Cup;
using holdfast::Gripper;
using holdfast::Lip;

// The paper's example at beta = 90 deg: tangential force, torsion and tilting moments at once.
holdfast::LoadCase PaperCase() {
  holdfast::PartProperties part;
  part.mass = 333.0 / 9.81;
  part.com = Eigen::Vector3d(0.162, 0.0, -0.424);
  holdfast::PoseSpec pose;
  pose.angle_deg = 90.0;
  return holdfast::MakePoseCase("tilt@90", part, pose, 9.81);
}

void RunFullEvaluation(benchmark::State& state, const Gripper& gripper) {
  const holdfast::LoadCase load = PaperCase();
  holdfast::HoldCriteria hold;
  hold.vacuum_level = 0.64;
  holdfast::FrictionSolution fr;
  for (auto _ : state) {
    const auto field = gripper.Solve(load.wrench, hold.vacuum_level);
    const auto pmin = holdfast::MinimumPressure(gripper, field);
    const auto det = holdfast::MinimumVacuum(gripper, load.wrench);
    fr = holdfast::SolveFriction(gripper, field, load.wrench);
    benchmark::DoNotOptimize(pmin);
    benchmark::DoNotOptimize(det);
    benchmark::DoNotOptimize(fr);
  }
  // A case that detaches or fails to converge would time the wrong path.
  if (fr.status != holdfast::FrictionStatus::kSolved) state.SkipWithError(fr.message.c_str());
  state.counters["newton_iterations"] = fr.iterations;
}

void RunFullEvaluation(benchmark::State& state, const Lip& lip) {
  RunFullEvaluation(state, Gripper({Cup{lip, 1.0, ""}}, 97500.0));
}

void BM_SquareCup(benchmark::State& state) {
  RunFullEvaluation(state, Lip::Square(0.2, {0, 0}, 0));
}
BENCHMARK(BM_SquareCup)->Unit(benchmark::kMicrosecond);

void BM_CircleCup(benchmark::State& state) {
  // Diameter 0.25 m: large enough for the paper's load to keep p >= 0 at vl = 0.64.
  RunFullEvaluation(state, Lip::Circle(0.125, {0, 0}));
}
BENCHMARK(BM_CircleCup)->Unit(benchmark::kMicrosecond);

// Eight circular cups of d = 0.08 m on a ring of radius 0.15 m (lip area 0.040 m^2, as the
// square's): the K solve integrates over the union of the eight lips.
void BM_EightCircleCups(benchmark::State& state) {
  std::vector<Cup> cups;
  for (int i = 0; i < 8; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 8;
    cups.emplace_back(Lip::Circle(0.04, {0.15 * std::cos(t), 0.15 * std::sin(t)}), 1.0, "");
  }
  RunFullEvaluation(state, Gripper(cups, 97500.0));
}
BENCHMARK(BM_EightCircleCups)->Unit(benchmark::kMicrosecond);

void BM_SlotCup(benchmark::State& state) {
  RunFullEvaluation(state, Lip::RoundedRectangle({0.3, 0.2}, 0.1, {0, 0}, 0.0));
}
BENCHMARK(BM_SlotCup)->Unit(benchmark::kMicrosecond);

// Regular polygon of N segments inscribed in the 0.2 m square's circumcircle: cost against N.
void BM_PolygonCup(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Eigen::Vector2d> v;
  const double r = 0.1 * std::sqrt(2.0);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * (i + 0.5) / n;
    v.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  RunFullEvaluation(state, Lip::Polygon(v, {0, 0}, 0));
  state.SetComplexityN(n);
}
BENCHMARK(BM_PolygonCup)
    ->RangeMultiplier(2)
    ->Range(4, 256)
    ->Complexity()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
