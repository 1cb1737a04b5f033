#include "holdfast/model/friction_solve.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <sstream>

#include "holdfast/model/detachment.h"
#include "model/friction_integrals.h"
#include "text/enum_names.h"

namespace holdfast {

bool FrictionOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) {
      *why = msg;
    }
    return false;
  };
  if (!(tolerance > 0 && tolerance < 1)) {
    return fail("tolerance must be in (0, 1)");
  }
  if (!(accept_tolerance >= tolerance && accept_tolerance < 1)) {
    return fail("accept_tolerance must be in [tolerance, 1)");
  }
  if (max_iterations < 1) {
    return fail("max_iterations must be at least 1");
  }
  return true;
}

constexpr std::array<text::EnumName<FrictionStatus>, 4> kFrictionStatusNames{{
    {FrictionStatus::kSolved, "solved"},
    {FrictionStatus::kNoTangentialLoad, "no_tangential_load"},
    {FrictionStatus::kLipsUnloaded, "lips_unloaded"},
    {FrictionStatus::kNotConverged, "not_converged"},
}};

std::string_view ToString(FrictionStatus s) { return text::NameOf(kFrictionStatusNames, s); }

namespace {

// D, its gradient and Hessian summed over the cups' lips as given (about O) or moved to the
// lip centroid (Gripper::LocalLips, with a field about the centroid).
TwistIntegrals SumTwistIntegrals(const Gripper& gripper, bool local, const PressureField& field,
                                 const Eigen::Vector3d& xi, bool with_hessian) {
  TwistIntegrals total;
  const auto& cups = gripper.cups();
  for (std::size_t i = 0; i < cups.size(); ++i) {
    const double k = cups[i].stiffness;
    AffineLinePressure pr;
    pr.c = k * field.p0;
    pr.g = k * Eigen::Vector2d(field.a, field.b);
    const Lip& lip = local ? gripper.LocalLips()[i] : cups[i].lip;
    for (const auto& piece : lip.pieces()) {
      total += IntegrateTwist(piece, pr, xi, with_hessian);
    }
  }
  return total;
}

}  // namespace

TwistIntegrals GripperTwistIntegrals(const Gripper& gripper, const PressureField& field,
                                     const Eigen::Vector3d& xi, bool with_hessian) {
  return SumTwistIntegrals(gripper, false, field, xi, with_hessian);
}

namespace {

// The chart of the plane xi' . L' = 1 in the gripper's own frame (origin at the lip centroid
// c, where the local lips, field and load are given): xi_local = M xi' with
// M = diag(1, 1, 1/extent), which makes the three components commensurate.
struct Chart {
  Eigen::Matrix3d m;
  Eigen::Vector3d l;              // L' = M^T L
  Eigen::Vector3d xi0;            // L' / |L'|^2
  Eigen::Matrix<double, 3, 2> n;  // orthonormal basis of L'^perp
};

Chart MakeChart(double ext, const Wrench& local_load) {
  Chart c;
  c.m = Eigen::Vector3d(1.0, 1.0, 1.0 / ext).asDiagonal();
  const Eigen::Vector3d lg(local_load.force.x(), local_load.force.y(), local_load.torque.z());
  c.l = c.m.transpose() * lg;
  c.xi0 = c.l / c.l.squaredNorm();
  const Eigen::Vector3d lh = c.l.normalized();
  // Complete lh to an orthonormal frame.
  const Eigen::Vector3d trial =
      std::abs(lh.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = (trial - trial.dot(lh) * lh).normalized();
  c.n.col(0) = e1;
  c.n.col(1) = lh.cross(e1);
  return c;
}

struct Eval {
  Eigen::Vector3d xi_prime;
  TwistIntegrals t;
  double phi = 0;
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
  double residual = 0;
};

}  // namespace

double FrictionResidual(const Gripper& gripper, const PressureField& field, const Wrench& load,
                        const FrictionSolution& s) {
  const Eigen::Vector3d l(load.force.x(), load.force.y(), load.torque.z() / gripper.Extent());
  if (s.status == FrictionStatus::kNoTangentialLoad) {
    return l.norm();
  }
  const Eigen::Vector3d xi(s.twist.x(), s.twist.y(), s.twist.z() / gripper.Extent());
  const TwistIntegrals t = GripperTwistIntegrals(gripper, field, xi, false);
  const Eigen::Vector3d g(t.g.x(), t.g.y(), t.g.z() / gripper.Extent());
  return (l - s.f_min * g).norm() / l.norm();
}

FrictionSolution SolveFriction(const Gripper& gripper, const PressureField& field,
                               const Wrench& load, const FrictionOptions& options) {
  FrictionSolution sol;
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("FrictionOptions: " + why);
  }
  const double n_total = gripper.TotalLineLoad(field);
  if (std::string reason = LipsUnloadedReason(gripper, field); !reason.empty()) {
    sol.status = FrictionStatus::kLipsUnloaded;
    sol.message = std::move(reason);
    return sol;
  }
  // Solved in the gripper's own frame (origin at the lip centroid c): the lips, the field and
  // the load's torque moved to c, so that velocities |v(P)| near K and the integrals do not
  // cancel terms of order |c| (a small gripper drawn far from O).
  const Eigen::Vector2d cen = gripper.LipCentroid();
  const double ext = gripper.Extent();
  const PressureField local_field{field.p0 + field.a * cen.x() + field.b * cen.y(), field.a,
                                  field.b};
  Wrench local_load = load;
  local_load.torque.z() -= cen.x() * load.force.y() - cen.y() * load.force.x();
  const Chart chart = MakeChart(ext, local_load);
  // No tangential load: |(Fx, Fy, Tz/extent)| negligible next to the normal line load.
  if (!(chart.l.norm() > 1e-14 * n_total)) {
    sol.status = FrictionStatus::kNoTangentialLoad;
    sol.message = "no tangential load: f = 0";
    return sol;
  }
  auto evaluate = [&](const Eigen::Vector2d& z, bool with_h) {
    Eval e;
    e.xi_prime = chart.xi0 + chart.n * z;
    e.t = SumTwistIntegrals(gripper, true, local_field, chart.m * e.xi_prime, with_h);
    e.phi = e.t.d;
    const Eigen::Vector3d gp = chart.m.transpose() * e.t.g;
    e.grad = chart.n.transpose() * gp;
    if (with_h) {
      e.hess = chart.n.transpose() * chart.m.transpose() * e.t.h * chart.m * chart.n;
    }
    // Eqs. 15, 16, 20 in the chart: L' = f G' with f = 1/D at the optimum.
    e.residual = (chart.l - gp / e.phi).norm() / chart.l.norm();
    return e;
  };
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  Eval cur = evaluate(z, true);
  int it = 0;
  bool stalled = false;
  for (; it < options.max_iterations && cur.residual > options.tolerance; ++it) {
    Eigen::Vector2d d;
    Eigen::LLT<Eigen::Matrix2d> llt(cur.hess);
    if (llt.info() == Eigen::Success && cur.hess.allFinite()) {
      d = -llt.solve(cur.grad);
    }
    if (!d.allFinite() || d.dot(cur.grad) >= 0.0) {
      const double tr = cur.hess.trace();
      d = -cur.grad / (tr > 0 && std::isfinite(tr) ? tr : 1.0);
    }
    // Armijo backtracking on D (convex, so a decrease always exists along a descent
    // direction). Once the predicted decrease is below the rounding of D itself, D can no
    // longer judge a step: take the full Newton step if it lowers the residual of the
    // equations instead (quadratic convergence has set in there).
    const double predicted = -cur.grad.dot(d);
    const bool below_rounding = predicted <= 1e-13 * std::abs(cur.phi);
    // The full step is tried with the Hessian: near the optimum it is accepted and serves as
    // the next iterate without a second evaluation.
    Eval full = evaluate(z + d, true);
    if (below_rounding ? full.residual < cur.residual : full.phi <= cur.phi - 1e-4 * predicted) {
      z += d;
      cur = full;
      continue;
    }
    if (below_rounding) {
      stalled = true;
      break;
    }
    double step = 1.0;
    bool accepted = false;
    for (int ls = 1; ls < 60; ++ls) {
      step *= 0.5;
      const Eval next = evaluate(z + step * d, false);
      if (next.phi <= cur.phi - 1e-4 * step * predicted) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      stalled = true;  // no decrease representable in floating point
      break;
    }
    z += step * d;
    cur = evaluate(z, true);
  }
  sol.iterations = it;
  sol.residual = cur.residual;
  sol.f_min = 1.0 / cur.phi;
  const Eigen::Vector3d xi = chart.m * cur.xi_prime;  // about c
  // The twist about O: v(O) = v(c) + omega z x (O - c).
  const Eigen::Vector3d xi_o(xi.x() + xi.z() * cen.y(), xi.y() - xi.z() * cen.x(), xi.z());
  sol.twist = Eigen::Vector3d(xi_o.x(), xi_o.y(), xi_o.z() * ext).normalized();
  // Translation when the turning part of the velocity over the lips is below 1e-12 of the
  // sliding part: K lies more than 1e12 extents away.
  const Eigen::Vector2d v_at_c(xi.x(), xi.y());
  if (std::abs(xi.z()) * ext <= 1e-12 * v_at_c.norm()) {
    sol.translation = true;
    sol.sense = 0;
  } else {
    sol.translation = false;
    sol.k = cen + Eigen::Vector2d(-xi.y() / xi.z(), xi.x() / xi.z());
    sol.sense = xi.z() > 0 ? 1 : -1;
  }
  if (cur.residual <= options.tolerance || (stalled && cur.residual <= options.accept_tolerance)) {
    sol.status = FrictionStatus::kSolved;
    sol.message = sol.translation ? "pure translation (K at infinity)" : "rotation about K";
  } else {
    sol.status = FrictionStatus::kNotConverged;
    std::ostringstream os;
    os << "K solve did not converge: residual " << cur.residual << " after " << it
       << " Newton iterations";
    sol.message = os.str();
  }
  return sol;
}

Eigen::Vector2d FrictionDirection(const FrictionSolution& friction, const Eigen::Vector2d& point) {
  if (friction.status != FrictionStatus::kSolved) {
    return Eigen::Vector2d::Zero();
  }
  if (friction.translation) {
    const Eigen::Vector2d slide(friction.twist.x(), friction.twist.y());
    return slide.norm() > 0.0 ? Eigen::Vector2d(-slide.normalized()) : Eigen::Vector2d::Zero();
  }
  const Eigen::Vector2d d = point - friction.k;
  const double r = d.norm();
  if (!(r > 0.0)) {
    return Eigen::Vector2d::Zero();
  }
  return friction.sense * Eigen::Vector2d(d.y(), -d.x()) / r;
}

}  // namespace holdfast
