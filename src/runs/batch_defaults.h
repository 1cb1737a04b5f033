#pragma once
// The batch's defaults file and the instance text of each part (internal to the runs): the
// defaults are an instance without a face (part.face may give only scale, ignore_layers and
// subtract_holes); a DXF part takes them around its face, a JSON part is merged over them
// (holdfast/runs/batch.h).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/runs/batch.h"
#include "io/field_reader.h"

namespace holdfast::detail {

// One part of the library: a JSON instance or a DXF face.
struct BatchPart {
  std::filesystem::path file;  // absolute
  std::string source;          // relative to DIR, generic form
  std::string name;            // folder under OUT
  bool dxf = false;
  std::optional<double> scale;  // from --scale, for a DXF face
};

// The defaults file as read: its document without part.face, and what part.face gave.
// What bugprone-exception-escape sees in it is nlohmann::json's own destructor, which destroys
// the document's containers and throws nothing.
// NOLINTNEXTLINE(bugprone-exception-escape)
struct BatchDefaults {
  std::filesystem::path file;
  Json doc;                     // without part.face
  std::optional<double> scale;  // part.face.scale
  Json ignore_layers;           // part.face.ignore_layers: non-empty strings
  bool subtract_holes = false;  // part.face.subtract_holes
};

// Reads the defaults file: a JSON object whose part.face gives only scale, ignore_layers and
// subtract_holes; its catalog made absolute. Throws InputError naming the field.
BatchDefaults ReadDefaults(const std::filesystem::path& file);

// The defaults on a stand-in face: every field parsed and checked as it will be for a part
// (CheckOptimizable included). Throws InputError.
Instance ParseDefaults(const BatchDefaults& d);

// The instance text of a part: the defaults with the DXF face, or the JSON instance merged over
// the defaults (null: none), the defaults' lengths in the instance's units. Relative file names
// become absolute so that instance.json can be run from OUT; the defaults' fields the instance
// replaces are warnings. Throws InputError.
std::string PartInstance(const BatchPart& part, const BatchDefaults* defaults,
                         const BatchOptions& o, std::vector<std::string>* warnings);

}  // namespace holdfast::detail
