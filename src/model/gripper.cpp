#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "holdfast/model/gripper.h"

namespace holdfast {

Gripper::Gripper(std::vector<Cup> cups, double p_atm) : cups_(std::move(cups)), p_atm_(p_atm) {
  if (cups_.empty()) throw std::invalid_argument("a gripper needs at least one cup");
  if (!(std::isfinite(p_atm_) && p_atm_ > 0.0))
    throw std::invalid_argument("p_atm must be a positive finite pressure");
  for (size_t i = 0; i < cups_.size(); ++i) {
    const double k = cups_[i].stiffness;
    if (!(std::isfinite(k) && k > 0.0))
      throw std::invalid_argument("cup " + std::to_string(i) + ": stiffness must be positive");
    const double ratio = cups_[i].vacuum_ratio;
    if (!(std::isfinite(ratio) && ratio >= 0.0))
      throw std::invalid_argument("cup " + std::to_string(i) +
                                  ": vacuum ratio must be a non-negative number");
    cup_moments_.push_back(ComputeMoments(cups_[i].lip).Scaled(k));
    moments_ += cup_moments_.back();
    areas_.push_back(cups_[i].lip.Area());
    centroids_.push_back(cups_[i].lip.AreaCentroid());
  }
  const LipMoments& m = moments_;
  // Rows: eq. 17, eq. 18, eq. 19 (with Ty's sign moved to the right-hand side); unknowns
  // (p0, a, b).
  matrix_ << m.m0, m.mx, m.my,
             m.my, m.mxy, m.myy,
             m.mx, m.mxx, m.mxy;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(matrix_);
  const double scale = matrix_.cwiseAbs().maxCoeff();
  lu.setThreshold(1e-12);
  if (!lu.isInvertible() || !(scale > 0))
    throw std::invalid_argument("the lips are degenerate: the normal system is singular");
  inverse_ = lu.inverse();
  lip_centroid_ = Eigen::Vector2d(m.mx / m.m0, m.my / m.m0);
  for (const auto& cup : cups_)
    for (const auto& p : cup.lip.pieces()) {
      extent_ = std::max(extent_, (p.start - lip_centroid_).norm());
      if (p.kind == LipPiece::Kind::kArc)
        extent_ = std::max(extent_, (p.center - lip_centroid_).norm() + p.radius);
    }
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < cups_.size(); ++i) {
    const double fv = p_atm_ * areas_[i] * cups_[i].vacuum_ratio;
    rhs += Eigen::Vector3d(fv, fv * centroids_[i].y(), fv * centroids_[i].x());
  }
  vacuum_field_ = SolveRhs(rhs);
}

double Gripper::VacuumForce(int cup, double vl) const {
  return vl * cups_.at(cup).vacuum_ratio * p_atm_ * areas_.at(cup);
}

double Gripper::TotalVacuumForce(double vl) const {
  double sum = 0.0;
  for (int i = 0; i < static_cast<int>(cups_.size()); ++i) sum += VacuumForce(i, vl);
  return sum;
}

double Gripper::CupLineLoad(int cup, const PressureField& f) const {
  const LipMoments& m = cup_moments_.at(cup);
  return f.p0 * m.m0 + f.a * m.mx + f.b * m.my;
}

PressureField Gripper::SolveRhs(const Eigen::Vector3d& rhs) const {
  const Eigen::Vector3d x = inverse_ * rhs;
  return {x(0), x(1), x(2)};
}

PressureField Gripper::LoadField(const Wrench& load) const {
  return SolveRhs(Eigen::Vector3d(load.force.z(), load.torque.x(), -load.torque.y()));
}

PressureField Gripper::Solve(const Wrench& load, double vl) const {
  return LoadField(load) + vacuum_field_ * vl;
}

}  // namespace holdfast
