#include "holdfast/optimize/layout_objective.h"

#include <array>
#include <stdexcept>
#include <string>

#include "text/enum_names.h"

namespace holdfast {

namespace {

constexpr std::array<text::EnumName<LayoutObjective>, 3> kObjectiveNames{{
    {LayoutObjective::kDetach, "detach"},
    {LayoutObjective::kSlip, "slip"},
    {LayoutObjective::kHold, "hold"},
}};

}  // namespace

std::string_view ToString(LayoutObjective o) { return text::NameOf(kObjectiveNames, o); }

LayoutObjective LayoutObjectiveFromString(std::string_view name) {
  return text::ValueOf(kObjectiveNames, name, "objective");
}

}  // namespace holdfast
