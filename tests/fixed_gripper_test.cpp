// PlaceFixedGripper: the pose and zones of a fixed gripper with switchable zones.
#include "holdfast/optimize/fixed_gripper.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/placement_region.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPatm = 1e5;

Face Rectangle(double x0, double x1, double y0, double y1) {
  Face f;
  f.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const FaceCheck check = ValidateFace(&f);
  EXPECT_TRUE(check.ok()) << check.problem;
  return f;
}

FixedGripperCup Round(double r, double x, double y, int zone) {
  return {Cup(Lip::Circle(r, {x, y})), zone};
}

LoadCase Case(const std::string& name, const std::array<double, 6>& w) {
  LoadCase c;
  c.name = name;
  c.wrench = Wrench::FromArray(w);
  return c;
}

// The worst-case required vacuum of cups placed by the pose (t, theta), computed here with the
// public model functions only (Gripper, EvaluateCases, FindWorst): +inf when no single level
// holds every case.
double Required(const FixedGripper& g, unsigned zones, const Eigen::Vector2d& t, double theta,
                const std::vector<LoadCase>& loads, const HoldCriteria& hold) {
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(theta).toRotationMatrix();
  std::vector<Cup> placed;
  for (const auto& c : g.cups) {
    if ((zones >> c.zone) & 1U) {
      placed.push_back(PlaceCup(c.cup, Eigen::Vector2d(t + q * c.cup.lip.center()), theta));
    }
  }
  const std::vector<CaseResult> results = EvaluateCases(Gripper(placed, kPatm), loads, hold);
  const WorstCase w = FindWorst(results);
  return w.common_level() ? w.vl_required : std::numeric_limits<double>::infinity();
}

unsigned MaskOf(const std::vector<int>& zones) {
  unsigned m = 0;
  for (const int z : zones) m |= 1U << z;
  return m;
}

// (1) Four cups of radius r at the corners (+-a, +-b) of the gripper frame, the diagonals as
// two zones, on a rectangle of 2 (a + r + d) x 2 (b + r + d) centred at c. With both zones on,
// each disc must keep within its quarter: a cup centre (x, y) needs |x - c_x| <= a + d and
// |y - c_y| <= b + d, so the translation lies within d of c in x and y, and the turn theta
// (mod pi: the array and the rectangle are both symmetric under a half turn, the one symmetry)
// needs a |sin theta| + b cos theta <= b + d, i.e. |sin theta| <= (d + b (1 - cos theta)) / a,
// about d / a = 0.02 rad. A pull F at the centre of mass needs at least F / (p_atm sum A) from
// any set of cups (the lips carry no tension: the vacuum forces at least balance the pull), so
// one zone (2 cups) needs 0.8 > vl = 0.64 and cannot hold: the fewest zones are both, at that
// pose.
TEST(FixedGripper, TwoZonesFitOnlyAtTheCentredPose) {
  const double r = 0.02, a = 0.1, b = 0.05, d = 0.002;
  const Eigen::Vector2d c(0.3, 0.2);
  const Face face =
      Rectangle(c.x() - a - r - d, c.x() + a + r + d, c.y() - b - r - d, c.y() + b + r + d);
  FixedGripper g;
  g.zone_names = {"diagonal", "antidiagonal"};
  g.cups = {Round(r, -a, -b, 0), Round(r, a, b, 0), Round(r, a, -b, 1), Round(r, -a, b, 1)};
  const double area = kPi * r * r;
  const double force = 0.4 * kPatm * 4 * area;  // four cups need 0.4, two need 0.8
  const Eigen::Vector3d com(c.x(), c.y(), 0.03);
  // The pull at the centre of mass, its torque about the face's origin: com x (0, 0, -F).
  const std::vector<LoadCase> loads = {
      Case("pull", {0, 0, -force, -com.y() * force, com.x() * force, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.64;
  FixedGripperOptions opts;
  opts.objective = FixedGripperObjective::kFewestZones;
  const FixedGripperResult res = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_EQ(res.zones_on, (std::vector<int>{0, 1}));
  EXPECT_EQ(res.active_cups, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LE(std::abs(res.x - c.x()), d);
  EXPECT_LE(std::abs(res.y - c.y()), d);
  const double turn = std::remainder(res.theta, kPi);  // mod the half-turn symmetry
  EXPECT_LE(std::abs(std::sin(turn)), (d + b * (1 - std::cos(turn))) / a);
  // The lower bound F / (p_atm 4 A) = 0.4 of the comment, and at most the operating level.
  EXPECT_GE(res.value.vl_required, 0.4 - 1e-12);
  EXPECT_LE(res.value.vl_required, hold.vacuum_level);
  // The placed cups are the gripper's, moved by the pose (PlaceCup's convention).
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(res.theta).toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d want = Eigen::Vector2d(res.x, res.y) + q * g.cups[i].cup.lip.center();
    EXPECT_NEAR((res.placed_cups[i].lip.center() - want).norm(), 0.0, 1e-12);
  }
  EXPECT_TRUE(CheckLayout(face, res.placed_cups, 0.0, 0.0).feasible);
}

// (2) Three zones of two round cups each (radii 15, 20, 25 mm) on a 1 m square, against a pull
// and a swing at the centre of mass. The square holds the gripper (bounding radius 0.152 m) at
// every translation within 0.03 m of the origin and every turn, so the brute force below need
// not test containment: it takes every set of zones and the poses t on a 5 mm grid of
// [-0.03, 0.03]^2, theta every 10 degrees, with the public model (Required). The fewest zones
// that hold are one zone (the 15 mm pair needs at least F / (p_atm A) = 0.71 > 0.64 by the
// bound of test 1, but a larger pair holds), while the least vacuum takes all three.
TEST(FixedGripper, FewestZonesAndLeastVacuumAgainstBruteForce) {
  const Face face = Rectangle(-0.5, 0.5, -0.5, 0.5);
  FixedGripper g;
  g.zone_names = {"small", "medium", "large"};
  g.cups = {Round(0.015, -0.05, 0, 0), Round(0.015, 0.05, 0, 0),     Round(0.02, 0, -0.07, 1),
            Round(0.02, 0, 0.07, 1),   Round(0.025, -0.09, 0.09, 2), Round(0.025, 0.09, -0.09, 2)};
  const Eigen::Vector3d com(0.0, 0.0, 0.05);
  // Forces at the centre of mass; torques com x F about the origin.
  const std::vector<LoadCase> loads = {Case("pull", {0, 0, -100, 0, 0, 0}),
                                       Case("swing", {0, 20, -100, -0.05 * 20, 0, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.64;

  // The brute force: per set of zones the least required vacuum over the grid.
  std::vector<double> best(8, std::numeric_limits<double>::infinity());
  for (unsigned s = 1; s < 8; ++s) {
    for (int ix = -6; ix <= 6; ++ix) {
      for (int iy = -6; iy <= 6; ++iy) {
        for (int k = 0; k < 36; ++k) {
          const double v = Required(g, s, {0.005 * ix, 0.005 * iy}, k * kPi / 18, loads, hold);
          best[s] = std::min(best[s], v);
        }
      }
    }
  }
  // Fewest zones: the smallest holding size, its best set; least vacuum: the best set overall.
  unsigned fewest = 0, least = 1;
  for (unsigned s = 1; s < 8; ++s) {
    const int n = __builtin_popcount(s);
    if (best[s] <= hold.vacuum_level &&
        (fewest == 0 || n < __builtin_popcount(fewest) ||
         (n == __builtin_popcount(fewest) && best[s] < best[fewest]))) {
      fewest = s;
    }
    if (best[s] < best[least]) least = s;
  }
  ASSERT_NE(fewest, 0U);
  ASSERT_EQ(__builtin_popcount(fewest), 1);
  ASSERT_EQ(least, 7U);
  // The answers are apart by more than the tolerance of the comparison below.
  // The module searches finer than the grid (its refinement is continuous) but locally: it must
  // come within 2e-3 (0.2 % of p_atm) of the grid's best or beat it.
  const double tol = 2e-3;
  for (unsigned s = 1; s < 8; ++s) {
    if (s != least) {
      EXPECT_GT(best[s], best[least] + 2 * tol) << s;
    }
    if (s != fewest && __builtin_popcount(s) == 1 && best[s] <= hold.vacuum_level) {
      EXPECT_GT(best[s], best[fewest] + 2 * tol) << s;
    }
  }

  FixedGripperOptions opts;
  opts.threads = 2;
  opts.objective = FixedGripperObjective::kFewestZones;
  const FixedGripperResult few = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
  ASSERT_TRUE(few.ok()) << few.message;
  EXPECT_EQ(MaskOf(few.zones_on), fewest);
  EXPECT_LE(few.value.vl_required, best[fewest] + tol);
  // Its value is the model's at its pose, recomputed here.
  EXPECT_NEAR(Required(g, MaskOf(few.zones_on), {few.x, few.y}, few.theta, loads, hold),
              few.value.vl_required, 1e-12);

  opts.objective = FixedGripperObjective::kLeastVacuum;
  const FixedGripperResult lv = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
  ASSERT_TRUE(lv.ok()) << lv.message;
  EXPECT_EQ(MaskOf(lv.zones_on), least);
  EXPECT_LE(lv.value.vl_required, best[least] + tol);
  EXPECT_NEAR(Required(g, MaskOf(lv.zones_on), {lv.x, lv.y}, lv.theta, loads, hold),
              lv.value.vl_required, 1e-12);
  EXPECT_EQ(lv.complete_up_to, 3);

  // One thread gives the same search (the parallel loops write their own slots).
  opts.threads = 1;
  const FixedGripperResult one = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
  EXPECT_EQ(one.zones_on, lv.zones_on);
  EXPECT_EQ(one.x, lv.x);
  EXPECT_EQ(one.y, lv.y);
  EXPECT_EQ(one.theta, lv.theta);
  EXPECT_EQ(one.model_evaluations, lv.model_evaluations);
}

// Beyond the exact limit: with exact_zone_limit 2 the three zones of the test above are
// enumerated while the count stays within 2^2 = 4: the 3 single zones and 1 pair, so the search
// is complete up to one zone and says so. The fewest zones (one, by the brute force above: the
// 15 mm pair cannot hold and the others can) are still found.
TEST(FixedGripper, EnumerationBeyondTheLimitReportsItsBound) {
  const Face face = Rectangle(-0.5, 0.5, -0.5, 0.5);
  FixedGripper g;
  g.zone_names = {"small", "medium", "large"};
  g.cups = {Round(0.015, -0.05, 0, 0), Round(0.015, 0.05, 0, 0),     Round(0.02, 0, -0.07, 1),
            Round(0.02, 0, 0.07, 1),   Round(0.025, -0.09, 0.09, 2), Round(0.025, 0.09, -0.09, 2)};
  const std::vector<LoadCase> loads = {Case("pull", {0, 0, -100, 0, 0, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.64;
  FixedGripperOptions opts;
  opts.exact_zone_limit = 2;
  opts.objective = FixedGripperObjective::kLeastVacuum;
  const FixedGripperResult res =
      PlaceFixedGripper(face, g, kPatm, loads, hold, Eigen::Vector3d(0, 0, 0.05), opts);
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_EQ(res.complete_up_to, 1);
  EXPECT_EQ(res.subsets_fitting, 4);
  EXPECT_NE(res.message.find("every set of up to 1 zones enumerated (of 3)"), std::string::npos)
      << res.message;
  // The least vacuum among {small}, {medium}, {large}, {small, medium}: a pull through the
  // lips' centroid loads them uniformly, so the least level is F / (p_atm sum A), reached when
  // the centroid is under the centre of mass (the screening's first candidate) and a lower
  // bound anywhere (test 1). The largest area is that of {large}, 2 pi 0.025^2, and of
  // {small, medium}, 2 pi (0.015^2 + 0.02^2): the same (3-4-5), so the level, not the set, is
  // checked.
  EXPECT_NEAR(res.value.vl_required, 100 / (kPatm * 2 * kPi * 0.025 * 0.025), 1e-9);
}

// A turned strip and a cup that is not round: one rectangular lip L x w = 100 x 20 mm on a
// strip W = 30 mm wide turned by 30 degrees. The lip fits only along the strip: at a turn phi
// from it, its width across the strip is L |sin phi| + w cos phi <= W (about |phi| <= 0.1 rad),
// so theta is 30 degrees modulo the half turn (the rectangle's symmetry) within that bound.
TEST(FixedGripper, NonRoundCupTurnsWithTheGripper) {
  const double turn = kPi / 6, length = 0.3, width = 0.03;
  const Eigen::Vector2d u(std::cos(turn), std::sin(turn)), n(-std::sin(turn), std::cos(turn));
  Face face;
  face.outer = {-0.5 * length * u - 0.5 * width * n, 0.5 * length * u - 0.5 * width * n,
                0.5 * length * u + 0.5 * width * n, -0.5 * length * u + 0.5 * width * n};
  ASSERT_TRUE(ValidateFace(&face).ok());
  FixedGripper g;
  g.zone_names = {"slot"};
  g.cups = {{Cup(Lip::Rectangle({0.1, 0.02}, {0.01, 0.0}, 0.0)), 0}};
  const std::vector<LoadCase> loads = {Case("pull", {0, 0, -20, 0, 0, 0})};
  const FixedGripperResult res =
      PlaceFixedGripper(face, g, kPatm, loads, HoldCriteria{}, Eigen::Vector3d(0, 0, 0.01), {});
  ASSERT_TRUE(res.ok()) << res.message;
  const double phi = std::remainder(res.theta - turn, kPi);
  EXPECT_LE(0.1 * std::abs(std::sin(phi)) + 0.02 * std::cos(phi), width);
  // The lip is turned with the gripper: its centre at t + R(theta) (0.01, 0), its long side
  // along the strip.
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(res.theta).toRotationMatrix();
  EXPECT_NEAR((res.placed_cups[0].lip.center() -
               (Eigen::Vector2d(res.x, res.y) + q * Eigen::Vector2d(0.01, 0.0)))
                  .norm(),
              0.0, 1e-12);
  EXPECT_TRUE(CheckLayout(face, res.placed_cups, 0.0, 0.0).feasible);
}

// (3) Bad gripper and options: IsValid names the field; PlaceFixedGripper throws with it.
TEST(FixedGripper, InvalidInputIsNamed) {
  std::string why;
  FixedGripper g;
  g.zone_names = {"a"};
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why, "cups: no cups");
  g.cups = {Round(0.01, 0, 0, 0), Round(0.01, 0.05, 0, 1)};
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why, "cups[1].zone: 1 is not a zone (0 to 0)");
  g.zone_names = {"a", "b", "c"};
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why, "zone_names[2]: zone 'c' has no cup");
  g.zone_names = {"a", "a"};
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why, "zone_names[1]: 'a' named twice");
  g.zone_names = {"a", "b"};
  EXPECT_TRUE(g.IsValid(&why)) << why;
  g.cups[1] = Round(0.01, 0.015, 0, 1);  // centres 15 mm apart, radii 10 mm: they overlap
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why.rfind("cups: the footprints overlap (", 0), 0U) << why;
  g.cups[1].cup.stiffness = 0.0;
  g.cups[1].cup.lip = Lip::Circle(0.01, {0.05, 0});
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_EQ(why, "cups[1].stiffness: must be finite and > 0");

  FixedGripperOptions o;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.angle_step = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "angle_step: must be in (0, 2 pi] rad");
  o = {};
  o.margin = -1e-3;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "margin: must be finite and >= 0 m");
  o = {};
  o.grid = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "grid: must be 1 to 1000");
  o = {};
  o.exact_zone_limit = 21;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "exact_zone_limit: must be 1 to 20");
  o = {};
  o.threads = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "threads: must be >= 0");

  const Face face = Rectangle(0, 1, 0, 1);
  const std::vector<LoadCase> loads = {Case("pull", {0, 0, -1, 0, 0, 0})};
  try {
    (void)PlaceFixedGripper(face, g, kPatm, loads, HoldCriteria{}, Eigen::Vector3d::Zero(), {});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "fixed gripper: cups[1].stiffness: must be finite and > 0");
  }
  g.cups[1].cup.stiffness = 1.0;
  EXPECT_THROW(
      (void)PlaceFixedGripper(face, g, kPatm, {}, HoldCriteria{}, Eigen::Vector3d::Zero(), {}),
      std::invalid_argument);
  EXPECT_THROW(
      (void)PlaceFixedGripper(face, g, kPatm, loads, HoldCriteria{}, Eigen::Vector3d::Zero(), o),
      std::invalid_argument);
}

// (4) A strip 0.5 m x 0.04 m with a hole: zone 0 is a row of three cups of radius 15 mm
// (centres 60 mm apart), zone 1 one cup 100 mm beside the middle one. On the strip the row
// must lie along it (a turn by theta needs 0.06 |sin theta| + 0.015 <= 0.02), and then the
// fourth cup is 0.1 cos(theta) > 0.02 off the strip's axis: it always overhangs the edge, so
// {0, 1} never fits (the monotone bound: only {0} and {1} fit). A pull of F = 0.5 p_atm 3 A
// at the centre of mass needs 0.5 from the row (the bound of test 1 is reached when the row is
// centred under the load) and at least 1.5 from the single cup: the answer is zone 0 alone,
// with the fourth cup placed off the face.
TEST(FixedGripper, InactiveCupMayOverhangActiveMayNot) {
  Face face;
  face.outer = {{0, 0}, {0.5, 0}, {0.5, 0.04}, {0, 0.04}};
  face.holes = {{{0.05, 0.015}, {0.07, 0.015}, {0.07, 0.025}, {0.05, 0.025}}};
  const FaceCheck check = ValidateFace(&face);
  ASSERT_TRUE(check.ok()) << check.problem;
  const double r = 0.015, area = kPi * r * r;
  FixedGripper g;
  g.zone_names = {"row", "side"};
  g.cups = {Round(r, -0.06, 0, 0), Round(r, 0, 0, 0), Round(r, 0.06, 0, 0), Round(r, 0, 0.1, 1)};
  const double force = 0.5 * kPatm * 3 * area;
  const Eigen::Vector3d com(0.3, 0.02, 0.01);
  const std::vector<LoadCase> loads = {
      Case("pull", {0, 0, -force, -com.y() * force, com.x() * force, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.64;
  for (const auto objective :
       {FixedGripperObjective::kFewestZones, FixedGripperObjective::kLeastVacuum}) {
    FixedGripperOptions opts;
    opts.objective = objective;
    const FixedGripperResult res = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
    ASSERT_TRUE(res.ok()) << res.message;
    EXPECT_EQ(res.zones_on, (std::vector<int>{0}));
    EXPECT_EQ(res.subsets_fitting, 2);              // {0} and {1}; {0, 1} is cut by the bound
    EXPECT_GE(res.value.vl_required, 0.5 - 1e-12);  // the bound F / (p_atm 3 A)
    // The active cups keep on the face (and off the hole); the inactive one, placed by the same
    // pose, does not.
    EXPECT_TRUE(CheckLayout(face, res.placed_cups, 0.0, 0.0).feasible);
    const Eigen::Matrix2d q = Eigen::Rotation2Dd(res.theta).toRotationMatrix();
    const Cup side = PlaceCup(
        g.cups[3].cup,
        Eigen::Vector2d(Eigen::Vector2d(res.x, res.y) + q * g.cups[3].cup.lip.center()), res.theta);
    EXPECT_FALSE(CheckLayout(face, std::vector<Cup>{side}, 0.0, 0.0).feasible);
  }
}

// The same over a hole: the row of three cups of radius r = 15 mm (centres 60 mm apart, on the
// gripper's x axis) fits a strip of 2 (0.06 + r + d) x 2 (r + d), d = 2 mm, only with the
// translation within d of the strip's centre in x and y and, theta' = theta mod pi (the half
// turn is the symmetry), |sin theta'| <= d / 0.06 (an end cup's offset 0.06 sin theta' across
// the strip must stay within d). Zone 1 is a cup of radius 10 mm between two of them at
// (0.03, 0); the strip has square holes of side 8 mm at (+-0.03, 0) from its centre. At every
// such pose the small cup's centre t + R(theta) (0.03, 0) is within
// sqrt(2) d + 0.03 * 2 sin(|theta'| / 2) <= 3.9 mm of a hole's centre, inside its 10 mm disc:
// it covers that hole, so {0, 1} never fits, and the answer is the row alone with the small
// cup over a hole. The row stays 0.03 - 0.004 - r - d = 9 mm from each hole.
TEST(FixedGripper, InactiveCupMayCoverAHole) {
  const double r = 0.015, d = 0.002, hx = 0.06 + r + d, hy = r + d, s = 0.004;
  const Eigen::Vector2d c(0.2, 0.1);
  Face face;
  face.outer = {{c.x() - hx, c.y() - hy},
                {c.x() + hx, c.y() - hy},
                {c.x() + hx, c.y() + hy},
                {c.x() - hx, c.y() + hy}};
  for (const double sx : {-0.03, 0.03}) {
    face.holes.push_back({{c.x() + sx - s, c.y() - s},
                          {c.x() + sx + s, c.y() - s},
                          {c.x() + sx + s, c.y() + s},
                          {c.x() + sx - s, c.y() + s}});
  }
  ASSERT_TRUE(ValidateFace(&face).ok());
  FixedGripper g;
  g.zone_names = {"row", "between"};
  g.cups = {Round(r, -0.06, 0, 0), Round(r, 0, 0, 0), Round(r, 0.06, 0, 0),
            Round(0.01, 0.03, 0, 1)};
  const double force = 0.5 * kPatm * 3 * kPi * r * r;  // the row needs 0.5, the small cup 3.4
  const Eigen::Vector3d com(c.x(), c.y(), 0.01);
  const std::vector<LoadCase> loads = {
      Case("pull", {0, 0, -force, -com.y() * force, com.x() * force, 0})};
  HoldCriteria hold;
  hold.vacuum_level = 0.64;
  FixedGripperOptions opts;
  opts.objective = FixedGripperObjective::kLeastVacuum;
  const FixedGripperResult res = PlaceFixedGripper(face, g, kPatm, loads, hold, com, opts);
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_EQ(res.zones_on, (std::vector<int>{0}));
  EXPECT_LE(std::abs(res.x - c.x()), d);
  EXPECT_LE(std::abs(res.y - c.y()), d);
  EXPECT_TRUE(CheckLayout(face, res.placed_cups, 0.0, 0.0).feasible);
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(res.theta).toRotationMatrix();
  const Cup small = PlaceCup(
      g.cups[3].cup,
      Eigen::Vector2d(Eigen::Vector2d(res.x, res.y) + q * g.cups[3].cup.lip.center()), res.theta);
  const LayoutCheck over = CheckLayout(face, std::vector<Cup>{small}, 0.0, 0.0);
  EXPECT_FALSE(over.feasible);
  ASSERT_FALSE(over.violations.empty());
  EXPECT_NE(over.violations.front().find("hole"), std::string::npos) << over.violations.front();
}

// The objective's words (the enum name table's message for an unknown one).
TEST(FixedGripper, ObjectiveWords) {
  for (const auto o : {FixedGripperObjective::kFewestZones, FixedGripperObjective::kLeastVacuum}) {
    EXPECT_EQ(FixedGripperObjectiveFromString(ToString(o)), o);
  }
  EXPECT_EQ(ToString(FixedGripperObjective::kLeastVacuum), "least_vacuum");
  try {
    (void)FixedGripperObjectiveFromString("most_zones");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown fixed gripper objective 'most_zones' (valid: fewest_zones, least_vacuum)");
  }
}

// A round cup wider than the face's bounding box in every zone: no design exists, and the
// result says why (the diameter 2 (r + m) = 0.12 m exceeds the box's 0.1 m side).
TEST(FixedGripper, ProvenNoneWhenNoCupFits) {
  const Face face = Rectangle(0, 0.1, 0, 0.1);
  FixedGripper g;
  g.zone_names = {"only"};
  g.cups = {Round(0.06, 0, 0, 0)};
  const std::vector<LoadCase> loads = {Case("pull", {0, 0, -1, 0, 0, 0})};
  const FixedGripperResult res =
      PlaceFixedGripper(face, g, kPatm, loads, HoldCriteria{}, Eigen::Vector3d(0.05, 0.05, 0), {});
  EXPECT_EQ(res.status, FixedGripperStatus::kProvenNone);
  EXPECT_FALSE(res.has_design);
  EXPECT_NE(res.message.find("wider than the face's bounding box (100 mm)"), std::string::npos)
      << res.message;
}

}  // namespace
}  // namespace holdfast
