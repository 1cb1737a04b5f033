#pragma once
/// @file
/// A gripper: cups on one rigid body sharing one load, and its normal model (docs/model.md
/// "Normal pressure", the paper's eqs. 17-19 generalised to many cups).

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

#include "holdfast/geometry/lip_moments.h"
#include "holdfast/model/cup.h"
#include "holdfast/model/pressure_field.h"
#include "holdfast/model/wrench.h"

namespace holdfast {

/// Cups with the stiffness-weighted lip moments and the factorised 3x3 normal system, ready to
/// evaluate many load cases. Cup i sees the vacuum level vl_i = Cup::vacuum_ratio vl (1 for one
/// shared generator).
/// The lips determine no linear pressure (zero total lip length, every lip point at one point or
/// on one line): a property of the input cups, reported as bad input.
class DegenerateLips : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Gripper {
 public:
  /// Throws std::invalid_argument for no cups, a non-positive stiffness or p_atm, or degenerate
  /// lips: zero total length, or every lip point on one line (the normal system, formed in the
  /// gripper's own frame, has a smallest singular value below 1e-12 of its largest). Where the
  /// lips lie relative to O and how large they are does not decide whether it solves.
  Gripper(std::vector<Cup> cups, double p_atm);

  [[nodiscard]] const std::vector<Cup>& cups() const { return cups_; }
  [[nodiscard]] double p_atm() const { return p_atm_; }
  /// Stiffness-weighted moments summed over the cups.
  [[nodiscard]] const LipMoments& moments() const { return moments_; }

  /// Vacuum force of cup i at operating level vl (fraction of p_atm):
  /// F_V,i = vl_i p_atm A_i with vl_i = vacuum_ratio_i vl, N, in +Z at the area centroid of the
  /// cup.
  [[nodiscard]] double VacuumForce(int cup, double vl) const;
  /// Sum of the vacuum forces of all cups at operating level vl, N.
  [[nodiscard]] double TotalVacuumForce(double vl) const;
  /// Normal line load of cup i, k_i \int (p0 + a x + b y) dl, N (eq. 2 for one cup): the share
  /// of the load and vacuum this cup's lip carries.
  [[nodiscard]] double CupLineLoad(int cup, const PressureField& f) const;

  /// The pressure field that balances `load` at vacuum level vl: the 3x3 system
  ///   Fz + sum F_V,i - sum \int p dl = 0                (eq. 17 with eq. 2)
  ///   Tx + sum F_V,i y_i - sum \int p y dl = 0          (eq. 18 with eq. 3)
  ///   Ty - sum F_V,i x_i + sum \int p x dl = 0          (eq. 19 with eq. 4)
  /// It is solved in the gripper's own frame, xi = (x - c) / L with c = LipCentroid() and
  /// L = Extent() (the torques moved to c, unknowns p(c), a L, b L), and the result is given
  /// about O as p0 + a x + b y.
  [[nodiscard]] PressureField Solve(const Wrench& load, double vl) const;
  /// Total normal line load sum_i \int p dl of a field, N (eq. 2 summed over the cups).
  [[nodiscard]] double TotalLineLoad(const PressureField& f) const {
    return f.p0 * moments_.m0 + f.a * moments_.mx + f.b * moments_.my;
  }
  /// The part of the field due to the load alone (vl = 0).
  [[nodiscard]] PressureField LoadField(const Wrench& load) const;
  /// The part of the field due to a unit vacuum level (per unit vl, no load).
  [[nodiscard]] const PressureField& VacuumField() const { return vacuum_field_; }

  /// Largest distance from LipCentroid() to any lip point, m: the length scale of the normal
  /// system's frame.
  [[nodiscard]] double Extent() const { return extent_; }
  /// Centroid of the stiffness-weighted lip length, m: the origin of the normal system's frame.
  [[nodiscard]] const Eigen::Vector2d& LipCentroid() const { return lip_centroid_; }
  /// Each cup's lip moved by -LipCentroid() (m): the lips in the gripper's own frame, where
  /// their coordinates are of the order of the extent wherever the gripper is drawn.
  [[nodiscard]] const std::vector<Lip>& LocalLips() const { return local_lips_; }

 private:
  /// The field about O from the right-hand side in the gripper's frame (rows eq. 17, 18, 19
  /// about c, the moment rows divided by L), N.
  [[nodiscard]] PressureField SolveFrame(const Eigen::Vector3d& rhs) const;
  std::vector<Cup> cups_;
  double p_atm_;
  LipMoments moments_;
  // The normal system in the gripper's frame (about c, lengths in units of L; dl in metres):
  // rows eq. 17, 18, 19, columns (p0', a', b'), m. Not the matrix of moments about O.
  Eigen::Matrix3d matrix_;
  Eigen::Matrix3d inverse_;
  std::vector<double> areas_;
  std::vector<LipMoments> cup_moments_;            // stiffness-weighted, per cup
  std::vector<Eigen::Vector2d> centroid_offsets_;  // area centroid minus LipCentroid(), m
  std::vector<Lip> local_lips_;
  PressureField vacuum_field_;
  Eigen::Vector2d lip_centroid_;
  double extent_ = 0.0;
};

}  // namespace holdfast
