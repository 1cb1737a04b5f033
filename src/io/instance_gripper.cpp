// The "gripper" block of an instance: a fixed gripper (its cups in the gripper's own frame, each
// with the zone it is switched with), what to minimise, the margin and the angle step.

#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "holdfast/io/instance.h"
#include "io/field_reader.h"
#include "io/instance_sections.h"

namespace holdfast::detail {

DesignSpec::GripperSpec ReadGripper(FieldReader& reader, const Json& v, const Catalog* catalog,
                                    std::vector<CupLevel>* levels) {
  const Json& g = reader.Object(v, "gripper");
  reader.RejectUnknown(g, "gripper", {"cups", "objective", "margin", "angle_step_deg"});
  DesignSpec::GripperSpec spec;
  const Json& list = reader.Array(reader.Require(g, "gripper", "cups", ": [{..., \"zone\": ...}]"),
                                  "gripper.cups");
  if (list.empty()) {
    reader.Fail("gripper.cups", "a fixed gripper needs at least one cup");
  }
  constexpr std::size_t kMaxGripperCups = 1024;
  if (list.size() > kMaxGripperCups) {
    reader.Fail("gripper.cups", "at most " + std::to_string(kMaxGripperCups) + " cups (got " +
                                    std::to_string(list.size()) + ")");
  }
  std::map<std::string, int> zone_index, zone_cups;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = Item("gripper.cups", i);
    const Json& obj = reader.Object(list[i], path);
    // "zone" is the gripper's; the rest is an instance cup's.
    const std::string zone = reader.String(
        reader.Require(obj, path, "zone", ": the zone it is switched with"), Field(path, "zone"));
    if (zone.empty()) {
      reader.Fail(Field(path, "zone"), "must not be empty");
    }
    Json cup_json = obj;
    cup_json.erase("zone");
    std::optional<double> level;
    FixedGripperCup cup{ReadCup(reader, cup_json, path, catalog, &level), 0};
    if (level) {
      levels->push_back({i, *level});
    }
    const auto [it, added] =
        zone_index.emplace(zone, static_cast<int>(spec.gripper.zone_names.size()));
    if (added) {
      spec.gripper.zone_names.push_back(zone);
    }
    cup.zone = it->second;
    // Unnamed cups are named by their zone: "outer-1", "outer-2", ...
    const int in_zone = ++zone_cups[zone];
    if (!Find(obj, "name")) {
      cup.cup.name = zone + "-" + std::to_string(in_zone);
    }
    spec.gripper.cups.push_back(std::move(cup));
    spec.hardware.push_back(ReadCupHardware(reader, cup_json, path, catalog));
  }
  if (const Json* o = Find(g, "objective")) {
    const std::string name = reader.String(*o, "gripper.objective");
    try {
      spec.options.objective = FixedGripperObjectiveFromString(name);
    } catch (const std::invalid_argument& e) {
      reader.Fail("gripper.objective", e.what());
    }
  }
  spec.options.margin = 0.005;
  if (const Json* m = Find(g, "margin")) {
    spec.options.margin = reader.length_unit() * reader.InRange(*m, "gripper.margin", 0,
                                                                kMaxLength / reader.length_unit());
  }
  if (const Json* a = Find(g, "angle_step_deg")) {
    const double step = reader.InRange(*a, "gripper.angle_step_deg", 0, 360);
    if (!(step > 0.0)) {
      reader.Fail("gripper.angle_step_deg", "must be more than 0 (the pose's angle is searched)");
    }
    spec.options.angle_step = step * std::numbers::pi / 180.0;
  }
  std::string why;
  if (!spec.gripper.IsValid(&why)) {
    reader.Fail("gripper.cups", why);
  }
  return spec;
}

}  // namespace holdfast::detail
