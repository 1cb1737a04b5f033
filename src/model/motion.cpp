#include "holdfast/model/motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "text/enum_names.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

// Written as the pose code always has, x pi / 180, so that angles give the same bits.
double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

}  // namespace

constexpr std::array<text::EnumName<Frame>, 2> kFrameNames{{
    {Frame::kWorld, "world"},
    {Frame::kGripper, "gripper"},
}};

std::string_view ToString(Frame frame) { return text::NameOf(kFrameNames, frame); }

Frame FrameFromString(std::string_view name) { return text::ValueOf(kFrameNames, name, "frame"); }

Eigen::Matrix3d RollPitchYawRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool IsRotation(const Eigen::Matrix3d& m, double tol, std::string* why) {
  if (!m.allFinite()) {
    if (why) {
      *why = "has a non-finite entry";
    }
    return false;
  }
  const double orthogonality =
      (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality <= tol)) {
    if (why) {
      // Appended piece by piece: GCC 12 raises a false -Wrestrict on a + chain (bug 105329).
      *why = "is not orthonormal: max |M^T M - I| = ";
      *why += text::Significant(orthogonality, 3);
      *why += " (at most ";
      *why += text::Significant(tol, 3);
      *why += ')';
    }
    return false;
  }
  const double det = m.determinant();
  if (!(std::abs(det - 1.0) <= tol)) {
    if (why) {
      *why = "has determinant ";
      *why += text::Significant(det, 3);
      *why += ", not +1";
    }
    return false;
  }
  return true;
}

Eigen::Matrix3d Orientation::Rotation() const {
  switch (form) {
    case Form::kAxisAngle:
      return AxisAngleRotation(axis, Radians(angle_deg));
    case Form::kRollPitchYaw:
      return RollPitchYawRotation(Radians(rpy_deg.x()), Radians(rpy_deg.y()), Radians(rpy_deg.z()));
    case Form::kMatrix:
      return matrix;
  }
  return Eigen::Matrix3d::Identity();  // unreachable: every Form is listed
}

namespace {

// omega and alpha in gripper axes.
std::pair<Eigen::Vector3d, Eigen::Vector3d> AngularInGripperAxes(const Motion& motion,
                                                                 const Eigen::Matrix3d& r) {
  if (motion.angular_frame == Frame::kGripper) {
    return {motion.omega, motion.alpha};
  }
  // The angular acceleration is the same vector in both frames (d/dt differs by
  // omega x omega = 0), so both turn with R^T.
  return {r.transpose() * motion.omega, r.transpose() * motion.alpha};
}

// The part of a_G (gripper axes) not already counted in the world-axes acceleration.
Eigen::Vector3d GripperAxesAcceleration(const PartProperties& part, const Motion& motion,
                                        const Eigen::Vector3d& omega,
                                        const Eigen::Vector3d& alpha) {
  Eigen::Vector3d a =
      motion.acceleration_frame == Frame::kGripper ? motion.acceleration : Eigen::Vector3d::Zero();
  if (motion.rotation_center) {
    const Eigen::Vector3d d = part.com - *motion.rotation_center;
    a += alpha.cross(d) + omega.cross(omega.cross(d));
  }
  return a;
}

}  // namespace

Eigen::Vector3d CenterOfMassAcceleration(const PartProperties& part, const Motion& motion) {
  const Eigen::Matrix3d r = motion.orientation.Rotation();
  const auto [omega, alpha] = AngularInGripperAxes(motion, r);
  Eigen::Vector3d a = GripperAxesAcceleration(part, motion, omega, alpha);
  if (motion.acceleration_frame == Frame::kWorld) {
    a += r.transpose() * motion.acceleration;
  }
  return a;
}

Wrench MotionWrench(const PartProperties& part, const Motion& motion,
                    const Eigen::Vector3d& g_world) {
  const Eigen::Matrix3d r = motion.orientation.Rotation();
  const auto [omega, alpha] = AngularInGripperAxes(motion, r);
  // Weight and the world-axes acceleration exactly as GravityWrench computes them, so that a
  // pose without rotation gives the very same numbers.
  Wrench w = GravityWrench(
      part.mass, part.com, r, g_world,
      motion.acceleration_frame == Frame::kWorld ? motion.acceleration : Eigen::Vector3d::Zero());
  const Eigen::Vector3d a_gripper = GripperAxesAcceleration(part, motion, omega, alpha);
  if (!a_gripper.isZero(0.0)) {
    w.force -= part.mass * a_gripper;
    w.torque = part.com.cross(w.force);
  }
  // Euler's equation at G in body (gripper) axes, where I_G is constant.
  w.torque -= part.inertia * alpha + omega.cross(part.inertia * omega);
  return w;
}

bool TrapezoidalProfile::IsValid(std::string* why) const {
  auto fail = [why](const std::string& text) {
    if (why) {
      *why = text;
    }
    return false;
  };
  if (!(std::isfinite(distance) && distance > 0.0)) {
    return fail("distance must be a positive finite number, m");
  }
  if (!(std::isfinite(v_max) && v_max > 0.0)) {
    return fail("v_max must be a positive finite number, m/s");
  }
  if (!(std::isfinite(a_max) && a_max > 0.0)) {
    return fail("a_max must be a positive finite number, m/s^2");
  }
  if (!std::isfinite(Duration()) || !std::isfinite(PeakSpeed()) || !(PeakSpeed() > 0.0)) {
    return fail("the move's duration or peak speed is not finite");
  }
  return true;
}

double TrapezoidalProfile::PeakSpeed() const {
  // Triangular when accelerating to v_max and back takes more than the distance:
  // v_max^2 / a_max >= distance.
  return v_max * v_max >= a_max * distance ? std::sqrt(a_max * distance) : v_max;
}

double TrapezoidalProfile::AccelerationEnd() const { return PeakSpeed() / a_max; }

double TrapezoidalProfile::CruiseEnd() const {
  const double v = PeakSpeed();
  if (v < v_max) {
    return AccelerationEnd();
  }
  // Cruise covers what the two ramps (v^2 / (2 a) each) leave.
  return AccelerationEnd() + std::max(0.0, distance - v * v / a_max) / v;
}

double TrapezoidalProfile::Duration() const { return CruiseEnd() + AccelerationEnd(); }

ProfileSample SampleProfile(const TrapezoidalProfile& profile, double t) {
  const double a = profile.a_max;
  const double t1 = profile.AccelerationEnd();
  const double t2 = profile.CruiseEnd();
  const double duration = profile.Duration();
  const double v = profile.PeakSpeed();
  ProfileSample s;
  s.t = std::clamp(t, 0.0, duration);
  if (s.t < t1) {
    s.acceleration = a;
    s.speed = a * s.t;
    s.position = 0.5 * a * s.t * s.t;
  } else if (t2 > t1 && s.t <= t2) {
    s.acceleration = 0.0;
    s.speed = v;
    s.position = 0.5 * v * t1 + v * (s.t - t1);
  } else {
    // Measured from the end, so that the last sample is exactly at rest at `distance`.
    const double left = duration - s.t;
    s.acceleration = -a;
    s.speed = a * left;
    s.position = profile.distance - 0.5 * a * left * left;
  }
  return s;
}

std::vector<ProfileSample> SampleProfileEvenly(const TrapezoidalProfile& profile, int count) {
  std::string why;
  if (!profile.IsValid(&why)) {
    throw std::invalid_argument("trapezoidal profile: " + why);
  }
  if (count < 2) {
    throw std::invalid_argument("a sampled move needs at least 2 samples");
  }
  const double duration = profile.Duration();
  std::vector<ProfileSample> out;
  out.reserve(count);
  for (int i = 0; i < count; ++i) {
    // The last time exactly the duration: the end of the move, at rest.
    const double t = i == count - 1 ? duration : duration * i / (count - 1);
    out.push_back(SampleProfile(profile, t));
  }
  return out;
}

}  // namespace holdfast
