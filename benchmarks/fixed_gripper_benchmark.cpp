// PlaceFixedGripper: a fixed gripper of 24 round cups in 6 zones on a face of about 1000
// vertices, 2 threads, for each objective.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/optimize/fixed_gripper.h"

namespace {

using holdfast::FixedGripper;
using holdfast::FixedGripperObjective;

constexpr double kPi = std::numbers::pi;

// A 0.5 m x 0.32 m plate whose four sides wave (amplitude 3 mm, 40 mm period), `per_side`
// vertices per side, with a slot-shaped hole of 48 vertices left of the middle.
holdfast::Face WavyRectangle(int per_side) {
  holdfast::Face face;
  const std::array<Eigen::Vector2d, 4> corner{{{0, 0}, {0.5, 0}, {0.5, 0.32}, {0, 0.32}}};
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector2d a = corner[s], b = corner[(s + 1) % 4];
    const Eigen::Vector2d dir = (b - a).normalized();
    const Eigen::Vector2d out(dir.y(), -dir.x());
    const double length = (b - a).norm();
    for (int k = 0; k < per_side; ++k) {
      const double u = length * k / per_side;
      face.outer.push_back(a + u * dir + 0.003 * std::sin(2 * kPi * u / 0.04) * out);
    }
  }
  holdfast::Ring hole;
  for (int k = 48; k > 0; --k) {
    const double t = 2 * kPi * k / 48;
    hole.emplace_back(0.16 + 0.03 * std::cos(t), 0.16 + 0.012 * std::sin(t));
  }
  face.holes.push_back(hole);
  holdfast::ValidateFace(&face);
  return face;
}

// 24 cups of lip radius 15 mm and rim 2 mm on a 6 x 4 grid of 55 mm pitch, a zone per column.
FixedGripper Grid() {
  FixedGripper g;
  for (int z = 0; z < 6; ++z) {
    g.zone_names.push_back("column " + std::to_string(z));
    for (int row = 0; row < 4; ++row) {
      holdfast::Cup cup(holdfast::Lip::Circle(0.015, {0.055 * (z - 2.5), 0.055 * (row - 1.5)}));
      cup.rim = 0.002;
      g.cups.push_back({cup, z});
    }
  }
  return g;
}

holdfast::LoadCase Case(const std::string& name, const std::array<double, 6>& w) {
  holdfast::LoadCase c;
  c.name = name;
  c.wrench = holdfast::Wrench::FromArray(w);
  return c;
}

// range(0): 0 fewest zones, 1 least vacuum.
void BM_PlaceFixedGripper(benchmark::State& state) {
  const holdfast::Face face = WavyRectangle(250);
  const FixedGripper g = Grid();
  const Eigen::Vector3d com(0.25, 0.16, 0.02);
  // A pull of 300 N and a swing of 60 N sideways at the centre of mass, torques com x F about
  // the origin: (c_y F_z - c_z F_y, c_z F_x - c_x F_z, c_x F_y - c_y F_x).
  const std::vector<holdfast::LoadCase> loads = {
      Case("pull", {0, 0, -300, 0.16 * -300, -0.25 * -300, 0}),
      Case("swing", {60, 0, -300, 0.16 * -300, 0.02 * 60 - 0.25 * -300, -0.16 * 60})};
  holdfast::HoldCriteria hold;
  hold.vacuum_level = 0.6;
  holdfast::FixedGripperOptions opts;
  opts.objective = state.range(0) == 0 ? FixedGripperObjective::kFewestZones
                                       : FixedGripperObjective::kLeastVacuum;
  opts.threads = 2;
  holdfast::FixedGripperResult res;
  for (auto _ : state) {
    res = holdfast::PlaceFixedGripper(face, g, 101325.0, loads, hold, com, opts);
    benchmark::DoNotOptimize(res);
  }
  if (!res.has_design) state.SkipWithError(res.message.c_str());
  state.counters["vertices"] = static_cast<double>(face.outer.size() + face.holes[0].size());
  state.counters["zones_on"] = static_cast<double>(res.zones_on.size());
  state.counters["vl_required"] = res.value.vl_required;
  state.counters["model_evals"] = static_cast<double>(res.model_evaluations);
  state.counters["subsets"] = static_cast<double>(res.subsets_fitting);
}
BENCHMARK(BM_PlaceFixedGripper)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
