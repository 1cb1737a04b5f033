#include "holdfast/model/gripper.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace holdfast {

namespace {

// Smallest singular value of the normal system in the gripper's own frame (lip points within a
// unit distance of the centroid) relative to its largest, below which the lips are taken as
// collinear. The matrix is, up to the order of its rows, the Gram matrix
// \int k (1, xi, eta)^T (1, xi, eta) dl, so its scaled singular values are geometric: a 1000:1
// slot lip gives about 1e-7, collinear points give the rounding of the moments (~1e-16).
constexpr double kCollinear = 1e-12;

// The piece mapped by x -> (x - c) / scale: a translation then a uniform scaling, so arc angles
// and sweeps are kept as they are (no atan2 of rounded differences).
LipPiece InFrame(LipPiece p, const Eigen::Vector2d& c, double scale) {
  p.start = (p.start - c) / scale;
  p.end = (p.end - c) / scale;
  p.center = (p.center - c) / scale;
  p.radius /= scale;
  return p;
}

}  // namespace

Gripper::Gripper(std::vector<Cup> cups, double p_atm) : cups_(std::move(cups)), p_atm_(p_atm) {
  if (cups_.empty()) {
    throw std::invalid_argument("a gripper needs at least one cup");
  }
  if (!(std::isfinite(p_atm_) && p_atm_ > 0.0)) {
    throw std::invalid_argument("p_atm must be a positive finite pressure");
  }
  for (size_t i = 0; i < cups_.size(); ++i) {
    const double k = cups_[i].stiffness;
    if (!(std::isfinite(k) && k > 0.0)) {
      throw std::invalid_argument("cup " + std::to_string(i) + ": stiffness must be positive");
    }
    const double ratio = cups_[i].vacuum_ratio;
    if (!(std::isfinite(ratio) && ratio >= 0.0)) {
      throw std::invalid_argument("cup " + std::to_string(i) +
                                  ": vacuum ratio must be a non-negative number");
    }
    cup_moments_.push_back(ComputeMoments(cups_[i].lip).Scaled(k));
    moments_ += cup_moments_.back();
  }
  const LipMoments& m = moments_;
  if (!(std::isfinite(m.m0) && m.m0 > 0.0)) {
    throw DegenerateLips(
        "the lips are degenerate: their total stiffness-weighted length is zero, so no "
        "pressure is determined");
  }
  // The gripper's own frame: origin at the stiffness-weighted lip centroid c, lengths in units
  // of the lips' extent about c. There the normal system's entries are all of one order (about
  // the total lip length), whatever the position of the lips relative to O and their size.
  lip_centroid_ = Eigen::Vector2d(m.mx / m.m0, m.my / m.m0);
  for (const auto& cup : cups_) {
    for (const auto& p : cup.lip.pieces()) {
      extent_ = std::max(extent_, (p.start - lip_centroid_).norm());
      if (p.kind == LipPiece::Kind::kArc) {
        extent_ = std::max(extent_, (p.center - lip_centroid_).norm() + p.radius);
      }
    }
  }
  if (!(std::isfinite(extent_) && extent_ > 0.0)) {
    throw DegenerateLips(
        "the lips are degenerate: every lip point lies at one point, so no linear pressure is "
        "determined");
  }
  // Areas and area centroids from the lips moved to c: Green's theorem about O, far from the
  // lips, would cancel terms of order |c|^2 r to a result of order |c| r^2.
  for (const auto& cup : cups_) {
    const Lip local = cup.lip.Transformed(Eigen::Matrix2d::Identity(), -lip_centroid_);
    areas_.push_back(local.Area());
    centroid_offsets_.push_back(local.AreaCentroid());
    local_lips_.push_back(local);
  }
  // Moments about c of coordinates in units of the extent, computed from the pieces moved to
  // the frame (no cancellation of large moments about O); dl stays in metres (Scaled by k L).
  LipMoments f;
  for (size_t i = 0; i < cups_.size(); ++i) {
    LipMoments cup;
    for (const auto& p : cups_[i].lip.pieces()) {
      cup += ComputeMoments(InFrame(p, lip_centroid_, extent_));
    }
    f += cup.Scaled(cups_[i].stiffness * extent_);
  }
  // Rows: eq. 17, eq. 18, eq. 19 (with Ty's sign moved to the right-hand side) about c and
  // divided by the extent; unknowns (p0', a', b') = (p(c), a L, b L), all N/m.
  matrix_ << f.m0, f.mx, f.my, f.my, f.mxy, f.myy, f.mx, f.mxx, f.mxy;
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(matrix_).singularValues();
  if (!(std::isfinite(sv(0)) && sv(0) > 0.0 && sv(2) > kCollinear * sv(0))) {
    throw DegenerateLips(
        "the lips are degenerate: every lip point lies on one line, so no linear pressure is "
        "determined");
  }
  inverse_ = Eigen::FullPivLU<Eigen::Matrix3d>(matrix_).inverse();
  // The vacuum forces' moments about c.
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < cups_.size(); ++i) {
    const double fv = p_atm_ * areas_[i] * cups_[i].vacuum_ratio;
    const Eigen::Vector2d d = centroid_offsets_[i] / extent_;
    rhs += Eigen::Vector3d(fv, fv * d.y(), fv * d.x());
  }
  vacuum_field_ = SolveFrame(rhs);
}

double Gripper::VacuumForce(int cup, double vl) const {
  return vl * cups_.at(cup).vacuum_ratio * p_atm_ * areas_.at(cup);
}

double Gripper::TotalVacuumForce(double vl) const {
  double sum = 0.0;
  for (int i = 0; i < static_cast<int>(cups_.size()); ++i) {
    sum += VacuumForce(i, vl);
  }
  return sum;
}

double Gripper::CupLineLoad(int cup, const PressureField& f) const {
  const LipMoments& m = cup_moments_.at(cup);
  return f.p0 * m.m0 + f.a * m.mx + f.b * m.my;
}

PressureField Gripper::SolveFrame(const Eigen::Vector3d& rhs) const {
  const Eigen::Vector3d x = inverse_ * rhs;
  // Back to the field about O that PressureField holds: p = p0' + a' (x - c_x) / L + ...
  const double a = x(1) / extent_;
  const double b = x(2) / extent_;
  return {x(0) - a * lip_centroid_.x() - b * lip_centroid_.y(), a, b};
}

PressureField Gripper::LoadField(const Wrench& load) const {
  // The torques about c: T_c = T - c x F, with c = (c_x, c_y, 0).
  const double fz = load.force.z();
  const double tx = load.torque.x() - lip_centroid_.y() * fz;
  const double ty = load.torque.y() + lip_centroid_.x() * fz;
  return SolveFrame(Eigen::Vector3d(fz, tx / extent_, -ty / extent_));
}

PressureField Gripper::Solve(const Wrench& load, double vl) const {
  return LoadField(load) + vacuum_field_ * vl;
}

}  // namespace holdfast
