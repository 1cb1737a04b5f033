// A program built against the installed holdfast package: one square cup of side L under a pull
// Fz, against the closed form vl_min = -Fz / (p_atm L^2) (eq. 26 with no moments), and the
// cup's allowed region on a square face (the geometry layer) to show that every layer links.
#include <cmath>
#include <cstdio>

#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/evaluate.h"

int main() {
  using namespace holdfast;
  const double side = 0.1, p_atm = 100000.0, fz = -300.0;
  const Gripper gripper({Cup(Lip::Square(side, {0, 0}, 0.0))}, p_atm);
  LoadCase pull;
  pull.name = "pull";
  pull.wrench = Wrench::FromArray({0, 0, fz, 0, 0, 0});
  const CaseResult r = EvaluateCase(gripper, pull, HoldCriteria{});
  const double want = -fz / (p_atm * side * side);
  Face face;
  face.outer = {{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}};
  const PlacementRegion region =
      ComputePlacementRegion(face, Cup(Lip::Square(side, {0, 0}, 0.0)), 0.0, 0.0);
  std::printf("vl_min %.12f (closed form %.12f); region %s\n", r.detachment.vl_min, want,
              region.empty() ? "empty" : "found");
  return std::abs(r.detachment.vl_min - want) <= 1e-12 && !region.empty() ? 0 : 1;
}
