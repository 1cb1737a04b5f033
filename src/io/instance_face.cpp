// part.face of an instance: a polygon with holes and keep-outs, or a DXF drawing (ReadDxfFace)
// with keep-outs; validated (ValidateFace) and kept in metres.

#include <filesystem>
#include <string>
#include <system_error>

#include "holdfast/geometry/face.h"
#include "holdfast/io/dxf_face.h"
#include "holdfast/io/input_error.h"
#include "io/field_reader.h"
#include "io/instance_sections.h"
#include "text/number_text.h"

namespace holdfast::detail {
namespace {

// The advice for a DXF face `size` m across, read at `scale` m per drawing unit (from
// `scale_from`), that no gripped part has: the drawing unit that would make it plausible.
std::string ScaleHint(double size, double scale, const std::string& scale_from,
                      const std::string& path) {
  std::string hint =
      "the drawing is read at " + text::Significant(scale, 6) + " m per unit (" + scale_from + ")";
  if (const auto u = PlausibleUnit(size / scale, scale, kPlausibleFaceMin, kPlausibleFaceMax,
                                   /*inch=*/true)) {
    hint += ": if it is drawn in " + std::string(u->name) + ", give \"" + Field(path, "scale") +
            "\": " + text::Significant(u->metres, 6);
  }
  return hint;
}

// The face of part.face.dxf (outline and holes, in metres); its errors name the field. Its
// scale (m per drawing unit) and where it came from in `scale` and `scale_from`.
Face DxfFacePart(FieldReader& reader, const Json& obj, const Json& dxf, const std::string& path,
                 double* scale, std::string* scale_from) {
  const std::string dxf_path = Field(path, "dxf");
  const std::string file = reader.String(dxf, dxf_path);
  if (file.empty()) {
    reader.Fail(dxf_path, "must name a file");
  }
  DxfFaceOptions options;
  if (const Json* s = Find(obj, "scale")) {
    options.scale = reader.Positive(*s, Field(path, "scale"), kMaxLength, " m");
  }
  if (Find(obj, "holes")) {
    reader.Warn("field '" + Field(path, "holes") + "' applies only to 'outer'");
  }
  if (const Json* sub = Find(obj, "subtract_holes")) {
    options.subtract_holes = reader.Boolean(*sub, Field(path, "subtract_holes"));
  }
  if (const Json* layers = Find(obj, "ignore_layers")) {
    const std::string l_path = Field(path, "ignore_layers");
    const Json& list = reader.Array(*layers, l_path);
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::string prefix = reader.String(list[i], Item(l_path, i));
      if (prefix.empty()) {
        reader.Fail(Item(l_path, i), "must not be empty (it would ignore every layer)");
      }
      options.ignored_layer_prefixes.push_back(std::move(prefix));
    }
  }
  std::filesystem::path p(file);
  if (p.is_relative()) {
    p = reader.base_dir() / p;
  }
  std::error_code ec;
  const auto status = std::filesystem::status(p, ec);
  if (ec || !std::filesystem::exists(status)) {
    reader.Fail(dxf_path, "cannot read file '" + p.string() +
                              "': " + (ec ? ec.message() : std::string("no such file")));
  }
  if (std::filesystem::is_directory(status)) {
    reader.Fail(dxf_path, "cannot read file '" + p.string() + "': is a directory");
  }
  try {
    DxfFace read = ReadDxfFace(p, options);
    *scale = read.scale;
    *scale_from = read.scale_from;
    for (const std::string& w : read.warnings) {
      std::string warning = "field '" + dxf_path + "': ";
      warning += w;
      reader.Warn(warning);
    }
    return std::move(read.face);
  } catch (const InputError& e) {
    reader.Fail(dxf_path, e.what());
  }
}

}  // namespace

// part.face: a polygon with holes and keep-outs in file units, or a DXF file (its `scale` in m
// per drawing unit) with keep-outs in file units; validated (ValidateFace) and kept, in metres.
Face ReadFace(FieldReader& reader, const Json& v, const std::string& path) {
  const Json& obj = reader.Object(v, path);
  reader.RejectUnknown(
      obj, path, {"outer", "holes", "keep_out", "dxf", "scale", "ignore_layers", "subtract_holes"});
  const Json* outer = Find(obj, "outer");
  const Json* dxf = Find(obj, "dxf");
  if (outer && dxf) {
    reader.Fail(path, "give either 'outer' or 'dxf', not both");
  }
  if (!outer && !dxf) {
    reader.Fail(path, "needs 'outer' (a polygon [[x, y], ...]) or 'dxf' (a file)");
  }
  Face face;
  double dxf_scale = 0.0;  // m per drawing unit, for a DXF face
  std::string dxf_scale_from;
  face.source = reader.source() + ": " + path;
  if (outer) {
    face.outer = reader.Polygon(*outer, Field(path, "outer"));
    if (const Json* holes = Find(obj, "holes")) {
      const std::string holes_path = Field(path, "holes");
      const Json& list = reader.Array(*holes, holes_path);
      for (std::size_t i = 0; i < list.size(); ++i) {
        face.holes.push_back(reader.Polygon(list[i], Item(holes_path, i)));
      }
    }
    for (const char* key : {"scale", "ignore_layers", "subtract_holes"}) {
      if (Find(obj, key)) {
        reader.Warn("field '" + Field(path, key) + "' applies only to 'dxf'");
      }
    }
  } else {
    face = DxfFacePart(reader, obj, *dxf, path, &dxf_scale, &dxf_scale_from);
  }
  if (const Json* keep = Find(obj, "keep_out")) {
    const std::string keep_path = Field(path, "keep_out");
    const Json& list = reader.Array(*keep, keep_path);
    for (std::size_t i = 0; i < list.size(); ++i) {
      face.keep_outs.push_back(reader.Polygon(list[i], Item(keep_path, i)));
    }
  }
  FaceCheckOptions options;
  options.max_abs_coordinate = kMaxLength;
  options.message_unit = reader.length_unit();
  const FaceCheck check = ValidateFace(&face, options);
  for (const std::string& w : check.warnings) {  // "outer: 1 repeated ..."
    const std::size_t colon = w.find(": ");
    reader.Warn("field '" + Field(path, w.substr(0, colon)) + "'" + w.substr(colon));
  }
  if (!check.ok()) {
    reader.Fail(Field(path, check.field), check.problem);
  }
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& q : face.outer) {
    box.extend(q);
  }
  const double across = box.sizes().maxCoeff();
  reader.WarnImplausibleSize(
      path, "a gripped part's face", across, kPlausibleFaceMin, kPlausibleFaceMax,
      dxf ? ScaleHint(across, dxf_scale, dxf_scale_from, path) : std::string());
  return face;
}

}  // namespace holdfast::detail
