#pragma once
// Canonical layout problems shared by layout_problem_test and layout_optimizer_test (one header
// every back end reuses).
#include <array>
#include <string>

#include "holdfast/optimize/layout_problem.h"

namespace holdfast::testing {

/// The region x0 <= x <= x1, y0 <= y <= y1 (m) as four rows a c <= b.
inline LinearRegion Box(double x0, double x1, double y0, double y1) {
  LinearRegion r;
  r.a.resize(4, 2);
  r.a << 1, 0, -1, 0, 0, 1, 0, -1;
  r.b.resize(4);
  r.b << x1, -x0, y1, -y0;
  return r;
}

/// A load case of the wrench [Fx, Fy, Fz, Tx, Ty, Tz] (N, N m).
inline LoadCase Case(const std::string& name, const std::array<double, 6>& w) {
  LoadCase c;
  c.name = name;
  c.wrench = Wrench::FromArray(w);
  return c;
}

/// Four shapes: a circle (with a rim), a turned square of stiffness 1.5, a slot (rounded
/// rectangle) and a triangle, each with its reference point at the origin, in a 0.4 m x 0.3 m
/// box; three loads with tangential parts and moments of both signs; vl = 0.6, mu = 0.5,
/// S_detach = 1.3, S_slip = 1.5, gap 0.01 m.
/// `s` scales every length (forces by s^2 and moments by s^3, so that pressures scale by s and
/// every row of the NLP is unchanged).
inline LayoutProblemData MixedShapes(LayoutObjective objective, double s = 1.0) {
  LayoutProblemData d;
  d.cups.emplace_back(Lip::Circle(0.025 * s, {0, 0}));
  d.cups.emplace_back(Lip::Square(0.04 * s, {0, 0}, 0.3), 1.5);
  d.cups.emplace_back(Lip::RoundedRectangle({0.06 * s, 0.03 * s}, 0.015 * s, {0, 0}, 0.7));
  d.cups.emplace_back(Lip::Polygon(
      {{-0.02 * s, -0.015 * s}, {0.025 * s, -0.01 * s}, {0.0, 0.025 * s}}, {0, 0}, 0.0));
  d.cups[0].rim = 0.005 * s;
  d.p_atm = 100000.0;
  const double f = s * s, t = s * s * s;
  d.loads = {Case("hang", {3 * f, -2 * f, -60 * f, 1.5 * t, -2.0 * t, 0.4 * t}),
             Case("tilt", {-25 * f, 10 * f, -20 * f, -3.0 * t, 1.0 * t, -0.8 * t}),
             Case("swing", {15 * f, 30 * f, -40 * f, 2.0 * t, 2.5 * t, 1.2 * t})};
  d.hold.vacuum_level = 0.6;
  d.hold.friction = 0.5;
  d.hold.safety_detach = 1.3;
  d.hold.safety_slip = 1.5;
  for (int i = 0; i < 4; ++i) d.regions.push_back(Box(-0.2 * s, 0.2 * s, -0.15 * s, 0.15 * s));
  d.gap = 0.01 * s;
  d.objective = objective;
  return d;
}

/// A feasible layout of MixedShapes (2 N centre coordinates, m).
inline Eigen::VectorXd MixedCentres() {
  Eigen::VectorXd c(8);
  c << -0.11, -0.07, 0.12, -0.05, 0.09, 0.08, -0.08, 0.06;
  return c;
}

/// A 0.6 m x 0.4 m face; four round cups of lip radius 0.03 m and rim 0.01 m kept 0.01 m inside
/// the edge: with a footprint radius of 0.04 m every centre lies in the inset rectangle
/// [-0.25, 0.25] x [-0.15, 0.15] m. A 10 kg part hangs from the face (Fz = -98.1 N) under moments
/// of 15 N m about X and Y, of both signs (four cases) or positive only (two); detach objective.
constexpr double kRectangleHalfX = 0.25, kRectangleHalfY = 0.15;

inline LayoutProblemData Rectangle(bool both_signs) {
  constexpr double kMoment = 15.0;
  LayoutProblemData d;
  for (int i = 0; i < 4; ++i) {
    d.cups.emplace_back(Lip::Circle(0.03, {0, 0}));
    d.cups.back().rim = 0.01;
    d.regions.push_back(Box(-kRectangleHalfX, kRectangleHalfX, -kRectangleHalfY, kRectangleHalfY));
  }
  d.p_atm = 101325.0;
  d.gap = 0.02;
  d.objective = LayoutObjective::kDetach;
  d.loads = {Case("+Tx", {0, 0, -98.1, kMoment, 0, 0}), Case("+Ty", {0, 0, -98.1, 0, kMoment, 0})};
  if (both_signs) {
    d.loads.push_back(Case("-Tx", {0, 0, -98.1, -kMoment, 0, 0}));
    d.loads.push_back(Case("-Ty", {0, 0, -98.1, 0, -kMoment, 0}));
  }
  return d;
}

/// The inset rectangle's corners, one cup each.
inline Eigen::VectorXd RectangleCorners() {
  Eigen::VectorXd c(8);
  c << -kRectangleHalfX, -kRectangleHalfY, kRectangleHalfX, -kRectangleHalfY, kRectangleHalfX,
      kRectangleHalfY, -kRectangleHalfX, kRectangleHalfY;
  return c;
}

}  // namespace holdfast::testing
