#include "holdfast/io/cup_hardware.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "holdfast/optimize/layout_design.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

constexpr double kFittingHeight = 0.010;  // m, a threaded fitting on top of a flat cup

// The record of the first cup of `cups` that `cup` is a copy of, or null.
const CupHardware* Matching(const Cup& cup, const std::vector<Cup>& cups,
                            const std::vector<CupHardware>& hardware) {
  for (std::size_t i = 0; i < cups.size() && i < hardware.size(); ++i) {
    const bool same = cup.catalog_id.empty()
                          ? cups[i].catalog_id.empty() && MatchLayout(cups[i], {cup}).has_value()
                          : cups[i].catalog_id == cup.catalog_id;
    if (same) {
      return &hardware[i];
    }
  }
  return nullptr;
}

}  // namespace

CupHardware CupHardwareOf(const Instance& instance, const Cup& cup) {
  if (const CupHardware* h = Matching(cup, instance.cups, instance.cup_hardware)) {
    return *h;
  }
  if (instance.optimize) {
    if (const CupHardware* h =
            Matching(cup, instance.optimize->types, instance.optimize->type_hardware)) {
      return *h;
    }
  }
  if (instance.gripper) {
    std::vector<Cup> cups;
    for (const FixedGripperCup& c : instance.gripper->gripper.cups) {
      cups.push_back(c.cup);
    }
    if (const CupHardware* h = Matching(cup, cups, instance.gripper->hardware)) {
      return *h;
    }
  }
  return {};
}

double EstimatedCupHeight(const Cup& cup) {
  const Eigen::Vector2d outer =
      cup.lip.BoundingBox().sizes() + Eigen::Vector2d::Constant(2.0 * cup.rim);
  return 0.5 * outer.minCoeff() + kFittingHeight;
}

double CupHeight(const Instance& instance, const Cup& cup) {
  const double given = CupHardwareOf(instance, cup).height;
  return given > 0.0 ? given : EstimatedCupHeight(cup);
}

std::string CupTypeName(const Cup& cup) {
  if (!cup.catalog_id.empty()) {
    return cup.catalog_id;
  }
  // Sizes that do not change when the cup turns: from the lip's length and area.
  const std::string shape(ToString(cup.lip.shape()));
  const double length = cup.lip.Length(), area = cup.lip.Area();
  auto mm = [](double m) { return text::Significant(1000.0 * m, 4); };
  switch (cup.lip.shape()) {
    case LipShape::kCircle:
      return shape + " " + mm(length / std::numbers::pi) + " mm";
    case LipShape::kSquare:
      return shape + " " + mm(length / 4.0) + " mm";
    case LipShape::kRectangle: {  // w + h = length / 2, w h = area
      const double half = length / 4.0;
      const double d = std::sqrt(std::max(0.0, half * half - area));
      return shape + " " + mm(half + d) + " x " + mm(half - d) + " mm";
    }
    default:
      return shape + " lip of " + text::Significant(1e4 * area, 4) + " cm^2";
  }
}

}  // namespace holdfast
