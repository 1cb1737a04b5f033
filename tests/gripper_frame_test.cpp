// The normal system and the K solve in the gripper's own frame. Checked against the model
// itself by an exact symmetry: the same gripper and load moved rigidly in the plane (x -> s Q x
// + t, the load moved with it: F' = s^2 R F, T' = s^3 R T + t x F') and scaled (s from 1 um to
// 10 m of extent, p_atm kept, so vl is unchanged, line pressures scale by s, f_min is unchanged
// and K maps like a point) must give the same answer. In exact arithmetic the equality is an
// identity; in floating point the lip coordinates and the load are rounded at the moved
// position, an unavoidable relative error of about eps |t| / (s L), 1e-11 at most here (|t| / (s
// L) <= 2e4), so 1e-9 relative leaves a hundredfold margin for the solves. Also: the issue's
// concrete cases (far from O, or tiny) solve and agree with the same cups at O; only lips whose
// points are collinear are "degenerate", in those words.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "holdfast/model/detachment.h"
#include "holdfast/model/friction_solve.h"
#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

constexpr double kPatm = 1e5;
constexpr double kTol = 1e-9;

// Where a gripper of the base frame is put: x -> s q x + t (q a rotation by theta).
struct Placement {
  double s = 1.0;
  double theta = 0.0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  [[nodiscard]] Eigen::Matrix2d Q() const { return Eigen::Rotation2Dd(theta).toRotationMatrix(); }
  [[nodiscard]] Eigen::Vector2d Map(const Eigen::Vector2d& x) const { return s * (Q() * x) + t; }
};

// One cup of the base gripper, by its shape parameters (so that scaling is exact up to the
// rounding of the placed coordinates, not a second transformation of pieces).
struct CupSpec {
  enum Kind { kCircle, kSquare, kSlot, kTriangle } kind;
  Eigen::Vector2d center;
  double size;   // radius, side, or slot length, m
  double angle;  // rad
  double stiffness;
};

Lip PlaceLip(const CupSpec& c, const Placement& pl) {
  const Eigen::Vector2d centre = pl.Map(c.center);
  const double angle = c.angle + pl.theta;
  switch (c.kind) {
    case CupSpec::kCircle:
      return Lip::Circle(pl.s * c.size, centre);
    case CupSpec::kSquare:
      return Lip::Square(pl.s * c.size, centre, angle);
    case CupSpec::kSlot:
      return Lip::RoundedRectangle(pl.s * Eigen::Vector2d(c.size, 0.4 * c.size),
                                   pl.s * 0.15 * c.size, centre, angle);
    case CupSpec::kTriangle:
      return Lip::Polygon(
          {pl.s * Eigen::Vector2d(-0.5, -0.3) * c.size, pl.s * Eigen::Vector2d(0.6, -0.2) * c.size,
           pl.s * Eigen::Vector2d(0.1, 0.5) * c.size},
          centre, angle);
  }
  throw std::logic_error("unknown cup kind");
}

Gripper Place(const std::vector<CupSpec>& specs, const Placement& pl) {
  std::vector<Cup> cups;
  for (const CupSpec& c : specs) cups.emplace_back(PlaceLip(c, pl), c.stiffness);
  return Gripper(std::move(cups), kPatm);
}

// The base load (about the base O) moved with the gripper: forces by s^2 (pressures p_atm
// times areas), torques by s^3, then reduced to the new O: T' = T_at_t + t x F'.
Wrench PlaceLoad(const Wrench& w, const Placement& pl) {
  const Eigen::Matrix3d r = AxisAngleRotation(Eigen::Vector3d::UnitZ(), pl.theta);
  Wrench out;
  out.force = pl.s * pl.s * (r * w.force);
  const Eigen::Vector3d t3(pl.t.x(), pl.t.y(), 0.0);
  out.torque = pl.s * pl.s * pl.s * (r * w.torque) + t3.cross(out.force);
  return out;
}

// Lip points of the base gripper at which the pressure is compared: the vertices and the
// quarter points of every piece (a circle's extreme points among them).
std::vector<std::pair<int, Eigen::Vector2d>> SamplePoints(const Gripper& g) {
  std::vector<std::pair<int, Eigen::Vector2d>> out;
  for (int i = 0; i < static_cast<int>(g.cups().size()); ++i)
    for (const LipPiece& p : g.cups()[i].lip.pieces())
      for (double u : {0.0, 0.125, 0.25, 0.5, 0.75, 0.875}) out.emplace_back(i, p.PointAt(u));
  return out;
}

struct Outcome {
  Detachment detachment;
  std::vector<double> p;  // at the sample points (mapped), N/m
  PressureMinimum p_min;
  FrictionSolution friction;
};

Outcome Analyse(const Gripper& g, const Wrench& w, double vl,
                const std::vector<std::pair<int, Eigen::Vector2d>>& base_points,
                const Placement& pl) {
  Outcome o;
  o.detachment = MinimumVacuum(g, w);
  const PressureField f = g.Solve(w, vl);
  for (const auto& [cup, x] : base_points) o.p.push_back(f.At(pl.Map(x), g.cups()[cup].stiffness));
  o.p_min = MinimumPressure(g, f);
  o.friction = SolveFriction(g, f, w);
  return o;
}

// Largest discrepancies over all placements, printed by the test for the record.
struct Worst {
  double vl = 0, vl_max = 0, p = 0, f = 0, k = 0;
  int status_differs = 0;
  std::string note;  // the last differing friction status's message
};

// Compares the placed outcome with the base one; returns the relative discrepancies.
void Compare(const Outcome& base, const Outcome& moved, const Placement& pl, double extent,
             Worst* worst, bool friction_checked) {
  const double vl_scale = std::max(1.0, std::abs(base.detachment.vl_min));
  const double dvl = std::abs(moved.detachment.vl_min - base.detachment.vl_min) / vl_scale;
  EXPECT_LE(dvl, kTol) << "vl_min " << base.detachment.vl_min << " vs " << moved.detachment.vl_min;
  worst->vl = std::max(worst->vl, dvl);
  EXPECT_EQ(std::isfinite(base.detachment.vl_max), std::isfinite(moved.detachment.vl_max));
  if (std::isfinite(base.detachment.vl_max)) {
    const double d = std::abs(moved.detachment.vl_max - base.detachment.vl_max) /
                     std::max(1.0, std::abs(base.detachment.vl_max));
    EXPECT_LE(d, kTol);
    worst->vl_max = std::max(worst->vl_max, d);
  }
  // Line pressures scale by s; relative to the largest lip pressure of the base case.
  double p_scale = 0.0;
  for (double p : base.p) p_scale = std::max(p_scale, std::abs(p));
  ASSERT_GT(p_scale, 0.0);
  for (size_t j = 0; j < base.p.size(); ++j) {
    const double d = std::abs(moved.p[j] / pl.s - base.p[j]) / p_scale;
    EXPECT_LE(d, kTol) << "sample " << j << ": " << base.p[j] << " vs " << moved.p[j] / pl.s;
    worst->p = std::max(worst->p, d);
  }
  const double dpmin = std::abs(moved.p_min.value / pl.s - base.p_min.value) / p_scale;
  EXPECT_LE(dpmin, kTol);
  EXPECT_EQ(moved.p_min.cup, base.p_min.cup);
  worst->p = std::max(worst->p, dpmin);
  // The friction solve (f_min, K) is compared where both sides solved; a status that differs
  // (the solve not converging on one side) is counted, and asserted by FrictionIsTheSameToo.
  if (base.friction.status != moved.friction.status) {
    ++worst->status_differs;
    worst->note = moved.friction.message;
    return;
  }
  if (!base.friction.has_k()) return;
  const double df = std::abs(moved.friction.f_min - base.friction.f_min) / base.friction.f_min;
  // K in the gripper's own frame: back through the placement, relative to the lip extent.
  const Eigen::Vector2d k_back = pl.Q().transpose() * (moved.friction.k - pl.t) / pl.s;
  const double dk = (k_back - base.friction.k).norm() / extent;
  worst->f = std::max(worst->f, df);
  worst->k = std::max(worst->k, dk);
  if (friction_checked) {
    EXPECT_LE(df, kTol) << "f_min " << base.friction.f_min << " vs " << moved.friction.f_min;
    EXPECT_LE(dk, kTol) << "K " << base.friction.k.transpose() << " vs " << k_back.transpose();
  }
}

// A base gripper of extent about 1 (so s is the extent): four kinds of lip, unequal
// stiffnesses, loads that pull off, push on, shear and tilt.
std::vector<CupSpec> BaseCups() {
  return {{CupSpec::kCircle, {-0.6, 0.1}, 0.2, 0.0, 1.0},
          {CupSpec::kSquare, {0.5, -0.15}, 0.4, 0.3, 1.7},
          {CupSpec::kSlot, {0.0, 0.55}, 0.5, -0.4, 0.8},
          {CupSpec::kTriangle, {0.1, -0.6}, 0.5, 1.1, 1.2}};
}

std::vector<Wrench> BaseLoads() {
  return {Wrench::FromArray({3000, -2000, -8000, 1500, -2500, 800}),
          Wrench::FromArray({-500, 1200, 2000, -900, 300, -1500}),  // pushes on
          Wrench::FromArray({0, 4000, -3000, 4000, 0, 0})};         // pure shear and tilt
}

// Two round cups of stiffness 1 and 100: the vacuum alone lifts the far side of the stiff one
// (its pressure centre lies between the cups), so a load that presses that side holds only in
// a window [vl_min, vl_max].
std::vector<CupSpec> WindowCups() {
  return {{CupSpec::kCircle, {-0.5, 0.0}, 0.2, 0.0, 1.0},
          {CupSpec::kCircle, {0.5, 0.0}, 0.2, 0.0, 100.0}};
}

std::vector<Wrench> WindowLoads() {
  return {Wrench::FromArray({0, 500, -2000, 0, -1500, 100}),
          Wrench::FromArray({300, 0, -500, 200, -3000, 0}),
          Wrench::FromArray({300, 0, -500, 200, -6000, 0})};
}

std::vector<Placement> Placements() {
  std::vector<Placement> out;
  for (double s : {1e-6, 1e-3, 0.05, 1.0, 10.0})
    for (double theta : {0.0, 0.7, -2.9}) {
      // |t| / s up to 2e4 (1 km from 5 cm upward), beyond which the rounding of the placed
      // coordinates themselves (eps |t| / s) nears the tolerance.
      const double far = std::min(1000.0, 2e4 * s);
      for (const Eigen::Vector2d& dir :
           {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.6, -0.8), Eigen::Vector2d(-1, 0)})
        out.push_back({s, theta, far * dir});
    }
  return out;
}

// Every base load at every placement; friction_checked as for Compare.
Worst MoveEverything(bool friction_checked, const std::vector<CupSpec>& specs,
                     const std::vector<Wrench>& loads) {
  const Gripper base = Place(specs, {});
  const auto points = SamplePoints(base);
  Worst worst;
  int placements = 0;
  for (const Wrench& w : loads) {
    const Detachment d = MinimumVacuum(base, w);
    EXPECT_TRUE(d.possible());
    std::printf("base load: vl_min %.6f, vl_max %.6f\n", d.vl_min, d.vl_max);
    const double vl =
        std::max(d.vl_min, 0.0) + 0.25 * (std::min(d.vl_max, 1.0) - std::max(d.vl_min, 0.0));
    const Outcome want = Analyse(base, w, vl, points, {});
    EXPECT_TRUE(want.friction.ok()) << want.friction.message;
    for (const Placement& pl : Placements()) {
      SCOPED_TRACE("s " + std::to_string(pl.s) + " theta " + std::to_string(pl.theta) + " t (" +
                   std::to_string(pl.t.x()) + ", " + std::to_string(pl.t.y()) + ")");
      const Gripper g = Place(specs, pl);
      Compare(want, Analyse(g, PlaceLoad(w, pl), vl, points, pl), pl, base.Extent(), &worst,
              friction_checked);
      ++placements;
    }
  }
  std::printf(
      "%d placements: worst relative discrepancy vl_min %.2e, vl_max %.2e, lip "
      "pressure %.2e, f_min %.2e, K %.2e (of the extent); friction status differs in %d\n",
      placements, worst.vl, worst.vl_max, worst.p, worst.f, worst.k, worst.status_differs);
  return worst;
}

// vl_min, vl_max and the lip pressures: the normal system's answer.
TEST(GripperFrame, MovedRotatedAndScaledGripperGivesTheSameAnswer) {
  MoveEverything(/*friction_checked=*/false, BaseCups(), BaseLoads());
  MoveEverything(/*friction_checked=*/false, WindowCups(), WindowLoads());
}

// f_min and K to 1e-9 too: the K solve also runs in the gripper's own frame (the lips, the
// field and the load's torque moved to the lip centroid). Measured over 270 placements:
// f_min within 1.1e-10, K within 6.3e-10 of the extent, the same status everywhere.
TEST(GripperFrame, FrictionIsTheSameToo) {
  for (const Worst& worst :
       {MoveEverything(/*friction_checked=*/true, BaseCups(), BaseLoads()),
        MoveEverything(/*friction_checked=*/true, WindowCups(), WindowLoads())}) {
    EXPECT_EQ(worst.status_differs, 0) << worst.note;
    EXPECT_LE(worst.f, kTol);
    EXPECT_LE(worst.k, kTol);
  }
}

// The issue's cases, each against the same cups about O at their own size or at 1 m (the
// placement's inverse): they solve, and agree.
struct IssueCase {
  const char* name;
  std::vector<CupSpec> cups;  // about O
  Placement at;               // where and how large they are put
  Wrench load;                // about O, on the cups as given
};

TEST(GripperFrame, TheIssuesCasesSolve) {
  const std::vector<IssueCase> cases = {
      {"two 5 cm cups at 300 m",
       {{CupSpec::kCircle, {-0.05, 0}, 0.025, 0, 1}, {CupSpec::kCircle, {0.05, 0}, 0.025, 0, 1}},
       {1, 0, {300, 0}},
       Wrench::FromArray({5, 3, -40, 0.5, -0.8, 0.3})},
      {"two 5 cm cups, stiffness 1 and 2, at 300 m on a diagonal, turned",
       {{CupSpec::kCircle, {-0.05, 0}, 0.025, 0, 1}, {CupSpec::kCircle, {0.05, 0}, 0.025, 0, 2}},
       {1, 2.0, {212.1, -212.1}},
       Wrench::FromArray({5, 3, -40, 0.5, -0.8, 0.3})},
      {"a 2 mm cup at 30 m",
       {{CupSpec::kCircle, {0, 0}, 0.001, 0, 1}},
       {1, 0, {30, 0}},
       Wrench::FromArray({0.02, 0.01, -0.05, 1e-5, -2e-5, 1e-5})},
      {"two 2 mm cups 1 cm apart at 100 m",
       {{CupSpec::kCircle, {-0.005, 0}, 0.001, 0, 1}, {CupSpec::kCircle, {0.005, 0}, 0.001, 0, 1}},
       {1, 0, {100, 0}},
       Wrench::FromArray({0.02, 0.01, -0.1, 1e-4, -2e-4, 5e-5})},
      {"two 1 um cups at the origin (the same cups at 1 m, scaled by 1e-6)",
       {{CupSpec::kCircle, {-1, 0}, 0.5, 0, 1}, {CupSpec::kSquare, {1, 0}, 1, 0.2, 1}},
       {1e-6, 0, {0, 0}},
       Wrench::FromArray({2e4, 1e4, -5e4, 1e4, -2e4, 1e4})},
  };
  for (const IssueCase& c : cases) {
    SCOPED_TRACE(c.name);
    const Placement& pl = c.at;
    const Gripper g0 = Place(c.cups, {});
    std::unique_ptr<Gripper> g;
    ASSERT_NO_THROW(g = std::make_unique<Gripper>(Place(c.cups, pl)));
    const Detachment d0 = MinimumVacuum(g0, c.load);
    ASSERT_TRUE(d0.possible());
    const double vl = std::max(d0.vl_min, 0.0) + 0.2;
    const auto points = SamplePoints(g0);
    Worst worst;
    Compare(Analyse(g0, c.load, vl, points, {}), Analyse(*g, PlaceLoad(c.load, pl), vl, points, pl),
            pl, g0.Extent(), &worst, /*friction_checked=*/true);
    std::printf(
        "%s: vl_min %.6f, worst relative discrepancy vl_min %.2e, lip pressure %.2e, "
        "f_min %.2e, K %.2e\n",
        c.name, d0.vl_min, worst.vl, worst.p, worst.f, worst.k);
  }
}

TEST(GripperFrame, OnlyCollinearLipsAreDegenerate) {
  // A triangle of height 2e-12 of its base: accepted as a lip (its area passes Lip::Polygon's
  // 1e-12 test) but its points lie on one line to rounding.
  const Lip sliver = Lip::Polygon({{-0.5, 0}, {0.5, 0}, {0, 2e-12}}, {0, 0}, 0);
  try {
    Gripper g({Cup(sliver)}, kPatm);
    ADD_FAILURE() << "a collinear lip solved";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "the lips are degenerate: every lip point lies on one line, so no linear pressure "
              "is determined");
  }
  // A 1000:1 sliver far from O is a lip, not a line.
  const Lip thin = Lip::Polygon({{-0.5, 0}, {0.5, 0}, {0, 1e-3}}, {500, -300}, 0.3);
  EXPECT_NO_THROW(Gripper({Cup(thin)}, kPatm));
}

}  // namespace
}  // namespace holdfast
