// A lost cup (model/cup_loss.h): the losses of two round cups under a pull-off force against
// the closed forms of the linear lip pressure; each loss against the gripper of the cups left
// built and evaluated on its own; one cup has nothing left to lose.
#include "holdfast/model/cup_loss.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPatm = 100000.0;

Cup Round(double radius, const Eigen::Vector2d& centre, const char* name) {
  return Cup(Lip::Circle(radius, centre), 1.0, name);
}

LoadCase PullOff(double force) {
  LoadCase load;
  load.name = "pull";
  load.wrench.force = Eigen::Vector3d(0.0, 0.0, -force);  // away from the gripper
  load.wrench.torque = Eigen::Vector3d::Zero();
  return load;
}

// Two cups of radius r at (+-d, 0) and a force F pulling the part off at O.
// Both cups: by symmetry the pressure is uniform, F_V(vl) = 2 vl p_atm pi r^2 balances
// F + 2 pi r p0 per cup pair, and the lip lifts at p0 = 0: vl_min = F / (2 p_atm pi r^2).
// One cup left at (d, 0): p = p0 + a (x - d) on its lip; the force balance gives
// 2 pi r p0 = vl p_atm pi r^2 - F and the moment about the cup's centre a pi r^3 = F d
// (the pull at O is d from it), so p_min = p0 - |a| r = 0 at
// vl_min = F (1 + 2 d / r) / (p_atm pi r^2).
TEST(CupLossTest, TwoRoundCupsMatchTheClosedForms) {
  const double r = 0.02, d = 0.1, force = 50.0;
  const std::vector<Cup> cups{Round(r, {-d, 0.0}, "left"), Round(r, {d, 0.0}, "right")};
  const std::vector<LoadCase> loads{PullOff(force)};
  HoldCriteria hold;
  hold.vacuum_level = 0.9;
  hold.redundancy = 1;
  const Gripper both(cups, kPatm);
  const WorstCase full = FindWorst(EvaluateCases(both, loads, hold));
  const double area = kPi * r * r;
  EXPECT_NEAR(full.vl_min, force / (2.0 * kPatm * area), 1e-9);

  const std::vector<LossResult> losses = EvaluateLosses(cups, kPatm, loads, hold);
  ASSERT_EQ(losses.size(), 2U);
  const double one_cup = force * (1.0 + 2.0 * d / r) / (kPatm * area);
  for (const LossResult& l : losses) {
    ASSERT_FALSE(l.degenerate) << l.message;
    EXPECT_NEAR(l.worst.vl_min, one_cup, 1e-9 * one_cup) << l.loss.name;
    EXPECT_EQ(l.holds(), one_cup <= hold.vacuum_level) << l.loss.name;
  }
  EXPECT_EQ(losses[0].loss.lost, std::vector<int>{0});
  EXPECT_EQ(losses[0].loss.name, "cup 0 'left'");
  EXPECT_EQ(losses[1].loss.name, "cup 1 'right'");
}

// Three unequal cups and a tilted load: each loss equals the gripper of the two cups left,
// built by hand and evaluated directly; the worst loss is the one that needs the most vacuum.
TEST(CupLossTest, EachLossIsTheGripperOfTheCupsLeft) {
  const std::vector<Cup> cups{Round(0.02, {-0.1, 0.0}, "a"), Round(0.025, {0.1, 0.02}, "b"),
                              Round(0.015, {0.0, 0.12}, "c")};
  LoadCase load;
  load.name = "tilted";
  load.wrench.force = Eigen::Vector3d(8.0, -3.0, -40.0);
  load.wrench.torque = Eigen::Vector3d(1.5, -0.8, 0.2);
  const std::vector<LoadCase> loads{load};
  HoldCriteria hold;
  hold.vacuum_level = 0.7;
  hold.friction = 0.5;
  hold.redundancy = 1;
  const std::vector<LossResult> losses = EvaluateLosses(cups, kPatm, loads, hold);
  ASSERT_EQ(losses.size(), 3U);
  int worst = -1;
  double most = -1.0;
  for (int lost = 0; lost < 3; ++lost) {
    std::vector<Cup> left;
    for (int i = 0; i < 3; ++i) {
      if (i != lost) {
        left.push_back(cups[i]);
      }
    }
    const WorstCase direct = FindWorst(EvaluateCases(Gripper(left, kPatm), loads, hold));
    const LossResult& l = losses[lost];
    EXPECT_DOUBLE_EQ(l.worst.vl_min, direct.vl_min);
    EXPECT_DOUBLE_EQ(l.worst.vl_required, direct.vl_required);
    if (direct.vl_required > most) {
      most = direct.vl_required;
      worst = lost;
    }
  }
  EXPECT_EQ(WorstLoss(losses), worst);
}

TEST(CupLossTest, OneCupLeavesNothingToLose) {
  const std::vector<Cup> cups{Round(0.02, {0.0, 0.0}, "only")};
  HoldCriteria hold;
  hold.redundancy = 1;
  const std::vector<LossResult> losses = EvaluateLosses(cups, kPatm, {PullOff(1.0)}, hold);
  ASSERT_EQ(losses.size(), 1U);
  EXPECT_TRUE(losses[0].degenerate);
  EXPECT_FALSE(losses[0].holds());
  EXPECT_EQ(losses[0].message, "no cup is left");
  EXPECT_EQ(WorstLoss(losses), 0);
}

// Cups on one named circuit are lost together: three cups, two of them on circuit "B". The
// loss of circuit B leaves cup 0 alone, which equals the one-cup gripper evaluated directly.
TEST(CupLossTest, ACircuitIsLostWhole) {
  std::vector<Cup> cups{Round(0.02, {-0.1, 0.0}, "a"), Round(0.02, {0.1, 0.0}, "b"),
                        Round(0.02, {0.0, 0.1}, "c")};
  cups[1].circuit = "B";
  cups[2].circuit = "B";
  const std::vector<CupLoss> losses = CupLosses(cups);
  ASSERT_EQ(losses.size(), 2U);
  EXPECT_EQ(losses[0].lost, std::vector<int>{0});
  EXPECT_EQ(losses[0].name, "cup 0 'a'");
  EXPECT_EQ(losses[1].lost, (std::vector<int>{1, 2}));
  EXPECT_EQ(losses[1].name, "circuit 'B' (cups 1, 2)");
  HoldCriteria hold;
  hold.redundancy = 1;
  const std::vector<LoadCase> loads{PullOff(20.0)};
  const std::vector<LossResult> results = EvaluateLosses(cups, kPatm, loads, hold);
  ASSERT_EQ(results.size(), 2U);
  const WorstCase alone = FindWorst(EvaluateCases(Gripper({cups[0]}, kPatm), loads, hold));
  EXPECT_DOUBLE_EQ(results[1].worst.vl_min, alone.vl_min);
  // One circuit holding every cup: its loss leaves nothing.
  for (Cup& c : cups) {
    c.circuit = "all";
  }
  const std::vector<LossResult> all = EvaluateLosses(cups, kPatm, loads, hold);
  ASSERT_EQ(all.size(), 1U);
  EXPECT_TRUE(all[0].degenerate);
  EXPECT_EQ(all[0].loss.name, "circuit 'all' (cups 0, 1, 2)");
}

TEST(CupLossTest, RedundancyIsZeroOrOne) {
  HoldCriteria hold;
  std::string why;
  hold.redundancy = 2;
  EXPECT_FALSE(hold.IsValid(&why));
  EXPECT_EQ(why, "safety.redundancy must be 0 or 1");
  hold.redundancy = 1;
  EXPECT_TRUE(hold.IsValid(&why));
}

}  // namespace
}  // namespace holdfast
