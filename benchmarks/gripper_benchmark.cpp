// Gripper evaluation cost (issue 3): EvaluateCases on N circular cups x M load cases.
//
// The gripper: N cups of diameter 50 mm on a square grid of pitch 70 mm centred at O. The part
// is the paper's example scaled to it: weight 0.1 of the vacuum force at vl = 1 (the paper's
// 333 N is 0.085 of its square's), centre of mass at (0.3 S, 0.1 S, -0.8 S) with S the grid's
// half-span plus a cup radius (gentler than the paper's (1.62, 0, -4.24) times its half-side,
// so that every case is held at vl = 0.64 by round cups). The load cases
// tilt it by M evenly spaced angles in (0, 90] deg about an axis a little off X, so that every
// case has a tangential force, torsion and tilting moments; every case keeps the lips pressed
// at the operating level 0.64 (checked before timing).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "holdfast/model/evaluate.h"

namespace {

using holdfast::Cup;
using holdfast::Gripper;
using holdfast::Lip;

constexpr double kPatm = 101325.0;
constexpr double kRadius = 0.025;  // m
constexpr double kPitch = 0.07;    // m
constexpr double kVl = 0.64;

Gripper MakeGripper(int n) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  std::vector<Cup> cups;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d c(kPitch * (i % cols - 0.5 * (cols - 1)),
                            kPitch * (i / cols - 0.5 * (rows - 1)));
    cups.push_back(Cup{Lip::Circle(kRadius, c), 1.0, "cup" + std::to_string(i)});
  }
  return Gripper(std::move(cups), kPatm);
}

std::vector<holdfast::LoadCase> MakeLoads(const Gripper& g, int m) {
  const int n = static_cast<int>(g.cups().size());
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double s = 0.5 * kPitch * (cols - 1) + kRadius;
  holdfast::PartProperties part;
  part.mass = 0.1 * g.TotalVacuumForce(1.0) / 9.81;
  part.com = Eigen::Vector3d(0.3 * s, 0.1 * s, -0.8 * s);
  std::vector<holdfast::LoadCase> loads;
  for (int j = 1; j <= m; ++j) {
    holdfast::PoseSpec pose;
    pose.axis = Eigen::Vector3d(1.0, 0.2, 0.0).normalized();
    pose.angle_deg = 90.0 * j / m;
    loads.push_back(holdfast::MakePoseCase("tilt", part, pose, 9.81));
  }
  return loads;
}

// Times EvaluateCases on N = range(0) cups and M = range(1) load cases; reports the time per
// load case and per cup and load case.
void RunEvaluate(benchmark::State& state, bool vacuum_needed, int threads) {
  const int n = static_cast<int>(state.range(0)), m = static_cast<int>(state.range(1));
  const Gripper g = MakeGripper(n);
  const std::vector<holdfast::LoadCase> loads = MakeLoads(g, m);
  holdfast::HoldCriteria hold;
  hold.vacuum_level = kVl;
  hold.friction = 0.5;
  holdfast::EvaluateOptions options;
  options.vacuum_needed = vacuum_needed;
  options.threads = threads;
  for (const auto& r : holdfast::EvaluateCases(g, loads, hold, options))
    if (r.detaches || !r.solved() || r.friction.status != holdfast::FrictionStatus::kSolved) {
      state.SkipWithError(("case " + r.name + " is not held and solved at vl = 0.64").c_str());
      return;
    }
  for (auto _ : state) benchmark::DoNotOptimize(holdfast::EvaluateCases(g, loads, hold, options));
  using benchmark::Counter;
  state.counters["per_case"] = Counter(m, Counter::kIsIterationInvariantRate | Counter::kInvert);
  state.counters["per_cup_case"] =
      Counter(static_cast<double>(n) * m, Counter::kIsIterationInvariantRate | Counter::kInvert);
}

// The core evaluation (normal solve, detachment, K solve; no vacuum against slip), one thread.
void BM_Evaluate(benchmark::State& state) { RunEvaluate(state, false, 1); }
BENCHMARK(BM_Evaluate)
    ->ArgsProduct({{1, 2, 4, 8, 16, 32, 64}, {1, 10, 100, 1000}})
    ->ArgNames({"cups", "cases"})
    ->Unit(benchmark::kMillisecond);

// The same with the vacuum against slip (mu = 0.5), N = 8.
void BM_EvaluateWithVacuumNeeded(benchmark::State& state) { RunEvaluate(state, true, 1); }
BENCHMARK(BM_EvaluateWithVacuumNeeded)
    ->ArgsProduct({{8}, {1, 10, 100, 1000}})
    ->ArgNames({"cups", "cases"})
    ->Unit(benchmark::kMillisecond);

// 1 and 2 OpenMP threads over the load cases, N = 8, M = 1000, wall-clock time.
void BM_EvaluateThreads(benchmark::State& state) {
  RunEvaluate(state, false, static_cast<int>(state.range(2)));
}
BENCHMARK(BM_EvaluateThreads)
    ->ArgsProduct({{8}, {1000}, {1, 2}})
    ->ArgNames({"cups", "cases", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
