#pragma once
/// @file
/// The instance file of docs/outputs.md: part, cups, vacuum, load cases, safety factors.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/io/input_error.h"
#include "holdfast/model/cup.h"
#include "holdfast/model/evaluate.h"
#include "holdfast/model/load_case.h"
#include "holdfast/optimize/layout_objective.h"

namespace holdfast {

/// Everything `analyze` and `sweep` need, in SI units (lengths converted from `units.length`).
struct Instance {
  std::string name;          ///< "name", else the file stem
  std::string source;        ///< the file it was read from, as given
  double length_unit = 1.0;  ///< metres per unit of the file's lengths
  double p_atm = 101325.0;   ///< environment.p_atm, Pa
  double g = 9.81;           ///< environment.g, m/s^2
  PartProperties part;       ///< mass (kg), com (m), inertia (kg m^2)
  bool has_part = false;     ///< part.mass and part.com were given or derived (material)
  /// part.areal_density (or density * thickness) and part.thickness, when the file gives the
  /// material instead of mass and com. With a face, `part.mass` = areal_density * Area(face)
  /// and `part.com` = (Centroid(face), -thickness / 2); without one (a batch defaults file) the
  /// mass waits for each part's face.
  struct Material {
    double areal_density = 0.0;  ///< kg/m^2
    double thickness = 0.0;      ///< m
  };
  std::optional<Material> material;
  std::vector<Cup> cups;             ///< placed in the gripper frame
  HoldCriteria hold;                 ///< vacuum.level, part.friction, safety factors
  std::optional<double> vacuum_max;  ///< vacuum.max, the generator's best level
  std::vector<LoadCase> loads;       ///< every load case, sweeps expanded, in file order
  /// part.face in metres, validated and normalised (ValidateFace: outer counter-clockwise, holes
  /// clockwise, keep-outs counter-clockwise); from `outer`/`holes`/`keep_out` (file units) or
  /// from `dxf` (ReadDxfFace, `scale` m per drawing unit) plus `keep_out` (file units). Unset
  /// when the file gives no face.
  std::optional<Face> face;
  /// The `optimize` block: what `holdfast optimize` places (docs/outputs.md).
  struct OptimizeSpec {
    std::optional<Cup> cup;  ///< optimize.cup: an instance cup (catalogue or geometry)
    /// optimize.cup as an array: the cup types to choose from (one type: {cup}).
    std::vector<Cup> types;
    int count = 4;  ///< optimize.count, cups to place (the range's low end)
    /// optimize.count as "MIN..MAX" or [MIN, MAX]: the most cups tried (count when fixed).
    int count_max = 4;
    /// optimize.envelope: the gripper's envelope, a simple polygon the footprints must lie in
    /// (face coordinates, m, counter-clockwise); empty: none.
    std::vector<Eigen::Vector2d> envelope;
    /// optimize.angle_step_deg: step of the angles tried for cups that are not round, deg
    /// (0: each at its own angle). Default 30.
    double angle_step_deg = 30.0;
    LayoutObjective objective = LayoutObjective::kHold;  ///< optimize.objective
    double margin = 0.005;  ///< optimize.margin, m: footprint to face edges and holes
    double gap = 0.005;     ///< optimize.gap, m: between footprints
  };
  std::optional<OptimizeSpec> optimize;
  std::vector<std::string> warnings;  ///< unknown fields and other non-fatal remarks
};

/// Parses a cup count "N" or a range "MIN..MAX" (whole numbers in [1, 64], MIN <= MAX) into
/// lo and hi (equal for "N"). Returns false with the reason in `why`.
bool ParseCupCount(std::string_view text, int* lo, int* hi, std::string* why);

/// Reads and validates an instance file. Throws InputError (file, field, problem) for an
/// unreadable file, malformed JSON, a missing or mistyped field, a non-finite or out-of-range
/// number, an unknown shape or load type, or a lip that is not a simple curve.
///
/// `field` is a JSON path ("cups[1].diameter", "loads[0].sweep.step_deg"), empty when the whole
/// file is at fault (unreadable: "cannot read file: ..."; not JSON: "malformed JSON at line L,
/// column C: ..."). Defaults: name = the file stem, units.length "m" (or "mm", "cm": scales cup
/// sizes and centres, polygon lips, part.com and face coordinates; never masses, inertias,
/// wrenches or accelerations), p_atm = 101325 Pa, g = 9.81 m/s^2, cup center [0, 0],
/// angle_deg 0, stiffness 1, corner_radius min(size)/2, safety factors 1, load name "load<i>",
/// pose axis "x". vacuum.level is required when there are cups; pose, sweep and trajectory loads
/// require part.mass and part.com. Numbers beyond any physical gripper (lengths over 1e6 m, masses
/// over 1e9 kg, sweeps of more than 100000 steps, ...) are rejected rather than left to overflow.
/// Unknown fields are not errors: each adds "FILE: unknown field 'path' ignored" to `warnings`.
/// `part` gives either `mass` and `com`, or the material: `areal_density` (kg/m^2) or `density`
/// (kg/m^3), with `thickness` (file length units); giving both kinds is an error naming the
/// field, and so is the material without `thickness`. The inertia is never derived: give
/// `part.inertia` for loads that need it.
/// `part.face.dxf` may come with `ignore_layers`, a list of layer-name prefixes whose entities
/// are not read (DxfFaceOptions::ignored_layer_prefixes; e.g. "zone_" for the quality zones of
/// the BALDACCI hides, which are material, not holes), and `subtract_holes` (true: holes that
/// cross or touch the outline are cut out of it, DxfFaceOptions::subtract_holes).
/// `part.face` is validated whole (ValidateFace; a DXF face read with ReadDxfFace), its faults
/// named by field ("part.face.holes[1]: hole crosses the outline at (0.12, 0.05)", coordinates
/// in file units), and kept in `face`; `optimize` is only checked for form here.
Instance LoadInstance(const std::filesystem::path& path);

/// The same from text; `source` names it in errors; relative paths resolve against `base_dir`.
Instance ParseInstance(const std::string& text, const std::string& source,
                       const std::filesystem::path& base_dir = {});

}  // namespace holdfast
