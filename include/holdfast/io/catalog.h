#pragma once
/// @file
/// The cup catalogue (`instances/catalog/cups.json`): named cups an instance may use instead of
/// giving a cup's geometry, and `holdfast catalog` lists.

#include <filesystem>
#include <string>
#include <vector>

#include "holdfast/model/cup.h"
#include "holdfast/optimize/design_spec.h"

namespace holdfast {

/// One catalogue cup: its lip centred at the origin at angle 0, its stiffness and rim.
struct CatalogEntry {
  std::string id;           ///< unique name, e.g. "flat-50"
  std::string family;       ///< "flat round", "oval (slot)", "bellows, 1.5 folds", ...
  std::string description;  ///< one line for people
  Cup cup;                  ///< lip = the effective (vacuum) contour; rim = footprint beyond it
  /// "vendor" (optional), "part_number" and "height" (required, file length units, > 0).
  CupHardware hardware;
};

struct Catalog {
  std::string source;                 ///< the file it was read from ("<built-in>" when embedded)
  std::string name;                   ///< the catalogue's "name"
  std::vector<CatalogEntry> entries;  ///< in file order
  /// The file's warnings ("FILE: message", e.g. a cup of implausible size), for the user.
  std::vector<std::string> warnings;
  /// The entry with this id, or nullptr.
  [[nodiscard]] const CatalogEntry* Find(const std::string& id) const;
};

/// `instances/catalog/cups.json` as it was when holdfast was built (embedded in the binary, so
/// it needs no file at run time). Parsed once.
const Catalog& BuiltinCatalog();

/// Reads a catalogue file: {"name", "units": {"length"}, "cups": [{"id", "family",
/// "description", "vendor", "part_number", "height", "outer_diameter" | "outer_size", shape and
/// geometry as an instance cup, "stiffness"}]}. `part_number` and `height` (the cup's height
/// above the part, file length units, > 0) are required: a catalogue lists cups one can order
/// and mount; `vendor` is optional. Throws InputError (file, field, problem) as LoadInstance
/// does; an id given twice or an outer size smaller than the lip is an error.
Catalog LoadCatalog(const std::filesystem::path& path);
/// The same from text; `source` names it in errors.
Catalog ParseCatalog(const std::string& text, const std::string& source);

/// A table for people: id, family, effective and outer size (mm), height (mm), area (cm^2),
/// stiffness, the vacuum force at 60 % of 101325 Pa (N), vendor and part number.
std::string CatalogTable(const Catalog& catalog);
/// The same as one JSON document.
std::string CatalogJson(const Catalog& catalog);

}  // namespace holdfast
