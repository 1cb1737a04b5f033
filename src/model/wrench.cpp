#include "holdfast/model/wrench.h"

#include <Eigen/Geometry>

namespace holdfast {

Wrench Wrench::FromArray(const std::array<double, 6>& v) {
  Wrench w;
  w.force = Eigen::Vector3d(v[0], v[1], v[2]);
  w.torque = Eigen::Vector3d(v[3], v[4], v[5]);
  return w;
}

std::array<double, 6> Wrench::ToArray() const {
  return {force.x(), force.y(), force.z(), torque.x(), torque.y(), torque.z()};
}

Wrench Wrench::PlanarTransformed(const Eigen::Matrix2d& q, const Eigen::Vector2d& t) const {
  Eigen::Matrix3d q3 = Eigen::Matrix3d::Identity();
  q3.topLeftCorner<2, 2>() = q;
  const double det = q.determinant();
  Wrench out;
  out.force = q3 * force;
  // Torque is a pseudo-vector: under a reflection it maps with det(Q) Q. Then move the
  // reduction point: the load reduced to the old origin, now at t, is reduced to the new origin.
  out.torque = det * (q3 * torque) + Eigen::Vector3d(t.x(), t.y(), 0.0).cross(out.force);
  return out;
}

Eigen::Matrix3d AxisAngleRotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Wrench GravityWrench(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& pose,
                     const Eigen::Vector3d& g_world, const Eigen::Vector3d& accel_world) {
  Wrench w;
  w.force = mass * pose.transpose() * (g_world - accel_world);
  w.torque = com.cross(w.force);
  return w;
}

}  // namespace holdfast
