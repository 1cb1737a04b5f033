#include "holdfast/model/vacuum_needed.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/friction_integrals.h"
#include "text/enum_names.h"

namespace holdfast {

constexpr std::array<text::EnumName<SlipVacuumStatus>, 4> kSlipVacuumNames{{
    {SlipVacuumStatus::kSolved, "solved"},
    {SlipVacuumStatus::kNotBinding, "not_binding"},
    {SlipVacuumStatus::kUnreachable, "unreachable"},
    {SlipVacuumStatus::kFailed, "failed"},
}};

std::string_view ToString(SlipVacuumStatus s) { return text::NameOf(kSlipVacuumNames, s); }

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

// The level nearest `from`, going towards `to` (either side of it), at which h = 1 / f_min
// reaches `target`. In the coordinate u = dir vl (dir = +1 upwards, -1 downwards) h stays
// concave, so the Newton steps of the upward search serve both ways.
SlipVacuum Search(const Gripper& gripper, const Wrench& load, double f_allow, double from,
                  double to, const FrictionOptions& options) {
  SlipVacuum out;
  auto fail = [&](double vl, const std::string& why) {
    std::ostringstream os;
    os << "the K solve failed at vl = " << vl << ": " << why;
    out.status = SlipVacuumStatus::kFailed;
    out.vl = std::numeric_limits<double>::quiet_NaN();
    out.message = os.str();
    return out;
  };
  const double dir = to >= from ? 1.0 : -1.0;
  Sample lo = Evaluate(gripper, load, from, options);
  out.iterations = 1;
  if (lo.unloaded) {
    // At a bound of the window (vl_min or vl_max) the lips may carry no load at all (f
    // infinite) or a rounding residue below zero: start just inside it.
    from += dir * 1e-9 * std::max(1.0, std::abs(from));
    lo = Evaluate(gripper, load, from, options);
    ++out.iterations;
  }
  if (!lo.ok) {
    return fail(from, lo.message);
  }
  const double target = f_allow > 0.0 ? 1.0 / f_allow : std::numeric_limits<double>::infinity();
  if (lo.no_tangential || lo.h >= target) {
    out.status = SlipVacuumStatus::kNotBinding;
    out.vl = from;
    out.message = lo.no_tangential ? "no tangential load"
                                   : (dir > 0 ? "friction suffices at the lowest level"
                                              : "friction suffices at the highest level");
    return out;
  }
  if (!std::isfinite(target)) {
    out.status = SlipVacuumStatus::kUnreachable;
    out.vl = std::numeric_limits<double>::infinity();
    out.message = "no friction is available and the load has a tangential part";
    return out;
  }
  // In u = dir vl: bracket [a, b] with h(a) < target; b = +inf until some h(b) >= target.
  const double u_end = dir * to;
  double a = dir * from, b = std::numeric_limits<double>::infinity();
  double ha = lo.h, slope_a = dir * lo.slope;
  const double tol = 1e-10 * target;
  auto level = [&](double u) { return dir * u; };
  for (int it = 0; it < 200; ++it) {
    double next;
    if (slope_a > 0.0) {
      next = a + (target - ha) / slope_a;  // Newton: from below on a concave h
      if (!(next > a) || next >= b) {
        next = std::isfinite(b) ? 0.5 * (a + b) : 2.0 * next;
      }
    } else {
      next = std::isfinite(b) ? 0.5 * (a + b) : a + std::max(1.0, 2.0 * std::abs(a));
    }
    if (next > u_end) {
      if (a >= u_end) {
        break;
      }
      next = u_end;
    }
    const Sample s = Evaluate(gripper, load, level(next), options);
    ++out.iterations;
    if (!s.ok) {
      return fail(level(next), s.message);
    }
    if (s.no_tangential || std::abs(s.h - target) <= tol) {
      out.status = SlipVacuumStatus::kSolved;
      out.vl = level(next);
      return out;
    }
    if (s.h < target) {
      a = next;
      ha = s.h;
      slope_a = dir * s.slope;
      if (a >= u_end) {
        break;
      }
    } else {
      b = next;
    }
    if (std::isfinite(b) && b - a <= 1e-13 * std::max(1.0, std::abs(b))) {
      out.status = SlipVacuumStatus::kSolved;
      out.vl = level(b);
      return out;
    }
  }
  if (std::isfinite(b)) {  // 200 steps without meeting the tolerance: report the bracket
    out.status = SlipVacuumStatus::kSolved;
    out.vl = level(b);
    out.message = "bracketed to [" + std::to_string(std::min(level(a), level(b))) + ", " +
                  std::to_string(std::max(level(a), level(b))) + "]";
    return out;
  }
  out.status = SlipVacuumStatus::kUnreachable;
  out.vl =
      dir > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  std::ostringstream os;
  os << "the friction needed stays above " << f_allow << " " << (dir > 0 ? "up" : "down")
     << " to vl = " << to;
  out.message = os.str();
  return out;
}

}  // namespace

SlipVacuum VacuumAgainstSlip(const Gripper& gripper, const Wrench& load, double f_allow,
                             double vl_low, double vl_high, const FrictionOptions& options) {
  if (!(vl_low <= vl_high) || !std::isfinite(vl_low)) {
    throw std::invalid_argument("VacuumAgainstSlip: need a finite vl_low <= vl_high");
  }
  return Search(gripper, load, f_allow, vl_low, vl_high, options);
}

SlipVacuum HighestVacuumAgainstSlip(const Gripper& gripper, const Wrench& load, double f_allow,
                                    double vl_low, double vl_high, const FrictionOptions& options) {
  if (!(vl_low <= vl_high) || !std::isfinite(vl_high)) {
    throw std::invalid_argument("HighestVacuumAgainstSlip: need vl_low <= a finite vl_high");
  }
  return Search(gripper, load, f_allow, vl_high, vl_low, options);
}

}  // namespace holdfast
