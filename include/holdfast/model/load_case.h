#pragma once
/// @file
/// Load cases: named wrenches, from a given wrench, a pose or state of motion under gravity, a
/// sweep of any load parameter, or a sampled trajectory (motion.h has the kinematics).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "holdfast/model/motion.h"
#include "holdfast/model/wrench.h"

namespace holdfast {

/// One evaluated load: its name (e.g. "tilt@62"), the wrench, and the sweep value it came from.
struct LoadCase {
  std::string name;
  Wrench wrench;
  /// The group it came from ("tilt" for "tilt@62") and the swept parameter, in
  /// `parameter_unit`; empty for a single case.
  std::string group;
  std::optional<double> parameter;
  /// What `parameter` is, for axis labels: "angle" (the pose angle), "roll", "acceleration.z",
  /// "time" (a straight move), "waypoint" (the waypoint's index), ...; empty for a single case.
  std::string parameter_name;
  /// Unit of `parameter`: "deg", "m/s^2", "rad/s", "rad/s^2", "s", or empty (an index).
  std::string parameter_unit;
};

/// A pose of the gripper: rotation of the gripper frame in the world, with the part's linear
/// acceleration (world frame, m/s^2). The axis-angle special case of Motion.
struct PoseSpec {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit rotation axis (gripper frame at rest)
  double angle_deg = 0.0;                           ///< rotation about `axis`, degrees
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< a_G, m/s^2, world frame

  /// The same as a Motion: axis-angle orientation, acceleration in world axes, no rotation.
  [[nodiscard]] Motion ToMotion() const;
};

/// The load of the part in `motion` (MotionWrench), world gravity (0, 0, -g), g in m/s^2, with
/// the gripper's Z up at the identity orientation (the paper's start position).
LoadCase MakeMotionCase(const std::string& name, const PartProperties& part, const Motion& motion,
                        double g);

/// The pose's load: weight m g and d'Alembert term -m a_G at G (MakeMotionCase of
/// pose.ToMotion()).
LoadCase MakePoseCase(const std::string& name, const PartProperties& part, const PoseSpec& pose,
                      double g);

/// A load parameter a sweep can vary.
enum class SweepParameter {
  kAngle,          ///< Orientation::angle_deg (axis-angle form), deg
  kRoll,           ///< Orientation::rpy_deg.x() (roll-pitch-yaw form), deg
  kPitch,          ///< Orientation::rpy_deg.y(), deg
  kYaw,            ///< Orientation::rpy_deg.z(), deg
  kAccelerationX,  ///< Motion::acceleration components, m/s^2
  kAccelerationY,
  kAccelerationZ,
  kOmegaX,  ///< Motion::omega components, rad/s
  kOmegaY,
  kOmegaZ,
  kAlphaX,  ///< Motion::alpha components, rad/s^2
  kAlphaY,
  kAlphaZ,
};

/// "angle", "roll", "pitch", "yaw", "acceleration.x" .. "acceleration.z", "omega.x" ..
/// "omega.z", "alpha.x" .. "alpha.z".
std::string_view ToString(SweepParameter p);
/// Inverse of ToString. Throws std::invalid_argument listing the valid names.
SweepParameter SweepParameterFromString(std::string_view name);
/// The comma-separated list of every name, for messages.
std::string SweepParameterNames();
/// "deg", "m/s^2", "rad/s" or "rad/s^2".
std::string_view SweepParameterUnit(SweepParameter p);
/// Whether p is an angle of the orientation (kAngle, kRoll, kPitch, kYaw).
bool IsOrientationParameter(SweepParameter p);
/// Whether p is a component of omega or alpha (needs the part's inertia to matter).
bool IsAngularParameter(SweepParameter p);

/// Sets parameter `p` of `motion` to `value` (in SweepParameterUnit(p)). Throws
/// std::invalid_argument if p is an orientation angle of another form than the orientation's
/// (kAngle needs kAxisAngle; kRoll, kPitch, kYaw need kRollPitchYaw).
void SetParameter(Motion& motion, SweepParameter p, double value);

/// A sweep of parameter `p` of `base` from `from` to `to` (inclusive, within 1e-9 of a step) in
/// steps of `step` > 0 (all in SweepParameterUnit(p)); cases are named "NAME@VALUE" with VALUE
/// printed shortest, with group NAME, parameter VALUE, parameter_name ToString(p) and
/// parameter_unit SweepParameterUnit(p). Throws std::invalid_argument on non-finite bounds, a
/// step <= 0 or more than a million steps.
std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const Motion& base, SweepParameter p, double from, double to,
                                  double step, double g);

/// The pose-angle sweep: ExpandSweep of base.ToMotion() over SweepParameter::kAngle, degrees.
std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const PoseSpec& base, double from_deg, double to_deg,
                                  double step_deg, double g);

/// A straight move of the gripper (a translation: the orientation stays fixed) from rest at
/// `from` to rest at `to` with a trapezoidal speed profile (TrapezoidalProfile).
struct StraightMove {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< start, m, world frame
  Eigen::Vector3d to = Eigen::Vector3d::Zero();    ///< end, m, world frame; != from
  double v_max = 1.0;                              ///< > 0, m/s
  double a_max = 1.0;                              ///< > 0, m/s^2
  int samples = 2;                                 ///< >= 2 evenly spaced times, ends included
  Orientation orientation;                         ///< of the gripper during the move

  /// The speed profile over |to - from|.
  [[nodiscard]] TrapezoidalProfile Profile() const;
};

/// One load case per sample of the move (SampleProfileEvenly): the part accelerates along
/// (to - from) / |to - from| in world axes with the profile's acceleration at that time. Cases
/// are named "NAME@t=T" with T in seconds, rounded to the fewest decimals that keep the sampled
/// times apart, and carry parameter t (s), parameter_name "time", parameter_unit "s". Throws
/// std::invalid_argument if from == to, the profile is not valid or samples < 2.
std::vector<LoadCase> ExpandStraightMove(const std::string& name, const PartProperties& part,
                                         const StraightMove& move, double g);

/// One point of a trajectory given by waypoints.
struct Waypoint {
  std::string label;  ///< names the case "NAME@label"; empty: "NAME@i", i from 0
  Motion motion;
};

/// One load case per waypoint (MakeMotionCase), with parameter i (the waypoint's index),
/// parameter_name "waypoint" and no unit.
std::vector<LoadCase> ExpandWaypoints(const std::string& name, const PartProperties& part,
                                      const std::vector<Waypoint>& waypoints, double g);

/// Shortest decimal text of a sweep value: 90 -> "90", 0.5 -> "0.5".
std::string FormatParameter(double value);

}  // namespace holdfast
