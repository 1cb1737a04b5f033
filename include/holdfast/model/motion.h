#pragma once
/// @file
/// The part in motion: the gripper's orientation in three forms, the d'Alembert load of a rigid
/// part rigidly held by the gripper, and the trapezoidal velocity profile of a straight move.
///
/// docs/model.md "Frames and signs": the load on the part is everything but the cups, reduced to
/// the gripper origin O in gripper axes: weight and, in motion, -m a_G and -(I_G alpha + omega x
/// I_G omega) at G.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "holdfast/model/wrench.h"

namespace holdfast {

/// Mass properties of the part (docs/model.md "Frames and signs").
struct PartProperties {
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass G, m, gripper frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< I_G about G, kg m^2, gripper axes
};

/// The axes a vector of the motion is expressed in.
enum class Frame {
  kWorld,    ///< world axes, gravity (0, 0, -g)
  kGripper,  ///< gripper axes (X, Y in the face, Z out of the part)
};

/// "world", "gripper".
std::string_view ToString(Frame frame);
/// Inverse of ToString. Throws std::invalid_argument listing the valid names.
Frame FrameFromString(std::string_view name);

/// R = Rz(yaw) Ry(pitch) Rx(roll), angles in rad, gripper frame to world: roll about the world
/// X first, then pitch about the world Y, then yaw about the world Z (equivalently intrinsic
/// z-y'-x'' yaw, pitch, roll, the aerospace convention).
Eigen::Matrix3d RollPitchYawRotation(double roll, double pitch, double yaw);

/// Whether `m` is a rotation: max |(M^T M - I)_ij| <= tol and |det M - 1| <= tol. On failure
/// `why` (if given) says which test failed and by how much.
bool IsRotation(const Eigen::Matrix3d& m, double tol = 1e-6, std::string* why = nullptr);

/// The gripper's orientation in the world (gripper frame to world) in one of three forms. At
/// the identity the gripper's Z is up (the paper's start position).
struct Orientation {
  enum class Form {
    kAxisAngle,     ///< `angle_deg` about `axis`
    kRollPitchYaw,  ///< `rpy_deg`, RollPitchYawRotation
    kMatrix,        ///< `matrix` as given
  };
  Form form = Form::kAxisAngle;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();       ///< unit axis (gripper frame at rest)
  double angle_deg = 0.0;                                ///< about `axis`, deg
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();     ///< (roll, pitch, yaw), deg
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< a rotation (IsRotation)

  /// R, gripper frame to world, from the form in use.
  [[nodiscard]] Eigen::Matrix3d Rotation() const;
};

/// The state of motion of the part, rigidly held by the gripper, at one instant.
struct Motion {
  Orientation orientation;  ///< R, gripper frame to world
  /// a_G, m/s^2 (the acceleration of the rotation centre C instead when `rotation_center` is
  /// given). Without a rotation centre it is a_G exactly as given: the centripetal
  /// omega x (omega x r) and Euler alpha x r accelerations of G are the caller's to include.
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Frame acceleration_frame = Frame::kWorld;         ///< axes of `acceleration`
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  ///< angular velocity of the part, rad/s
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();  ///< angular acceleration, rad/s^2
  Frame angular_frame = Frame::kWorld;              ///< axes of `omega` and `alpha`
  /// A point C of the gripper (m, gripper frame) whose acceleration is `acceleration`, e.g. a
  /// fixed pivot (acceleration zero) or the robot flange. Then
  /// a_G = a_C + alpha x (r_G - C) + omega x (omega x (r_G - C)).
  std::optional<Eigen::Vector3d> rotation_center;
};

/// a_G in gripper axes, m/s^2 (Motion::acceleration, with the rotation-centre terms if any).
Eigen::Vector3d CenterOfMassAcceleration(const PartProperties& part, const Motion& motion);

/// The load on the part at O in gripper axes (N, N m), with R = motion.orientation.Rotation(),
/// omega and alpha in gripper axes, g_world the gravity (m/s^2, world axes):
///   F = m (R^T g_world - a_G),  T = r_G x F - (I_G alpha + omega x (I_G omega)).
/// At rest it is GravityWrench.
Wrench MotionWrench(const PartProperties& part, const Motion& motion,
                    const Eigen::Vector3d& g_world);

/// A point-to-point move along a line, at rest at both ends: constant acceleration `a_max`,
/// cruise at `v_max`, constant deceleration `a_max` (trapezoidal); when the distance is too
/// short to reach `v_max` there is no cruise and the peak speed is sqrt(a_max distance)
/// (triangular).
struct TrapezoidalProfile {
  double distance = 0.0;  ///< > 0, m
  double v_max = 1.0;     ///< > 0, m/s
  double a_max = 1.0;     ///< > 0, m/s^2

  /// Finite and positive fields, and a finite duration; else `why` names the field.
  [[nodiscard]] bool IsValid(std::string* why = nullptr) const;
  /// End of the acceleration phase, s.
  [[nodiscard]] double AccelerationEnd() const;
  /// End of the cruise, s (== AccelerationEnd() when triangular).
  [[nodiscard]] double CruiseEnd() const;
  /// Total time of the move, s.
  [[nodiscard]] double Duration() const;
  /// Peak speed, m/s: v_max, or sqrt(a_max distance) when triangular.
  [[nodiscard]] double PeakSpeed() const;
};

/// The move at one time.
struct ProfileSample {
  double t = 0.0;             ///< s, in [0, Duration()]
  double position = 0.0;      ///< distance covered, m
  double speed = 0.0;         ///< m/s
  double acceleration = 0.0;  ///< along the direction of travel, m/s^2
};

/// The profile at time t (clamped to [0, Duration()]). Phases: acceleration +a_max for
/// t < AccelerationEnd(), cruise (0) for AccelerationEnd() <= t <= CruiseEnd() when there is a
/// cruise, deceleration -a_max after (from the peak on when triangular). So t = 0 is
/// accelerating and t = Duration() decelerating.
ProfileSample SampleProfile(const TrapezoidalProfile& profile, double t);

/// `count` >= 2 samples at the evenly spaced times t_i = Duration() i / (count - 1), from the
/// start to the end of the move inclusive. Throws std::invalid_argument if the profile is not
/// valid or count < 2.
std::vector<ProfileSample> SampleProfileEvenly(const TrapezoidalProfile& profile, int count);

}  // namespace holdfast
