// The part in motion (motion.h) and the load cases built from it (load_case.h), against hand
// computations: the static wrench, -m a_G, Euler's equation for a non-diagonal inertia, the
// three orientation forms, and the trapezoidal profile's phases.
#include "holdfast/model/motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "holdfast/model/load_case.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;
const Eigen::Vector3d kGravity(0, 0, -kG);

// The numbers below are sums and products of a few terms of order 1 to 20: 1e-12 leaves room
// for their rounding only.
constexpr double kTol = 1e-12;

void ExpectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(actual[k], expected[k], tol)
        << "component " << k << ": " << actual.transpose() << " vs " << expected.transpose();
}

void ExpectMatrixNear(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& expected, double tol) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tol) << actual << "\nvs\n" << expected;
}

PartProperties Part() {
  PartProperties p;
  p.mass = 2.0;
  p.com = Eigen::Vector3d(0.05, -0.02, -0.1);
  // Non-diagonal, symmetric, positive definite (kg m^2).
  p.inertia << 2.0, 0.3, -0.2,  //
      0.3, 3.0, 0.1,            //
      -0.2, 0.1, 4.0;
  return p;
}

Orientation AxisAngle(const Eigen::Vector3d& axis, double deg) {
  Orientation o;
  o.axis = axis.normalized();
  o.angle_deg = deg;
  return o;
}

// omega = (0, 0, 2) rad/s and alpha = (0, 0, 3) rad/s^2 about the cup axis, in world axes.
Motion SpinAboutZ() {
  Motion m;
  m.omega = Eigen::Vector3d(0, 0, 2);
  m.alpha = Eigen::Vector3d(0, 0, 3);
  return m;
}

// Rx, Ry, Rz written out element by element, independent of Eigen's AngleAxis.
Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

TEST(MotionTest, HangingStillGivesTheStaticWrench) {
  // Z up, at rest: F = (0, 0, -m g) = (0, 0, -19.62) N at G and T = r_G x F:
  // (y_G Fz, -x_G Fz, 0) = (0.3924, 0.981, 0) N m. The inertia plays no part at rest.
  const PartProperties part = Part();
  const Wrench w = MotionWrench(part, Motion{}, kGravity);
  ExpectVectorNear(w.force, {0, 0, -19.62}, kTol);
  ExpectVectorNear(w.torque, {0.3924, 0.981, 0}, kTol);
  // The same bits as the pose code of old (GravityWrench) in any pose.
  Motion tilted;
  tilted.orientation = AxisAngle({1, 0, 0}, 37);
  const Wrench g =
      GravityWrench(part.mass, part.com, AxisAngleRotation({1, 0, 0}, 37 * kPi / 180), kGravity);
  const Wrench m = MotionWrench(part, tilted, kGravity);
  EXPECT_EQ(m.ToArray(), g.ToArray());
}

TEST(MotionTest, LinearAccelerationAddsMinusMaAtG) {
  // Turned 90 deg about X: the gripper's Y is the world's up, so R^T (0, 0, -g) = (0, -g, 0).
  PartProperties part = Part();
  Motion m;
  m.orientation = AxisAngle({1, 0, 0}, 90);
  // 5 m/s^2 up in world axes is +5 along the gripper's Y: F = m ((0, -g, 0) - (0, 5, 0)).
  m.acceleration = Eigen::Vector3d(0, 0, 5);
  Wrench w = MotionWrench(part, m, kGravity);
  ExpectVectorNear(w.force, {0, -2.0 * (kG + 5.0), 0}, kTol);
  ExpectVectorNear(w.torque, part.com.cross(w.force), kTol);
  // The same numbers in gripper axes: (0, 0, 5) there is along the gripper's Z, out of the part:
  // F = m ((0, -g, 0) - (0, 0, 5)).
  m.acceleration_frame = Frame::kGripper;
  w = MotionWrench(part, m, kGravity);
  ExpectVectorNear(w.force, {0, -2.0 * kG, -10.0}, kTol);
  ExpectVectorNear(w.torque, part.com.cross(w.force), kTol);
  ExpectVectorNear(CenterOfMassAcceleration(part, m), {0, 0, 5}, kTol);
  // Free fall: nothing acts but the cups.
  Motion falling;
  falling.acceleration = kGravity;
  EXPECT_LE(MotionWrench(part, falling, kGravity).force.norm(), kTol);
}

TEST(MotionTest, SpinAboutTheCupAxisAddsEulerAndGyroscopicTerms) {
  // G on the cup axis, omega = (0, 0, 2) rad/s, alpha = (0, 0, 3) rad/s^2, I as in Part():
  // I alpha = 3 (-0.2, 0.1, 4) = (-0.6, 0.3, 12); I omega = 2 (-0.2, 0.1, 4) = (-0.4, 0.2, 8);
  // omega x I omega = (0, 0, 2) x (-0.4, 0.2, 8) = (-0.4, -0.8, 0);
  // T = r_G x F - (I alpha + omega x I omega) = 0 - (-1.0, -0.5, 12) = (1.0, 0.5, -12) N m.
  // a_G is what is given (zero: G is on the axis), so F is the weight.
  PartProperties part = Part();
  part.com = Eigen::Vector3d(0, 0, -0.1);
  Wrench w = MotionWrench(part, SpinAboutZ(), kGravity);
  ExpectVectorNear(w.force, {0, 0, -19.62}, kTol);
  ExpectVectorNear(w.torque, {1.0, 0.5, -12.0}, kTol);

  // The same spin seen from the world with the gripper turned 90 deg about X: the gripper's Z
  // is the world's -Y, so omega = (0, -2, 0) and alpha = (0, -3, 0) in world axes.
  Motion turned;
  turned.orientation = AxisAngle({1, 0, 0}, 90);
  turned.omega = Eigen::Vector3d(0, -2, 0);
  turned.alpha = Eigen::Vector3d(0, -3, 0);
  w = MotionWrench(part, turned, kGravity);
  ExpectVectorNear(w.force, {0, -19.62, 0}, kTol);
  ExpectVectorNear(w.torque - part.com.cross(w.force), {1.0, 0.5, -12.0}, kTol);
  // And the same spin given directly in gripper axes.
  Motion spin = SpinAboutZ();
  spin.orientation = turned.orientation;
  spin.angular_frame = Frame::kGripper;
  w = MotionWrench(part, spin, kGravity);
  ExpectVectorNear(w.torque - part.com.cross(w.force), {1.0, 0.5, -12.0}, kTol);
}

TEST(MotionTest, RotationCentreGivesCentripetalAndTangentialAcceleration) {
  // G = (0.1, 0, -0.1) turning about a fixed pivot at O with omega = (0, 0, 2), alpha = (0, 0, 3):
  // d = G - C = (0.1, 0, -0.1); alpha x d = (0, 0.3, 0); omega x (omega x d) = -4 (0.1, 0, 0);
  // a_G = (-0.4, 0.3, 0), so F = m (R^T g - a_G) = (0.8, -0.6, -19.62) N.
  PartProperties part = Part();
  part.com = Eigen::Vector3d(0.1, 0, -0.1);
  Motion m = SpinAboutZ();
  m.rotation_center = Eigen::Vector3d::Zero();
  ExpectVectorNear(CenterOfMassAcceleration(part, m), {-0.4, 0.3, 0}, kTol);
  const Wrench w = MotionWrench(part, m, kGravity);
  ExpectVectorNear(w.force, {0.8, -0.6, -19.62}, kTol);
  // I omega = (-0.4, 0.2, 8), omega x I omega = (-0.4, -0.8, 0), I alpha = (-0.6, 0.3, 12).
  ExpectVectorNear(w.torque, part.com.cross(w.force) - Eigen::Vector3d(-1.0, -0.5, 12.0), kTol);
  // A pivot at G itself: no acceleration of G.
  m.rotation_center = part.com;
  ExpectVectorNear(CenterOfMassAcceleration(part, m), {0, 0, 0}, kTol);
}

TEST(MotionTest, RollPitchYawAxisAngleAndMatrixAgree) {
  // Roll 90 then yaw 90: Rz(90) Rx(90) = [[0, 0, 1], [1, 0, 0], [0, 1, 0]], the cyclic
  // permutation x -> y -> z, which is 120 deg about (1, 1, 1).
  Eigen::Matrix3d cyclic;
  cyclic << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  Orientation rpy;
  rpy.form = Orientation::Form::kRollPitchYaw;
  rpy.rpy_deg = Eigen::Vector3d(90, 0, 90);
  Orientation matrix;
  matrix.form = Orientation::Form::kMatrix;
  matrix.matrix = cyclic;
  const Orientation axis_angle = AxisAngle({1, 1, 1}, 120);
  ExpectMatrixNear(rpy.Rotation(), cyclic, 1e-15);
  ExpectMatrixNear(axis_angle.Rotation(), cyclic, 1e-15);
  // The loads agree too.
  const PartProperties part = Part();
  for (const Orientation& o : {rpy, matrix, axis_angle}) {
    Motion m;
    m.orientation = o;
    m.omega = Eigen::Vector3d(0.5, -1, 2);
    m.acceleration = Eigen::Vector3d(1, 2, 3);
    Motion ref;
    ref.orientation = matrix;
    ref.omega = m.omega;
    ref.acceleration = m.acceleration;
    const auto a = MotionWrench(part, m, kGravity).ToArray();
    const auto b = MotionWrench(part, ref, kGravity).ToArray();
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(a[k], b[k], 1e-13);
  }
  // A general triple against the elementary rotations written out: R = Rz(y) Ry(p) Rx(r).
  const double r = 0.3, p = -0.7, y = 2.1;
  ExpectMatrixNear(RollPitchYawRotation(r, p, y), Rz(y) * Ry(p) * Rx(r), 1e-15);
}

TEST(MotionTest, IsRotationChecksOrthonormalityAndDeterminant) {
  std::string why;
  EXPECT_TRUE(IsRotation(RollPitchYawRotation(0.1, 0.2, 0.3), 1e-6, &why)) << why;
  Eigen::Matrix3d near = Rx(0.4);
  near(0, 1) += 1e-7;  // within the tolerance
  EXPECT_TRUE(IsRotation(near, 1e-6, &why)) << why;
  EXPECT_FALSE(IsRotation(1.01 * Eigen::Matrix3d::Identity(), 1e-6, &why));
  EXPECT_NE(why.find("not orthonormal"), std::string::npos) << why;
  EXPECT_FALSE(IsRotation(Eigen::Matrix3d(Eigen::Vector3d(1, 1, -1).asDiagonal()), 1e-6, &why));
  EXPECT_NE(why.find("determinant -1"), std::string::npos) << why;
}

TEST(MotionTest, TrapezoidalProfilePhases) {
  // 1 m at v_max 0.5 m/s, a_max 1 m/s^2: ramps of 0.5 s and 0.125 m each, cruise of 0.75 m in
  // 1.5 s; total 2.5 s.
  TrapezoidalProfile p{1.0, 0.5, 1.0};
  ASSERT_TRUE(p.IsValid());
  EXPECT_DOUBLE_EQ(p.PeakSpeed(), 0.5);
  EXPECT_DOUBLE_EQ(p.AccelerationEnd(), 0.5);
  EXPECT_DOUBLE_EQ(p.CruiseEnd(), 2.0);
  EXPECT_DOUBLE_EQ(p.Duration(), 2.5);
  const std::vector<ProfileSample> s = SampleProfileEvenly(p, 11);  // every 0.25 s
  ASSERT_EQ(s.size(), 11u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(s[i].t, 0.25 * i, 1e-15);
    EXPECT_LE(s[i].speed, 0.5);
    EXPECT_GE(s[i].speed, 0.0);
    const double expected_a = s[i].t < 0.5 ? 1.0 : s[i].t <= 2.0 ? 0.0 : -1.0;
    EXPECT_EQ(s[i].acceleration, expected_a);
  }
  // s = a t^2 / 2 in the ramp, 0.125 + 0.5 (t - 0.5) cruising, 1 - a (T - t)^2 / 2 braking.
  EXPECT_NEAR(s[1].position, 0.03125, 1e-15);
  EXPECT_NEAR(s[4].position, 0.375, 1e-15);
  EXPECT_NEAR(s[9].position, 0.96875, 1e-15);
  EXPECT_EQ(s.front().position, 0.0);
  EXPECT_EQ(s.back().position, 1.0);  // the whole distance, exactly
  EXPECT_EQ(s.back().speed, 0.0);
  // Times outside the move are clamped to its ends.
  EXPECT_EQ(SampleProfile(p, -1.0).position, 0.0);
  EXPECT_EQ(SampleProfile(p, 10.0).position, 1.0);
  EXPECT_EQ(SampleProfile(p, 10.0).t, 2.5);
}

TEST(MotionTest, TriangularProfileWhenVmaxIsNotReached) {
  // 1 m at v_max 2 m/s, a_max 1 m/s^2: v_max^2 / a_max = 4 m > 1 m, so the peak speed is
  // sqrt(a d) = 1 m/s at t = 1 s, no cruise, total 2 s.
  TrapezoidalProfile p{1.0, 2.0, 1.0};
  EXPECT_DOUBLE_EQ(p.PeakSpeed(), 1.0);
  EXPECT_DOUBLE_EQ(p.AccelerationEnd(), 1.0);
  EXPECT_DOUBLE_EQ(p.CruiseEnd(), 1.0);
  EXPECT_DOUBLE_EQ(p.Duration(), 2.0);
  const std::vector<ProfileSample> s = SampleProfileEvenly(p, 5);  // every 0.5 s
  const std::vector<double> a = {1, 1, -1, -1, -1};                // the peak starts the braking
  const std::vector<double> v = {0, 0.5, 1, 0.5, 0};
  const std::vector<double> x = {0, 0.125, 0.5, 0.875, 1};
  for (std::size_t i = 0; i < s.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(s[i].acceleration, a[i]);
    EXPECT_NEAR(s[i].speed, v[i], 1e-15);
    EXPECT_NEAR(s[i].position, x[i], 1e-15);
  }
  // The boundary case v_max^2 = a_max d reaches v_max with no cruise.
  TrapezoidalProfile edge{4.0, 2.0, 1.0};
  EXPECT_DOUBLE_EQ(edge.PeakSpeed(), 2.0);
  EXPECT_DOUBLE_EQ(edge.Duration(), 4.0);
}

TEST(MotionTest, ProfileSpeedIntegratesToTheDistance) {
  // An independent check of position against speed: the trapezoid rule on the sampled speed
  // (exact on the linear pieces; O(a dt^2) on the two intervals with a kink) gives the distance.
  for (const TrapezoidalProfile& p :
       {TrapezoidalProfile{0.8, 0.3, 2.5}, TrapezoidalProfile{0.05, 1.0, 4.0}}) {
    const std::vector<ProfileSample> s = SampleProfileEvenly(p, 20001);
    double covered = 0.0;
    double peak = 0.0;
    for (std::size_t i = 1; i < s.size(); ++i) {
      covered += 0.5 * (s[i].speed + s[i - 1].speed) * (s[i].t - s[i - 1].t);
      peak = std::max(peak, s[i].speed);
      // Position never goes back.
      EXPECT_GE(s[i].position, s[i - 1].position);
    }
    const double dt = p.Duration() / 20000;
    EXPECT_NEAR(covered, p.distance, 2 * p.a_max * dt * dt);
    EXPECT_LE(peak, p.v_max);
  }
  EXPECT_FALSE((TrapezoidalProfile{1.0, 0.0, 1.0}).IsValid());
  EXPECT_FALSE((TrapezoidalProfile{0.0, 1.0, 1.0}).IsValid());
  EXPECT_THROW(SampleProfileEvenly(TrapezoidalProfile{1.0, 1.0, 1.0}, 1), std::invalid_argument);
}

TEST(MotionTest, StraightMoveCasesCarryTheProfileAcceleration) {
  // Lifting 1 m straight up (world Z) with the 2.5 s profile above: F_z = -m (g + a(t)).
  const PartProperties part = Part();
  StraightMove move;
  move.from = Eigen::Vector3d(0.2, 0, 0);
  move.to = Eigen::Vector3d(0.2, 0, 1);
  move.v_max = 0.5;
  move.a_max = 1.0;
  move.samples = 11;
  const std::vector<LoadCase> cases = ExpandStraightMove("lift", part, move, kG);
  ASSERT_EQ(cases.size(), 11u);
  EXPECT_EQ(cases[0].name, "lift@t=0");
  EXPECT_EQ(cases[1].name, "lift@t=0.25");
  EXPECT_EQ(cases[2].name, "lift@t=0.5");
  EXPECT_EQ(cases[10].name, "lift@t=2.5");
  for (const LoadCase& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(c.group, "lift");
    EXPECT_EQ(c.parameter_name, "time");
    EXPECT_EQ(c.parameter_unit, "s");
    ASSERT_TRUE(c.parameter.has_value());
    const double a = *c.parameter < 0.5 ? 1.0 : *c.parameter <= 2.0 ? 0.0 : -1.0;
    ExpectVectorNear(c.wrench.force, {0, 0, -2.0 * (kG + a)}, kTol);
  }
  // Along world +X with the gripper turned 90 deg about Y: at the start a_G = (a_max, 0, 0) in
  // the world, F = m R^T (g - a_G) with R = Ry(90 deg) written out.
  move.to = Eigen::Vector3d(1.2, 0, 0);
  move.orientation = AxisAngle({0, 1, 0}, 90);
  const LoadCase start = ExpandStraightMove("side", part, move, kG).front();
  const Eigen::Matrix3d r = Ry(kPi / 2);
  ExpectVectorNear(start.wrench.force, 2.0 * r.transpose() * (kGravity - Eigen::Vector3d(1, 0, 0)),
                   1e-12);
  move.to = move.from;
  EXPECT_THROW(ExpandStraightMove("none", part, move, kG), std::invalid_argument);
}

TEST(MotionTest, StraightMoveNamesStayUniqueAtFineSampling) {
  // 1000 samples over a duration that is no round number: every name distinct.
  StraightMove move;
  move.to = Eigen::Vector3d(0.37, 0.11, 0);
  move.v_max = 0.29;
  move.a_max = 1.7;
  move.samples = 1000;
  std::set<std::string> names;
  for (const LoadCase& c : ExpandStraightMove("m", Part(), move, kG)) names.insert(c.name);
  EXPECT_EQ(names.size(), 1000u);
}

TEST(MotionTest, SweepOfAnAccelerationComponent) {
  // acceleration.z from 0 to 10 m/s^2 in steps of 5, gripper upright: F_z = -m (g + a_z).
  Motion base;
  const std::vector<LoadCase> cases =
      ExpandSweep("lift", Part(), base, SweepParameter::kAccelerationZ, 0, 10, 5, kG);
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[2].name, "lift@10");
  EXPECT_EQ(cases[2].parameter_name, "acceleration.z");
  EXPECT_EQ(cases[2].parameter_unit, "m/s^2");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(cases[i].wrench.force.z(), -2.0 * (kG + 5 * i), kTol);
  // The pose-angle sweep of old is the angle parameter.
  const std::vector<LoadCase> tilt = ExpandSweep("tilt", Part(), PoseSpec{}, 0, 90, 45, kG);
  ASSERT_EQ(tilt.size(), 3u);
  EXPECT_EQ(tilt[1].name, "tilt@45");
  EXPECT_EQ(tilt[1].parameter_name, "angle");
  EXPECT_EQ(tilt[1].parameter_unit, "deg");
  // An orientation angle of another form is misuse.
  Motion rpy;
  rpy.orientation.form = Orientation::Form::kRollPitchYaw;
  EXPECT_THROW(SetParameter(rpy, SweepParameter::kAngle, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(SetParameter(rpy, SweepParameter::kPitch, 30.0));
  EXPECT_EQ(rpy.orientation.rpy_deg, Eigen::Vector3d(0, 30, 0));
  EXPECT_EQ(SweepParameterFromString("omega.y"), SweepParameter::kOmegaY);
  EXPECT_THROW(SweepParameterFromString("jerk"), std::invalid_argument);
}

TEST(MotionTest, WaypointCasesAreNamedByLabelOrIndex) {
  std::vector<Waypoint> waypoints(2);
  waypoints[0].label = "pick";
  waypoints[1].motion.orientation = AxisAngle({1, 0, 0}, 90);
  const std::vector<LoadCase> cases = ExpandWaypoints("cycle", Part(), waypoints, kG);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].name, "cycle@pick");
  EXPECT_EQ(cases[1].name, "cycle@1");
  EXPECT_EQ(cases[1].parameter, 1.0);
  EXPECT_EQ(cases[1].parameter_name, "waypoint");
  EXPECT_EQ(cases[1].parameter_unit, "");
  ExpectVectorNear(cases[1].wrench.force, {0, -2.0 * kG, 0}, kTol);
}

}  // namespace
}  // namespace holdfast
