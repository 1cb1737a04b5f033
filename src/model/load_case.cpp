#include "holdfast/model/load_case.h"

#include <cmath>
#include <charconv>
#include <numbers>
#include <stdexcept>

namespace holdfast {

LoadCase MakePoseCase(const std::string& name, const PartProperties& part, const PoseSpec& pose,
                      double g) {
  const double angle = pose.angle_deg * std::numbers::pi / 180.0;
  LoadCase c;
  c.name = name;
  c.wrench = GravityWrench(part.mass, part.com, AxisAngleRotation(pose.axis, angle),
                           Eigen::Vector3d(0, 0, -g), pose.acceleration);
  return c;
}

std::string FormatParameter(double value) {
  // Shortest round-trip text without an exponent.
  char buf[512];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed);
  return std::string(buf, res.ptr);
}

std::vector<LoadCase> ExpandSweep(const std::string& name, const PartProperties& part,
                                  const PoseSpec& base, double from_deg, double to_deg,
                                  double step_deg, double g) {
  if (!(step_deg > 0.0) || !std::isfinite(step_deg) || !std::isfinite(from_deg) ||
      !std::isfinite(to_deg))
    throw std::invalid_argument("sweep needs finite bounds and a positive step");
  const double span = to_deg - from_deg;
  const double count_real = std::abs(span) / step_deg;
  if (count_real > 1e6) throw std::invalid_argument("sweep has more than a million steps");
  const long count = static_cast<long>(std::floor(count_real + 1e-9));
  const double dir = span >= 0 ? 1.0 : -1.0;
  std::vector<LoadCase> out;
  out.reserve(count + 1);
  for (long i = 0; i <= count; ++i) {
    // Round to the step's grid so that "tilt@62" is exactly 62, not 61.99999999.
    double value = from_deg + dir * i * step_deg;
    const double rounded = std::round(value * 1e9) / 1e9;
    if (std::abs(rounded - value) < 1e-9) value = rounded;
    PoseSpec pose = base;
    pose.angle_deg = value;
    LoadCase c = MakePoseCase(name + "@" + FormatParameter(value), part, pose, g);
    c.group = name;
    c.parameter = value;
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace holdfast
