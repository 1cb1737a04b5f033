#include "holdfast/model/vacuum_needed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace holdfast {

std::string_view ToString(SlipVacuumStatus s) {
  switch (s) {
    case SlipVacuumStatus::kSolved: return "solved";
    case SlipVacuumStatus::kNotBinding: return "not_binding";
    case SlipVacuumStatus::kUnreachable: return "unreachable";
    case SlipVacuumStatus::kFailed: return "failed";
  }
  return "?";
}

namespace {

// h(vl) = 1 / f_min(vl) and its slope D(xi*; p_vac) / (xi* . L).
struct Sample {
  bool ok = false;
  bool no_tangential = false;
  bool unloaded = false;  // some lip pressure is zero or negative: f is undefined there
  double h = 0.0;
  double slope = 0.0;
  std::string message;
};

Sample Evaluate(const Gripper& gripper, const Wrench& load, double vl,
                const FrictionOptions& options) {
  Sample s;
  const FrictionSolution sol = SolveFriction(gripper, gripper.Solve(load, vl), load, options);
  if (sol.status == FrictionStatus::kNoTangentialLoad) {
    s.ok = true;
    s.no_tangential = true;
    return s;
  }
  if (!sol.ok()) {
    s.message = sol.message;
    s.unloaded = sol.status == FrictionStatus::kLipsUnloaded;
    return s;
  }
  const double ext = gripper.Extent();
  const Eigen::Vector3d xi(sol.twist.x(), sol.twist.y(), sol.twist.z() / ext);
  const double xi_dot_l =
      xi.x() * load.force.x() + xi.y() * load.force.y() + xi.z() * load.torque.z();
  s.ok = true;
  s.h = 1.0 / sol.f_min;
  s.slope = GripperTwistIntegrals(gripper, gripper.VacuumField(), xi, false).d / xi_dot_l;
  return s;
}

}  // namespace

SlipVacuum VacuumAgainstSlip(const Gripper& gripper, const Wrench& load, double f_allow,
                             double vl_low, double vl_high, const FrictionOptions& options) {
  SlipVacuum out;
  auto fail = [&](double vl, const std::string& why) {
    std::ostringstream os;
    os << "the K solve failed at vl = " << vl << ": " << why;
    out.status = SlipVacuumStatus::kFailed;
    out.vl = std::numeric_limits<double>::quiet_NaN();
    out.message = os.str();
    return out;
  };
  if (!(vl_low <= vl_high) || !std::isfinite(vl_low))
    throw std::invalid_argument("VacuumAgainstSlip: need a finite vl_low <= vl_high");
  Sample lo = Evaluate(gripper, load, vl_low, options);
  out.iterations = 1;
  if (lo.unloaded) {
    // At vl_low = vl_min the lips may carry no load at all (f infinite): start just above it.
    vl_low += 1e-9 * std::max(1.0, std::abs(vl_low));
    lo = Evaluate(gripper, load, vl_low, options);
    ++out.iterations;
  }
  if (!lo.ok) return fail(vl_low, lo.message);
  const double target = f_allow > 0.0 ? 1.0 / f_allow : std::numeric_limits<double>::infinity();
  if (lo.no_tangential || lo.h >= target) {
    out.status = SlipVacuumStatus::kNotBinding;
    out.vl = vl_low;
    out.message = lo.no_tangential ? "no tangential load" : "friction suffices at the lowest level";
    return out;
  }
  if (!std::isfinite(target)) {
    out.status = SlipVacuumStatus::kUnreachable;
    out.vl = std::numeric_limits<double>::infinity();
    out.message = "no friction is available and the load has a tangential part";
    return out;
  }
  // Bracket [a, b] with h(a) < target; b = +inf until some h(b) >= target is seen.
  double a = vl_low, b = std::numeric_limits<double>::infinity();
  Sample sa = lo;
  const double tol = 1e-10 * target;
  for (int it = 0; it < 200; ++it) {
    double next;
    if (sa.slope > 0.0) {
      next = a + (target - sa.h) / sa.slope;  // Newton: from below on a concave h
      if (!(next > a) || next >= b) next = std::isfinite(b) ? 0.5 * (a + b) : 2.0 * next;
    } else {
      next = std::isfinite(b) ? 0.5 * (a + b) : a + std::max(1.0, 2.0 * std::abs(a));
    }
    if (next > vl_high) {
      if (a >= vl_high) break;
      next = vl_high;
    }
    const Sample s = Evaluate(gripper, load, next, options);
    ++out.iterations;
    if (!s.ok) return fail(next, s.message);
    if (s.no_tangential || std::abs(s.h - target) <= tol) {
      out.status = SlipVacuumStatus::kSolved;
      out.vl = next;
      return out;
    }
    if (s.h < target) {
      a = next;
      sa = s;
      if (a >= vl_high) break;
    } else {
      b = next;
    }
    if (std::isfinite(b) && b - a <= 1e-13 * std::max(1.0, std::abs(b))) {
      out.status = SlipVacuumStatus::kSolved;
      out.vl = b;
      return out;
    }
  }
  if (std::isfinite(b)) {  // 200 steps without meeting the tolerance: report the bracket
    out.status = SlipVacuumStatus::kSolved;
    out.vl = b;
    out.message = "bracketed to [" + std::to_string(a) + ", " + std::to_string(b) + "]";
    return out;
  }
  out.status = SlipVacuumStatus::kUnreachable;
  out.vl = std::numeric_limits<double>::infinity();
  std::ostringstream os;
  os << "the friction needed stays above " << f_allow << " up to vl = " << vl_high;
  out.message = os.str();
  return out;
}

}  // namespace holdfast
