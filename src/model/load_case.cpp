#include "holdfast/model/load_case.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace holdfast {
namespace {

struct ParameterInfo {
  SweepParameter p;
  std::string_view name;
  std::string_view unit;
};

constexpr std::array<ParameterInfo, 13> kParameters = {{
    {SweepParameter::kAngle, "angle", "deg"},
    {SweepParameter::kRoll, "roll", "deg"},
    {SweepParameter::kPitch, "pitch", "deg"},
    {SweepParameter::kYaw, "yaw", "deg"},
    {SweepParameter::kAccelerationX, "acceleration.x", "m/s^2"},
    {SweepParameter::kAccelerationY, "acceleration.y", "m/s^2"},
    {SweepParameter::kAccelerationZ, "acceleration.z", "m/s^2"},
    {SweepParameter::kOmegaX, "omega.x", "rad/s"},
    {SweepParameter::kOmegaY, "omega.y", "rad/s"},
    {SweepParameter::kOmegaZ, "omega.z", "rad/s"},
    {SweepParameter::kAlphaX, "alpha.x", "rad/s^2"},
    {SweepParameter::kAlphaY, "alpha.y", "rad/s^2"},
    {SweepParameter::kAlphaZ, "alpha.z", "rad/s^2"},
}};

const ParameterInfo& Info(SweepParameter p) {
  for (const auto& info : kParameters) {
    if (info.p == p) {
      return info;
    }
  }
  throw std::invalid_argument("unknown SweepParameter");  // unreachable: every one is listed
}

// Snaps a value within 1e-9 of the 1e-9 grid onto it, so that "tilt@62" is exactly 62, not
// 61.99999999.
double SnapToGrid(double value) {
  const double rounded = std::round(value * 1e9) / 1e9;
  return std::abs(rounded - value) < 1e-9 ? rounded : value;
}

// t (s) with the fewest decimals that keep samples `dt` apart distinct: the rounding error
// 0.5 10^-d is at most dt / 20. Trailing zeros dropped: 0.50 -> "0.5", 2.0 -> "2".
std::string FormatTime(double t, double dt) {
  int decimals = 0;
  if (dt > 0.0 && std::isfinite(dt)) {
    decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(dt))) + 1, 0, 30);
  }
  char buf[400];  // fixed notation of any double with 30 decimals fits
  char* end = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed, decimals).ptr;
  if (decimals > 0) {
    while (end[-1] == '0') {
      --end;
    }
    if (end[-1] == '.') {
      --end;
    }
  }
  return std::string(buf, end);
}

// Marks `c` as a case of group `group` at `value` of the parameter named `parameter_name`.
void SetGroup(LoadCase& c, const std::string& group, double value, std::string_view parameter_name,
              std::string_view parameter_unit) {
  c.group = group;
  c.parameter = value;
  // Moved from temporaries: assigning the views in place raises a false -Wrestrict in GCC 12
  // (bug 105329).
  c.parameter_name = std::string(parameter_name);
  c.parameter_unit = std::string(parameter_unit);
}

}  // namespace

Motion PoseSpec::ToMotion() const {
  Motion m;
  m.orientation.form = Orientation::Form::kAxisAngle;
  m.orientation.axis = axis;
  m.orientation.angle_deg = angle_deg;
  m.acceleration = acceleration;
  m.acceleration_frame = Frame::kWorld;
  return m;
}

LoadCase MakeMotionCase(const std::string& name, const PartProperties& part, const Motion& motion,
                        double g) {
  LoadCase c;
  c.name = name;
  c.wrench = MotionWrench(part, motion, Eigen::Vector3d(0, 0, -g));
  return c;
}

LoadCase MakePoseCase(const std::string& name, const PartProperties& part, const PoseSpec& pose,
                      double g) {
  return MakeMotionCase(name, part, pose.ToMotion(), g);
}

std::string_view ToString(SweepParameter p) { return Info(p).name; }

SweepParameter SweepParameterFromString(std::string_view name) {
  for (const auto& info : kParameters) {
    if (info.name == name) {
      return info.p;
    }
  }
  throw std::invalid_argument("unknown sweep parameter '" + std::string(name) +
                              "' (valid: " + SweepParameterNames() + ")");
}

std::string SweepParameterNames() {
  std::string out;
  for (const auto& info : kParameters) {
    if (!out.empty()) {
      out += ", ";
    }
    out += info.name;
  }
  return out;
}

std::string_view SweepParameterUnit(SweepParameter p) { return Info(p).unit; }

bool IsOrientationParameter(SweepParameter p) {
  return p == SweepParameter::kAngle || p == SweepParameter::kRoll || p == SweepParameter::kPitch ||
         p == SweepParameter::kYaw;
}

bool IsAngularParameter(SweepParameter p) {
  return p >= SweepParameter::kOmegaX && p <= SweepParameter::kAlphaZ;
}

void SetParameter(Motion& motion, SweepParameter p, double value) {
  using Form = Orientation::Form;
  auto require_form = [&](Form form, const char* form_name) {
    if (motion.orientation.form != form) {
      throw std::invalid_argument("sweep parameter '" + std::string(ToString(p)) +
                                  "' needs the orientation in the " + form_name + " form");
    }
  };
  switch (p) {
    case SweepParameter::kAngle:
      require_form(Form::kAxisAngle, "axis-angle");
      motion.orientation.angle_deg = value;
      return;
    case SweepParameter::kRoll:
    case SweepParameter::kPitch:
    case SweepParameter::kYaw:
      require_form(Form::kRollPitchYaw, "roll-pitch-yaw");
      motion.orientation.rpy_deg[static_cast<int>(p) - static_cast<int>(SweepParameter::kRoll)] =
          value;
      return;
    case SweepParameter::kAccelerationX:
    case SweepParameter::kAccelerationY:
    case SweepParameter::kAccelerationZ:
      motion.acceleration[static_cast<int>(p) - static_cast<int>(SweepParameter::kAccelerationX)] =
          value;
      return;
    case SweepParameter::kOmegaX:
    case SweepParameter::kOmegaY:
    case SweepParameter::kOmegaZ:
      motion.omega[static_cast<int>(p) - static_cast<int>(SweepParameter::kOmegaX)] = value;
      return;
    case SweepParameter::kAlphaX:
    case SweepParameter::kAlphaY:
    case SweepParameter::kAlphaZ:
      motion.alpha[static_cast<int>(p) - static_cast<int>(SweepParameter::kAlphaX)] = value;
      return;
  }
}

std::string FormatParameter(double value) {
  // Shortest round-trip text without an exponent.
  char buf[512];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed);
  return std::string(buf, res.ptr);
}

std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const Motion& base, SweepParameter p, double from, double to,
                                  double step, double g) {
  if (!(step > 0.0) || !std::isfinite(step) || !std::isfinite(from) || !std::isfinite(to)) {
    throw std::invalid_argument("sweep needs finite bounds and a positive step");
  }
  const double span = to - from;
  const double count_real = std::abs(span) / step;
  if (count_real > 1e6) {
    throw std::invalid_argument("sweep has more than a million steps");
  }
  const long count = static_cast<long>(std::floor(count_real + 1e-9));
  const double dir = span >= 0 ? 1.0 : -1.0;
  std::vector<LoadCase> out;
  out.reserve(count + 1);
  for (long i = 0; i <= count; ++i) {
    const double value = SnapToGrid(from + dir * i * step);
    Motion motion = base;
    SetParameter(motion, p, value);
    LoadCase c = MakeMotionCase(name + "@" + FormatParameter(value), part, motion, g);
    SetGroup(c, name, value, ToString(p), SweepParameterUnit(p));
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const PoseSpec& base, double from_deg, double to_deg,
                                  double step_deg, double g) {
  return ExpandSweep(name, part, base.ToMotion(), SweepParameter::kAngle, from_deg, to_deg,
                     step_deg, g);
}

TrapezoidalProfile StraightMove::Profile() const {
  TrapezoidalProfile p;
  p.distance = (to - from).norm();
  p.v_max = v_max;
  p.a_max = a_max;
  return p;
}

std::vector<LoadCase> ExpandStraightMove(const std::string& name, const PartProperties& part,
                                         const StraightMove& move, double g) {
  const Eigen::Vector3d delta = move.to - move.from;
  if (!(delta.norm() > 0.0)) {
    throw std::invalid_argument("a straight move needs distinct 'from' and 'to' points");
  }
  const Eigen::Vector3d direction = delta / delta.norm();
  const TrapezoidalProfile profile = move.Profile();
  const std::vector<ProfileSample> samples = SampleProfileEvenly(profile, move.samples);
  const double dt = profile.Duration() / (move.samples - 1);
  std::vector<LoadCase> out;
  out.reserve(samples.size());
  for (const ProfileSample& s : samples) {
    Motion motion;
    motion.orientation = move.orientation;
    motion.acceleration = s.acceleration * direction;
    motion.acceleration_frame = Frame::kWorld;
    LoadCase c = MakeMotionCase(name + "@t=" + FormatTime(s.t, dt), part, motion, g);
    SetGroup(c, name, s.t, "time", "s");
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<LoadCase> ExpandWaypoints(const std::string& name, const PartProperties& part,
                                      const std::vector<Waypoint>& waypoints, double g) {
  std::vector<LoadCase> out;
  out.reserve(waypoints.size());
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Waypoint& w = waypoints[i];
    const std::string label = w.label.empty() ? std::to_string(i) : w.label;
    std::string case_name = name;
    case_name += '@';
    case_name += label;
    LoadCase c = MakeMotionCase(case_name, part, w.motion, g);
    SetGroup(c, name, static_cast<double>(i), "waypoint", "");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace holdfast
