#pragma once
/// @file
/// The instance file of docs/outputs.md: part, cups, vacuum, load cases, safety factors.

#include <filesystem>
#include <string>
#include <string_view>

#include "holdfast/io/input_error.h"
#include "holdfast/optimize/design_spec.h"

namespace holdfast {

/// The instance file read into the design spec (optimize/design_spec.h): the parser below fills
/// a DesignSpec from the file's JSON, its lengths in metres and its angles in radians.
using Instance = DesignSpec;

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
/// An unknown field is an error naming it and the closest valid field ("unknown field (did you
/// mean 'acceleration'?)"); "note", "description" and "comment" are allowed in every object and
/// ignored. Sizes no gripped part or cup has (a face over 20 m or under 1 mm across, a cup over
/// 1 m or under 0.5 mm, a part over 10 t) and a missing `vacuum` (without cups) are warnings in
/// `warnings`, naming the likely unit mistake or the default taken.
/// `part` gives either `mass` and `com`, or the material: `areal_density` (kg/m^2) or `density`
/// (kg/m^3), with `thickness` (file length units); giving both kinds is an error naming the
/// field, and so is the material without `thickness`; `thickness` alone is kept as
/// `part_thickness` (layout.step's part). The inertia is never derived: give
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
