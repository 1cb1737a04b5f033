#include "text/number_text.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <numbers>

namespace holdfast::text {

std::string Fixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  // "-0.00": a negative value that rounds to zero.
  if (s.starts_with('-') && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1);
  }
  return s;
}

std::string Significant(double v, int digits) { return fmt::format("{:.{}g}", v, digits); }

std::string Shortest(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  // std::to_chars: the shortest of the fixed and the scientific round-trip texts.
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, res.ptr};
}

std::string Compact(double v) {
  if (std::abs(v) < 1e7 && v == std::trunc(v)) {
    return fmt::format("{:.0f}", v);
  }
  return Shortest(v);
}

std::string Percent(double fraction, int decimals) {
  return Fixed(100.0 * fraction, decimals) + " %";
}

std::string Millimetres(double metres) { return Significant(metres * 1e3, 3) + " mm"; }

std::string Degrees(double radians) {
  return Significant(radians * 180.0 / std::numbers::pi, 4) + " deg";
}

}  // namespace holdfast::text
