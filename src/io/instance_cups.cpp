// The cups of an instance ("cups", and the cup types of optimize.cup): a cup's geometry (shape
// and size, placement, stiffness) or a cup of the catalogue placed on the gripper, and the cups'
// own vacuum levels.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "holdfast/io/catalog.h"
#include "io/field_reader.h"
#include "io/instance_sections.h"
#include "text/number_text.h"

namespace holdfast::detail {
namespace {

using text::Compact;

// A cup's "center" (file units, default [0, 0]) and "angle_deg" (default 0), in m and rad.
std::pair<Eigen::Vector2d, double> Placement(FieldReader& reader, const Json& obj,
                                             const std::string& path) {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  if (const Json* c = Find(obj, "center")) {
    center = reader.Point2(*c, Field(path, "center"));
  }
  double angle = 0.0;
  if (const Json* a = Find(obj, "angle_deg")) {
    angle = reader.AngleDeg(*a, Field(path, "angle_deg")) * std::numbers::pi / 180.0;
  }
  return {center, angle};
}

// A cup's own vacuum circuit, "vacuum_level" (fraction of p_atm), when given: remembered with
// the cup's index and turned into Cup::vacuum_ratio once vacuum.level is known
// (ApplyCupVacuumLevels).
std::optional<double> CupVacuumLevel(FieldReader& reader, const Json& obj,
                                     const std::string& path) {
  if (const Json* l = Find(obj, "vacuum_level")) {
    return reader.InRange(*l, Field(path, "vacuum_level"), 0.0, 1.0);
  }
  return std::nullopt;
}

// The cup's vacuum circuit, "circuit" (a name; "" when not given): the cups of one circuit are
// lost together (safety.redundancy).
std::string CupCircuit(FieldReader& reader, const Json& obj, const std::string& path) {
  if (const Json* c = Find(obj, "circuit")) {
    std::string name = reader.String(*c, Field(path, "circuit"));
    if (name.empty()) {
      reader.Fail(Field(path, "circuit"), "must not be empty (leave it out for a cup's own)");
    }
    return name;
  }
  return {};
}

// {"catalog": "flat-50", "center", "angle_deg", "name", "vacuum_level", "circuit"}: a cup of the
// catalogue placed on the gripper.
Cup CatalogCup(FieldReader& reader, const Json& obj, const Json& id_json, const std::string& path,
               const Catalog* own_catalog, std::optional<double>* vacuum_level) {
  const std::string id_path = Field(path, "catalog");
  const std::string id = reader.String(id_json, id_path);
  if (Find(obj, "shape")) {
    reader.Fail(path,
                "give either 'catalog' (a catalogue cup) or 'shape' (its geometry), not both");
  }
  reader.RejectUnknown(obj, path,
                       {"catalog", "center", "angle_deg", "name", "vacuum_level", "circuit"});
  const Catalog& catalog = own_catalog ? *own_catalog : BuiltinCatalog();
  const CatalogEntry* entry = catalog.Find(id);
  if (!entry) {
    std::string some;
    for (std::size_t k = 0; k < catalog.entries.size() && k < 4; ++k) {
      some += (k ? ", " : "") + catalog.entries[k].id;
    }
    reader.Fail(id_path, "unknown catalogue cup '" + Printable(id) + "' in " + catalog.source +
                             " (e.g. " + some + "; `holdfast catalog` lists them all)");
  }
  const auto [center, angle] = Placement(reader, obj, path);
  Cup cup = entry->cup;
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(angle).toRotationMatrix();
  cup.lip = cup.lip.Transformed(q, center);
  cup.name = entry->id;
  if (const Json* n = Find(obj, "name")) {
    cup.name = reader.String(*n, Field(path, "name"));
  }
  *vacuum_level = CupVacuumLevel(reader, obj, path);
  cup.circuit = CupCircuit(reader, obj, path);
  return cup;
}

Eigen::Vector2d RectSize(FieldReader& reader, const Json& obj, const std::string& path) {
  const std::string size_path = Field(path, "size");
  const Json& a = reader.Tuple(reader.Require(obj, path, "size", ": [width, height]"), size_path, 2,
                               "[width, height]");
  return {reader.Size(a[0], Item(size_path, 0)), reader.Size(a[1], Item(size_path, 1))};
}

Lip MakeLip(FieldReader& reader, const Json& obj, const std::string& path, LipShape shape,
            const Eigen::Vector2d& center, double angle) {
  switch (shape) {
    case LipShape::kCircle: {
      const Json* d = Find(obj, "diameter");
      const Json* r = Find(obj, "radius");
      if (d && r) {
        reader.Fail(path, "give either 'diameter' or 'radius' of a circle, not both");
      }
      if (!d && !r) {
        reader.Fail(Field(path, "diameter"), "is required for a circle (or 'radius')");
      }
      const double radius = d ? 0.5 * reader.Size(*d, Field(path, "diameter"))
                              : reader.Size(*r, Field(path, "radius"));
      return Lip::Circle(radius, center);
    }
    case LipShape::kSquare:
      return Lip::Square(reader.Size(reader.Require(obj, path, "side"), Field(path, "side")),
                         center, angle);
    case LipShape::kRectangle:
      return Lip::Rectangle(RectSize(reader, obj, path), center, angle);
    case LipShape::kRoundedRectangle: {
      const Eigen::Vector2d size = RectSize(reader, obj, path);
      const double half_min = 0.5 * size.minCoeff();
      double r = half_min;  // an oval (slot cup) by default
      if (const Json* c = Find(obj, "corner_radius")) {
        const std::string c_path = Field(path, "corner_radius");
        const double given =
            reader.Number(*c, c_path, kMaxLength / reader.length_unit(), reader.LengthUnitSuffix());
        r = given * reader.length_unit();
        if (!(r >= 0.0 && r <= half_min * (1.0 + 1e-12))) {
          reader.Fail(c_path, "must be in [0, min(size)/2] = [0, " +
                                  Compact(half_min / reader.length_unit()) + "] (got " +
                                  Compact(given) + ")");
        }
        r = std::min(r, half_min);
      }
      return Lip::RoundedRectangle(size, r, center, angle);
    }
    case LipShape::kPolygon: {
      const std::string lip_path = Field(path, "lip");
      const auto pts = reader.Points(
          reader.Require(obj, path, "lip", " for a polygon: [[x, y], ...]"), lip_path);
      if (pts.size() < 3) {
        reader.Fail(lip_path, "a polygon lip needs at least 3 vertices (got " +
                                  std::to_string(pts.size()) + ")");
      }
      return Lip::Polygon(pts, center, angle);
    }
  }
  reader.Fail(path, "unhandled shape");  // unreachable: every LipShape is listed
}

}  // namespace

Cup ReadCup(FieldReader& reader, const Json& v, const std::string& path, const Catalog* catalog,
            std::optional<double>* vacuum_level) {
  const Json& obj = reader.Object(v, path);
  if (const Json* id = Find(obj, "catalog")) {
    return CatalogCup(reader, obj, *id, path, catalog, vacuum_level);
  }
  const Json& shape_json = reader.Require(obj, path, "shape", " (valid: " + LipShapeNames() + ")");
  const std::string shape_name = reader.String(shape_json, Field(path, "shape"));
  LipShape shape{};
  try {
    shape = LipShapeFromString(shape_name);
  } catch (const std::invalid_argument& e) {
    reader.Fail(Field(path, "shape"), e.what());
  }
  switch (shape) {
    case LipShape::kCircle:
      reader.RejectUnknown(
          obj, path,
          {"shape", "center", "angle_deg", "stiffness", "name", "diameter", "radius",
           "vacuum_level", "circuit", "vendor", "part_number", "height"});
      break;
    case LipShape::kSquare:
      reader.RejectUnknown(obj, path,
                           {"shape", "center", "angle_deg", "stiffness", "name", "side",
                            "vacuum_level", "circuit", "vendor", "part_number", "height"});
      break;
    case LipShape::kRectangle:
      reader.RejectUnknown(obj, path,
                           {"shape", "center", "angle_deg", "stiffness", "name", "size",
                            "vacuum_level", "circuit", "vendor", "part_number", "height"});
      break;
    case LipShape::kRoundedRectangle:
      reader.RejectUnknown(
          obj, path,
          {"shape", "center", "angle_deg", "stiffness", "name", "size", "corner_radius",
           "vacuum_level", "circuit", "vendor", "part_number", "height"});
      break;
    case LipShape::kPolygon:
      reader.RejectUnknown(obj, path,
                           {"shape", "center", "angle_deg", "stiffness", "name", "lip",
                            "vacuum_level", "circuit", "vendor", "part_number", "height"});
      break;
  }

  const auto [center, angle] = Placement(reader, obj, path);
  double stiffness = 1.0;
  if (const Json* k = Find(obj, "stiffness")) {
    const std::string k_path = Field(path, "stiffness");
    stiffness = reader.Positive(*k, k_path, kMaxFactor);
    if (stiffness < kMinStiffness) {
      reader.Fail(k_path, "is too small: at least " + Compact(kMinStiffness) + " (got " +
                              Compact(stiffness) + ")");
    }
  }
  std::string name;
  if (const Json* n = Find(obj, "name")) {
    name = reader.String(*n, Field(path, "name"));
  }
  *vacuum_level = CupVacuumLevel(reader, obj, path);

  // Lip errors on a polygon are about its vertex list; on the other shapes about the cup.
  const std::string lip_path = shape == LipShape::kPolygon ? Field(path, "lip") : path;
  try {
    Cup cup{MakeLip(reader, obj, path, shape, center, angle), stiffness, std::move(name)};
    cup.circuit = CupCircuit(reader, obj, path);
    const double area = cup.lip.Area();
    if (!(std::isfinite(area) && area > 0.0) || !(cup.lip.Radius() >= kMinSize)) {
      reader.Fail(lip_path, "lip is too small or degenerate (area " + Compact(area) + " m^2)");
    }
    return cup;
  } catch (const std::invalid_argument& e) {  // GeometryError
    reader.Fail(lip_path, e.what());
  }
}

CupHardware ReadCupHardware(FieldReader& reader, const Json& v, const std::string& path,
                            const Catalog* catalog) {
  if (const Json* id = Find(v, "catalog")) {  // ReadCup checked that the entry exists
    return (catalog ? *catalog : BuiltinCatalog()).Find(id->get<std::string>())->hardware;
  }
  CupHardware hardware;
  if (const Json* s = Find(v, "vendor")) {
    hardware.vendor = reader.String(*s, Field(path, "vendor"));
  }
  if (const Json* s = Find(v, "part_number")) {
    hardware.part_number = reader.String(*s, Field(path, "part_number"));
  }
  if (const Json* h = Find(v, "height")) {
    hardware.height = reader.Size(*h, Field(path, "height"));
  }
  return hardware;
}

void ReadCups(FieldReader& reader, const Json& v, const Catalog* catalog, std::vector<Cup>* cups,
              std::vector<CupHardware>* hardware, std::vector<CupLevel>* levels) {
  const Json& list = reader.Array(v, "cups");
  cups->reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    std::optional<double> level;
    cups->push_back(ReadCup(reader, list[i], Item("cups", i), catalog, &level));
    hardware->push_back(ReadCupHardware(reader, list[i], Item("cups", i), catalog));
    if (level) {
      levels->push_back({cups->size() - 1, *level});
    }
  }
  WarnImplausibleCups(reader, *cups, "cups");
}

void WarnImplausibleCups(FieldReader& reader, const std::vector<Cup>& cups, const std::string& path,
                         bool listed) {
  std::size_t first = cups.size(), count = 0;
  double size = 0.0;
  for (std::size_t i = 0; i < cups.size(); ++i) {
    const Cup& cup = cups[i];
    if (!cup.catalog_id.empty()) {
      continue;  // placed by id: its catalogue's own units
    }
    const double lip = cup.lip.BoundingBox().sizes().maxCoeff();
    const double outer = lip + 2.0 * cup.rim;
    if (outer > kPlausibleCupMax || lip < kPlausibleCupMin) {
      if (count++ == 0) {
        first = i;
        size = outer > kPlausibleCupMax ? outer : lip;
      }
    }
  }
  if (count == 0) {
    return;
  }
  std::string where = listed ? Item(path, first) : path;
  if (count > 1) {
    where += " (and " + std::to_string(count - 1) + " more cup" + (count > 2 ? "s" : "") + ")";
  }
  reader.WarnImplausibleSize(where, "a suction cup", size, kPlausibleCupMin, kPlausibleCupMax);
}

void ApplyCupVacuumLevels(FieldReader& reader, const std::vector<CupLevel>& levels,
                          double vacuum_level, std::vector<Cup>* cups, const std::string& list) {
  for (const auto& [index, level] : levels) {
    const std::string path = Field(Item(list, index), "vacuum_level");
    if (!(vacuum_level > 0.0)) {
      reader.Fail(path, "needs vacuum.level > 0: a cup's own level is taken relative to it");
    }
    (*cups)[index].vacuum_ratio = level / vacuum_level;
  }
}

}  // namespace holdfast::detail
