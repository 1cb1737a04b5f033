#include "holdfast/optimize/layout_objective.h"

#include <stdexcept>
#include <string>

namespace holdfast {

std::string_view ToString(LayoutObjective o) {
  switch (o) {
    case LayoutObjective::kDetach:
      return "detach";
    case LayoutObjective::kSlip:
      return "slip";
    case LayoutObjective::kHold:
      return "hold";
  }
  return "?";
}

LayoutObjective LayoutObjectiveFromString(std::string_view name) {
  for (auto o : {LayoutObjective::kDetach, LayoutObjective::kSlip, LayoutObjective::kHold}) {
    if (name == ToString(o)) {
      return o;
    }
  }
  throw std::invalid_argument("unknown objective '" + std::string(name) +
                              "': expected detach, slip or hold");
}

}  // namespace holdfast
