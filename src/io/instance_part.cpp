// The "part" section of an instance: its mass properties (mass, com, inertia), its friction and
// its material (areal_density or density, with thickness), which gives the mass and the com of
// the part's face. The face itself: instance_face.cpp.

#include <cmath>
#include <string>

#include "io/field_reader.h"
#include "io/instance_sections.h"
#include "text/number_text.h"

namespace holdfast::detail {
namespace {

using text::Compact;

// kg m^2, never scaled by units.length; symmetric within 1e-9 of its largest entry.
Eigen::Matrix3d Inertia(FieldReader& reader, const Json& v, const std::string& path) {
  const Json& rows = reader.Tuple(v, path, 3, "a 3x3 array [[Ixx, Ixy, Ixz], [...], [...]]");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const std::string row_path = Item(path, r);
    const Json& row = reader.Tuple(rows[r], row_path, 3, "a row of 3 numbers");
    for (int c = 0; c < 3; ++c) {
      m(r, c) = reader.Number(row[c], Item(row_path, c), kMaxInertia, " kg m^2");
    }
  }
  const double scale = m.cwiseAbs().maxCoeff();
  for (int r = 0; r < 3; ++r) {
    for (int c = r + 1; c < 3; ++c) {
      if (std::abs(m(r, c) - m(c, r)) > 1e-9 * scale) {
        reader.Fail(path, "must be symmetric: [" + std::to_string(r) + "][" + std::to_string(c) +
                              "] = " + Compact(m(r, c)) + " but [" + std::to_string(c) + "][" +
                              std::to_string(r) + "] = " + Compact(m(c, r)));
      }
    }
  }
  return 0.5 * (m + m.transpose());
}

// part.areal_density (kg/m^2), or part.density (kg/m^3) times part.thickness, instead of
// part.mass and part.com: mass = areal density * face area (holes out, keep-outs in), com =
// the face centroid at z = -thickness / 2 (the face is the top of a plate of that thickness).
void ReadMaterial(FieldReader& reader, const Json& part, DesignSpec* spec, PartGiven* given) {
  const Json* areal = Find(part, "areal_density");
  const Json* density = Find(part, "density");
  const Json* thickness = Find(part, "thickness");
  if (!areal && !density) {
    if (thickness) {  // alone: the part's slab in layout.step, no mass from it
      spec->part_thickness = reader.Size(*thickness, "part.thickness");
    }
    return;
  }
  const std::string which = areal ? "part.areal_density" : "part.density";
  if (areal && density) {
    reader.Fail("part.density", "give either areal_density (kg/m^2) or density (kg/m^3), not both");
  }
  if (given->mass || given->com) {
    reader.Fail(which, std::string("contradicts part.") + (given->mass ? "mass" : "com") +
                           ": give either mass and com, or the material (" + which.substr(5) +
                           " and thickness), not both");
  }
  if (!thickness) {
    reader.Fail("part.thickness",
                "is required with " + which.substr(5) + " (the com is at -thickness/2)");
  }
  const double t = reader.Size(*thickness, "part.thickness");
  spec->part_thickness = t;
  const double areal_density = areal ? reader.Positive(*areal, which, kMaxMass, " kg/m^2")
                                     : reader.Positive(*density, which, kMaxMass, " kg/m^3") * t;
  spec->material = DesignSpec::Material{areal_density, t};
  if (!spec->face) {
    return;  // a defaults file: the mass comes with each part's face
  }
  const double mass = areal_density * Area(*spec->face);
  if (!(mass <= kMaxMass)) {
    reader.Fail(which,
                "gives a mass of " + Compact(mass) + " kg (at most " + Compact(kMaxMass) + " kg)");
  }
  const Eigen::Vector2d c = Centroid(*spec->face);
  spec->part.mass = mass;
  spec->part.com = {c.x(), c.y(), -0.5 * t};
  given->mass = given->com = true;
  if (mass > kPlausibleMassMax) {
    reader.Warn("field '" + which + "': gives a mass of " + text::Significant(mass, 4) + " kg (" +
                text::Significant(areal_density, 4) + " kg/m^2 over " +
                text::Significant(Area(*spec->face), 4) +
                " m^2 of face): implausible for a part held by suction cups (more than " +
                Compact(kPlausibleMassMax) + " kg); check part.face's size and units.length");
  }
}

}  // namespace

PartGiven ReadPart(FieldReader& reader, const Json& v, DesignSpec* spec) {
  PartGiven given;
  const Json& part = reader.Object(v, "part");
  reader.RejectUnknown(
      part, "part",
      {"mass", "com", "inertia", "friction", "face", "areal_density", "density", "thickness"});
  const Json* mass = Find(part, "mass");
  const Json* com = Find(part, "com");
  if (mass) {
    spec->part.mass = reader.Positive(*mass, "part.mass", kMaxMass, " kg");
    if (spec->part.mass > kPlausibleMassMax) {
      reader.Warn("field 'part.mass': " + text::Significant(spec->part.mass, 4) +
                  " kg: implausible for a part held by suction cups (more than " +
                  Compact(kPlausibleMassMax) + " kg; masses are in kg)");
    }
  }
  if (com) {
    spec->part.com = reader.Point3(*com, "part.com");
  }
  given.mass = mass != nullptr;
  given.com = com != nullptr;
  if (const Json* in = Find(part, "inertia")) {
    spec->part.inertia = Inertia(reader, *in, "part.inertia");
  }
  if (const Json* f = Find(part, "friction")) {
    spec->hold.friction = reader.AtLeast(*f, "part.friction", 0.0, kMaxFactor);
  }
  if (const Json* face = Find(part, "face")) {
    spec->face = ReadFace(reader, *face, "part.face");
  }
  ReadMaterial(reader, part, spec, &given);
  spec->has_part = given.mass && given.com;
  return given;
}

}  // namespace holdfast::detail
