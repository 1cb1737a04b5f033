#include "io/report_words.h"

#include <Eigen/Geometry>

namespace holdfast::detail {

bool PureTranslation(const FrictionSolution& friction, const std::vector<Cup>& cups) {
  if (friction.status != FrictionStatus::kSolved) {
    return false;
  }
  if (friction.translation || cups.empty()) {
    return friction.translation;
  }
  Eigen::AlignedBox2d box = cups.front().lip.BoundingBox();
  for (const Cup& c : cups) {
    box.extend(c.lip.BoundingBox());
  }
  const double size = 0.5 * box.diagonal().norm();
  return (friction.k - box.center()).norm() > kTranslationRatio * size;
}

}  // namespace holdfast::detail
