#pragma once
/// @file
/// The external load on the part, reduced to the gripper origin O (docs/model.md "Frames and
/// signs").

#include <Eigen/Core>
#include <array>

namespace holdfast {

/// External wrench on the part at O, in the gripper frame: everything that acts on the part
/// except the cups (weight and, in motion, the d'Alembert terms).
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< (Fx, Fy, Fz), N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< (Tx, Ty, Tz) about O, N m

  /// From [Fx, Fy, Fz, Tx, Ty, Tz] (N, N m), the order of docs/outputs.md.
  static Wrench FromArray(const std::array<double, 6>& v);
  [[nodiscard]] std::array<double, 6> ToArray() const;

  /// The same load seen in a frame turned and shifted in the face plane: if the gripper is
  /// moved by x -> Q x + t (Q a 2x2 rotation or reflection about Z, t in the plane), the
  /// moved load is the image of this one. Reflections flip Tz and (Tx, Ty) as pseudo-vectors.
  [[nodiscard]] Wrench PlanarTransformed(const Eigen::Matrix2d& q, const Eigen::Vector2d& t) const;
};

/// Rotation matrix of `angle` (rad) about a unit `axis`.
Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle);

/// The load of a rigid part of mass m (kg) with centre of mass r_G (m, gripper frame), held in
/// the pose R (gripper frame to world), moving with linear acceleration a_G (m/s^2, world frame),
/// under gravity g_world (m/s^2, world frame; (0, 0, -9.81) is "down"):
///   F = m R^T (g_world - a_G),  T = r_G x F   (docs/model.md; the paper's eqs. 27-32 for a tilt
///   about X, with T_X = +Mg z_G sin(beta), not the paper's printed minus sign of eq. 30).
Wrench GravityWrench(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& pose,
                     const Eigen::Vector3d& g_world,
                     const Eigen::Vector3d& accel_world = Eigen::Vector3d::Zero());

}  // namespace holdfast
