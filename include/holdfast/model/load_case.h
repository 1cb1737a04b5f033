#pragma once
/// @file
/// Load cases: named wrenches, from a given wrench, a pose under gravity, or a sweep of poses.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "holdfast/model/wrench.h"

namespace holdfast {

/// Mass properties of the part (MODEL.md "Frames and signs").
struct PartProperties {
  double mass = 0.0;                                          ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();              ///< centre of mass G, m, gripper frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();          ///< about G, kg m^2, gripper axes
};

/// One evaluated load: its name (e.g. "tilt@62"), the wrench, and the sweep value it came from.
struct LoadCase {
  std::string name;
  Wrench wrench;
  /// The group it came from ("tilt" for "tilt@62") and the swept parameter (deg); empty for a
  /// single case.
  std::string group;
  std::optional<double> parameter;
};

/// A pose of the gripper: rotation of the gripper frame in the world, with the part's linear
/// acceleration (world frame, m/s^2).
struct PoseSpec {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit rotation axis (gripper frame at rest)
  double angle_deg = 0.0;                            ///< rotation about `axis`, degrees
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< a_G, m/s^2, world frame
};

/// The pose's load: weight m g and d'Alembert term -m a_G at G; world gravity is (0, 0, -g)
/// with the gripper's Z up at angle 0 (the paper's start position).
LoadCase MakePoseCase(const std::string& name, const PartProperties& part, const PoseSpec& pose,
                      double g);

/// A sweep of the pose angle from `from_deg` to `to_deg` (inclusive, within 1e-9 of a step) in
/// steps of `step_deg` > 0; cases are named "NAME@VALUE" with VALUE printed shortest.
std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const PoseSpec& base, double from_deg, double to_deg,
                                  double step_deg, double g);

/// Shortest decimal text of a sweep value: 90 -> "90", 0.5 -> "0.5".
std::string FormatParameter(double value);

}  // namespace holdfast
