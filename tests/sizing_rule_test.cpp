// The catalogue sizing rules beside the model, against closed forms for one round cup centred
// at O: p = p0 + a x on a circle of radius r (int dl = 2 pi r, int x^2 dl = pi r^3), so under a
// pull W through the axis and a moment Ty the lips stay pressed while
//   F_V >= W + 2 |Ty| / r,   i.e.   vl_min = (W + 2 |Ty| / r) / (p_atm pi r^2).
#include "holdfast/model/sizing_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPatm = 100000.0;
constexpr double kR = 0.05;  // m

LoadCase Pull(const std::string& name, double w, double x_g) {
  // Weight W at G = (x_g, 0, -0.1) with the face horizontal: F = (0, 0, -W), T = r_G x F.
  LoadCase c;
  c.name = name;
  c.wrench.force = Eigen::Vector3d(0, 0, -w);
  c.wrench.torque = Eigen::Vector3d(0.0, x_g * w, 0.0);
  return c;
}

double ClosedFormVlMin(double w, double ty) {
  return (w + 2.0 * std::abs(ty) / kR) / (kPatm * kPi * kR * kR);
}

TEST(SizingRuleTest, CentredLiftTheRuleAndTheModelAgree) {
  const Gripper g({Cup(Lip::Circle(kR, {0, 0}))}, kPatm);
  const double w = 200.0;
  const std::vector<LoadCase> loads = {Pull("lift", w, 0.0)};
  HoldCriteria hold;
  hold.vacuum_level = 0.6;
  const EvaluateOptions opt;
  const auto results = EvaluateCases(g, loads, hold, opt);
  const SizingComparison s = CompareSizingRules(g, loads, results, hold, opt);
  EXPECT_DOUBLE_EQ(s.load_force, w);
  EXPECT_NEAR(s.vacuum_force, 0.6 * kPatm * kPi * kR * kR, 1e-9);
  EXPECT_NEAR(s.vl_model_nominal, ClosedFormVlMin(w, 0.0), 1e-12);
  ASSERT_EQ(s.rules.size(), 2u);  // no friction: horizontal rules only
  for (const auto& r : s.rules) {
    EXPECT_EQ(r.rule, "horizontal");
    EXPECT_NEAR(r.holding_force, w * r.safety, 1e-12);
    EXPECT_NEAR(r.vl_rule, w * r.safety / (kPatm * kPi * kR * kR), 1e-12);
    EXPECT_EQ(r.rule_holds, s.vacuum_force >= w * r.safety);
    EXPECT_TRUE(r.model_holds);  // S >= 1 covers a pull through the axis
  }
}

TEST(SizingRuleTest, OffsetCentreOfMassTheRuleLetsThePartDrop) {
  // G 0.1 m off the axis: Ty = 0.1 W, and the model needs (1 + 2 * 0.1 / 0.05) = 5 times the
  // vacuum of the pull alone: the rule's S = 2 falls short.
  const Gripper g({Cup(Lip::Circle(kR, {0, 0}))}, kPatm);
  const double w = 100.0;
  const std::vector<LoadCase> loads = {Pull("centred", w, 0.0), Pull("offset", w, 0.1)};
  HoldCriteria hold;
  hold.vacuum_level = 0.9;
  hold.safety_detach = 1.5;
  const EvaluateOptions opt;
  const auto results = EvaluateCases(g, loads, hold, opt);
  const SizingComparison s = CompareSizingRules(g, loads, results, hold, opt);
  const double nominal = ClosedFormVlMin(w, 0.1 * w);
  EXPECT_NEAR(nominal, 5.0 * ClosedFormVlMin(w, 0.0), 1e-15);
  EXPECT_NEAR(s.vl_model_nominal, nominal, 1e-12);
  EXPECT_EQ(s.nominal_case, "offset");
  EXPECT_NEAR(s.vl_model_required, 1.5 * nominal, 1e-12);
  for (const auto& r : s.rules) {
    EXPECT_FALSE(r.model_holds) << r.safety;
    EXPECT_EQ(r.model_case, "offset");
    EXPECT_EQ(r.model_governs, "detach");
  }
}

TEST(SizingRuleTest, VerticalRuleDividesByFriction) {
  // Face vertical: the weight W along -Y, G on the cup axis 0.1 m out: F = (0, -W, 0),
  // T = r_G x F = (-0.1 W, 0, 0). The moment tilts the pressure along y, parallel to the load,
  // so the incipient motion is a translation and eq. 8 holds: f = W / (total line load) with
  // the total line load = F_V (Fz = 0).
  const Gripper g({Cup(Lip::Circle(kR, {0, 0}))}, kPatm);
  const double w = 50.0, mu = 0.5;
  LoadCase c;
  c.name = "vertical";
  c.wrench.force = Eigen::Vector3d(0, -w, 0);
  c.wrench.torque = Eigen::Vector3d(0, 0, -0.1).cross(c.wrench.force);
  HoldCriteria hold;
  hold.vacuum_level = 0.7;
  hold.friction = mu;
  const EvaluateOptions opt;
  const auto results = EvaluateCases(g, {c}, hold, opt);
  const SizingComparison s = CompareSizingRules(g, {c}, results, hold, opt);
  ASSERT_EQ(s.rules.size(), 4u);
  EXPECT_EQ(s.rules[2].rule, "vertical");
  EXPECT_NEAR(s.rules[2].holding_force, w * 1.5 / mu, 1e-12);
  // The nominal need: the larger of vl_min and the level where eq. 8 gives f = mu.
  const double vl_slip_eq8 = (w / mu) / (kPatm * kPi * kR * kR);
  EXPECT_NEAR(s.vl_model_nominal, std::max(vl_slip_eq8, results[0].detachment.vl_min), 1e-9);
}

}  // namespace
}  // namespace holdfast
