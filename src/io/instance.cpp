#include "holdfast/io/instance.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "holdfast/geometry/face.h"
#include "holdfast/io/catalog.h"
#include "holdfast/io/dxf_face.h"
#include "io/input_file.h"

namespace holdfast {
namespace {

// Ordered, so that warnings about unknown fields come in the order of the file.
using Json = nlohmann::ordered_json;

// Bounds on the numbers of a sensible instance. Beyond them the model overflows or loses all
// precision (1e308 m squared is infinite) long before any physical gripper is described, so they
// are rejected as input errors rather than left to turn into NaN in a solve (exit 3).
constexpr double kMaxLength = 1e6;         // m: sizes and coordinates
constexpr double kMinSize = 1e-9;          // m: below this the lip moments underflow
constexpr double kMaxMass = 1e9;           // kg
constexpr double kMaxPressure = 1e9;       // Pa
constexpr double kMaxAcceleration = 1e6;   // m/s^2: g and the load's acceleration
constexpr double kMaxAngleDeg = 1e6;       // deg: beyond it sin/cos of the angle are noise
constexpr double kMaxWrench = 1e12;        // N, N m
constexpr double kMaxInertia = 1e12;       // kg m^2
constexpr double kMaxFactor = 1e6;         // dimensionless: stiffness, friction, safety factors
constexpr double kMinStiffness = 1e-6;     // relative; smaller makes the normal system singular
constexpr double kMaxSweepSteps = 100000;  // per sweep
constexpr std::size_t kMaxLoadCases = 1000000;  // over the whole file, sweeps expanded
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;

constexpr const char* kValidShapes =
    "circle, square, rectangle, rounded_rectangle, oval, slot, polygon";

// Shortest text that reads back to the same double: 0.05 -> "0.05", 1e308 -> "1e+308"; whole
// numbers of moderate size in full, 100000 rather than 1e+05.
std::string Num(double v) {
  if (std::isnan(v)) {
    return "nan";
  }
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  char buf[64];
  if (std::abs(v) < 1e7 && v == std::trunc(v)) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string Field(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// Error text of nlohmann is quoted back to the user: keep it on one printable line and short.
std::string Printable(std::string_view s, std::size_t max_len = 160) {
  std::string out;
  for (const unsigned char c : s) {
    if (out.size() >= max_len) {
      out += "...";
      break;
    }
    if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// Records where the parser gave up: nlohmann reports number overflow ("1e400") as an
// out_of_range exception without a position, but hands the position to a SAX handler.
class ErrorLocator : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    found = true;
    byte = position;
    what = ex.what();
    return false;
  }

  bool found = false;
  std::size_t byte = 0;  // characters read, the offending one included (nlohmann's count)
  std::string what;
};

// "syntax error while parsing value - unexpected end of input; ..." out of
// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ...".
std::string ShortReason(std::string what) {
  if (what.rfind("[json.exception.", 0) == 0) {
    const auto close = what.find("] ");
    if (close != std::string::npos) {
      what.erase(0, close + 2);
    }
  }
  if (what.rfind("parse error", 0) == 0) {
    const auto colon = what.find(": ");
    if (colon != std::string::npos) {
      what.erase(0, colon + 2);
    }
  }
  return Printable(what);
}

// The JSON document, or InputError "malformed JSON at line L, column C: reason".
Json ParseJson(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(source, "",
                     "malformed JSON at line 1, column 1: empty file (expected a JSON object)");
  }
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    ErrorLocator locator;
    Json::sax_parse(text, &locator);
    const std::size_t byte = locator.found ? locator.byte : 0;
    const std::string reason = ShortReason(locator.found ? locator.what : e.what());
    // The offending character is the last one read; past the end for a truncated file.
    const std::size_t idx = std::min(byte > 0 ? byte - 1 : 0, text.size());
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + idx, '\n');
    const std::size_t nl = idx == 0 ? std::string::npos : text.rfind('\n', idx - 1);
    const std::size_t column = nl == std::string::npos ? idx + 1 : idx - nl;
    throw InputError(source, "",
                     "malformed JSON at line " + std::to_string(line) + ", column " +
                         std::to_string(column) + ": " + reason);
  }
}

// Reads one instance document into an Instance. Every accessor checks the JSON type and the
// range before it converts, so no nlohmann type error can escape; Parse still converts one as a
// last resort, naming the field that was being read.
class InstanceParser {
 public:
  InstanceParser(std::string source, std::filesystem::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  Instance Parse(const Json& root) {
    try {
      return ParseRoot(root);
    } catch (const Json::exception& e) {
      Fail(current_, "unexpected JSON value: " + ShortReason(e.what()));
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const {
    throw InputError(source_, field, problem);
  }

  void Warn(const std::string& message) { inst_.warnings.push_back(source_ + ": " + message); }

  // Warns about every key of `obj` not in `known`: a typo must not pass silently, but a newer
  // file with more fields still reads.
  void WarnUnknown(const Json& obj, const std::string& path,
                   std::initializer_list<std::string_view> known) {
    for (const auto& [key, value] : obj.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        Warn("unknown field '" + Printable(Field(path, key)) + "' ignored");
      }
    }
  }

  static const Json* Find(const Json& obj, std::string_view key) {
    const auto it = obj.find(std::string(key));
    return it == obj.end() ? nullptr : &*it;
  }

  const Json& Require(const Json& obj, const std::string& path, std::string_view key,
                      const std::string& hint = {}) {
    const Json* v = Find(obj, key);
    if (!v) {
      Fail(Field(path, key), "is required" + hint);
    }
    return *v;
  }

  [[noreturn]] void TypeError(const Json& v, const std::string& path, std::string_view expected) {
    Fail(path, "expected " + std::string(expected) + ", got " + v.type_name());
  }

  const Json& Object(const Json& v, const std::string& path) {
    current_ = path;
    if (!v.is_object()) {
      TypeError(v, path, "an object");
    }
    return v;
  }

  const Json& Array(const Json& v, const std::string& path) {
    current_ = path;
    if (!v.is_array()) {
      TypeError(v, path, "an array");
    }
    return v;
  }

  std::string String(const Json& v, const std::string& path) {
    current_ = path;
    if (!v.is_string()) {
      TypeError(v, path, "a string");
    }
    return v.get<std::string>();
  }

  // A finite number with |v| <= max; `unit` names the bound's unit in the message.
  double Number(const Json& v, const std::string& path, double max = kMaxFactor,
                const std::string& unit = {}) {
    current_ = path;
    if (!v.is_number()) {
      TypeError(v, path, "a number");
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
      Fail(path, "must be a finite number (got " + Num(x) + ")");
    }
    if (std::abs(x) > max) {
      Fail(path, "is too large: magnitude at most " + Num(max) + unit + " (got " + Num(x) + ")");
    }
    return x;
  }

  double Positive(const Json& v, const std::string& path, double max,
                  const std::string& unit = {}) {
    const double x = Number(v, path, std::numeric_limits<double>::max());
    if (!(x > 0.0)) {
      Fail(path, "must be a positive number (got " + Num(x) + ")");
    }
    if (x > max) {
      Fail(path, "must be at most " + Num(max) + unit + " (got " + Num(x) + ")");
    }
    return x;
  }

  double InRange(const Json& v, const std::string& path, double lo, double hi) {
    const double x = Number(v, path, std::numeric_limits<double>::max());
    if (!(x >= lo && x <= hi)) {
      Fail(path, "must be in [" + Num(lo) + ", " + Num(hi) + "] (got " + Num(x) + ")");
    }
    return x;
  }

  double AtLeast(const Json& v, const std::string& path, double lo, double max) {
    const double x = Number(v, path, std::numeric_limits<double>::max());
    if (!(x >= lo)) {
      Fail(path, "must be a number >= " + Num(lo) + " (got " + Num(x) + ")");
    }
    if (x > max) {
      Fail(path, "must be at most " + Num(max) + " (got " + Num(x) + ")");
    }
    return x;
  }

  // " m" or " mm": the unit of the file's lengths, for bounds quoted in file units.
  std::string LengthUnitSuffix() const { return " " + unit_name_; }

  // A coordinate in file units, returned in metres.
  double Coordinate(const Json& v, const std::string& path) {
    return unit_ * Number(v, path, kMaxLength / unit_, LengthUnitSuffix());
  }

  // A cup size (side, diameter, ...) in file units, returned in metres.
  double Size(const Json& v, const std::string& path) {
    const double x = Positive(v, path, kMaxLength / unit_, LengthUnitSuffix());
    if (x * unit_ < kMinSize) {
      Fail(path, "is too small: at least " + Num(kMinSize / unit_) + LengthUnitSuffix() + " (got " +
                     Num(x) + ")");
    }
    return unit_ * x;
  }

  // An array of exactly n elements; `form` shows the expected shape, e.g. "[x, y]".
  const Json& Tuple(const Json& v, const std::string& path, std::size_t n, std::string_view form) {
    current_ = path;
    if (!v.is_array()) {
      Fail(path, "expected " + std::string(form) + ", got " + v.type_name());
    }
    if (v.size() != n) {
      Fail(path, "expected " + std::string(form) + ", got an array of " + std::to_string(v.size()) +
                     " element" + (v.size() == 1 ? "" : "s"));
    }
    return v;
  }

  Eigen::Vector2d Point2(const Json& v, const std::string& path) {
    const Json& a = Tuple(v, path, 2, "[x, y]");
    return {Coordinate(a[0], Item(path, 0)), Coordinate(a[1], Item(path, 1))};
  }

  Eigen::Vector3d Point3(const Json& v, const std::string& path) {
    const Json& a = Tuple(v, path, 3, "[x, y, z]");
    return {Coordinate(a[0], Item(path, 0)), Coordinate(a[1], Item(path, 1)),
            Coordinate(a[2], Item(path, 2))};
  }

  // At least three [x, y] points, in metres.
  std::vector<Eigen::Vector2d> Points(const Json& v, const std::string& path) {
    const Json& a = Array(v, path);
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      pts.push_back(Point2(a[i], Item(path, i)));
    }
    return pts;
  }

  double AngleDeg(const Json& v, const std::string& path) {
    return Number(v, path, kMaxAngleDeg, " deg");
  }

  Instance ParseRoot(const Json& root) {
    current_.clear();
    if (!root.is_object()) {
      Fail("", std::string("expected a JSON object at the top level, got ") + root.type_name());
    }
    WarnUnknown(
        root, "",
        {"name", "description", "units", "environment", "part", "catalog", "cups", "vacuum",
         "loads", "safety", "optimize", "search"});  // "search": written by optimize, ignored
    inst_.source = source_;
    inst_.name = std::filesystem::path(source_).stem().string();
    if (const Json* v = Find(root, "name")) {
      inst_.name = String(*v, "name");
      if (inst_.name.empty()) {
        Fail("name", "must not be empty");
      }
    }
    if (const Json* v = Find(root, "description")) {
      String(*v, "description");
    }
    if (const Json* v = Find(root, "units")) {
      ParseUnits(*v);
    }
    if (const Json* v = Find(root, "environment")) {
      ParseEnvironment(*v);
    }
    if (const Json* v = Find(root, "part")) {
      ParsePart(*v);
    }
    if (const Json* v = Find(root, "catalog")) {
      ParseCatalogField(*v);
    }
    if (const Json* v = Find(root, "cups")) {
      ParseCups(*v);
    }
    ParseVacuum(Find(root, "vacuum"));
    ApplyCupVacuumLevels();
    if (const Json* v = Find(root, "safety")) {
      ParseSafety(*v);
    }
    if (const Json* v = Find(root, "loads")) {
      ParseLoads(*v);
    }
    // Validated by the optimiser (a later issue); only its form is checked here.
    if (const Json* v = Find(root, "optimize")) {
      ParseOptimize(*v);
    }
    std::string why;
    if (!inst_.hold.IsValid(&why)) {
      Fail("", why);  // unreachable: every field checked above
    }
    return std::move(inst_);
  }

  void ParseUnits(const Json& v) {
    const Json& units = Object(v, "units");
    WarnUnknown(units, "units", {"length"});
    if (const Json* l = Find(units, "length")) {
      const std::string name = String(*l, "units.length");
      if (name == "m") {
        unit_ = 1.0;
      } else if (name == "cm") {
        unit_ = 0.01;
      } else if (name == "mm") {
        unit_ = 0.001;
      } else {
        Fail("units.length", "unknown length unit '" + Printable(name) + "' (valid: m, mm, cm)");
      }
      unit_name_ = name;
    }
    inst_.length_unit = unit_;
  }

  void ParseEnvironment(const Json& v) {
    const Json& env = Object(v, "environment");
    WarnUnknown(env, "environment", {"p_atm", "g"});
    if (const Json* p = Find(env, "p_atm")) {
      inst_.p_atm = Positive(*p, "environment.p_atm", kMaxPressure, " Pa");
    }
    if (const Json* g = Find(env, "g")) {
      inst_.g = Positive(*g, "environment.g", kMaxAcceleration, " m/s^2");
    }
  }

  void ParsePart(const Json& v) {
    const Json& part = Object(v, "part");
    WarnUnknown(
        part, "part",
        {"mass", "com", "inertia", "friction", "face", "areal_density", "density", "thickness"});
    const Json* mass = Find(part, "mass");
    const Json* com = Find(part, "com");
    if (mass) {
      inst_.part.mass = Positive(*mass, "part.mass", kMaxMass, " kg");
    }
    if (com) {
      inst_.part.com = Point3(*com, "part.com");
    }
    has_mass_ = mass != nullptr;
    has_com_ = com != nullptr;
    if (const Json* in = Find(part, "inertia")) {
      inst_.part.inertia = Inertia(*in, "part.inertia");
    }
    if (const Json* f = Find(part, "friction")) {
      inst_.hold.friction = AtLeast(*f, "part.friction", 0.0, kMaxFactor);
    }
    if (const Json* face = Find(part, "face")) {
      ParseFace(*face, "part.face");
    }
    ParseMaterial(part);
    inst_.has_part = has_mass_ && has_com_;
  }

  // part.areal_density (kg/m^2), or part.density (kg/m^3) times part.thickness, instead of
  // part.mass and part.com: mass = areal density * face area (holes out, keep-outs in), com =
  // the face centroid at z = -thickness / 2 (the face is the top of a plate of that thickness).
  void ParseMaterial(const Json& part) {
    const Json* areal = Find(part, "areal_density");
    const Json* density = Find(part, "density");
    const Json* thickness = Find(part, "thickness");
    if (!areal && !density) {
      if (thickness) {
        Warn("field 'part.thickness' is used only with areal_density or density");
      }
      return;
    }
    const std::string which = areal ? "part.areal_density" : "part.density";
    if (areal && density) {
      Fail("part.density", "give either areal_density (kg/m^2) or density (kg/m^3), not both");
    }
    if (has_mass_ || has_com_) {
      Fail(which, std::string("contradicts part.") + (has_mass_ ? "mass" : "com") +
                      ": give either mass and com, or the material (" + which.substr(5) +
                      " and thickness), not both");
    }
    if (!thickness) {
      Fail("part.thickness",
           "is required with " + which.substr(5) + " (the com is at -thickness/2)");
    }
    const double t = Size(*thickness, "part.thickness");
    material_.areal_density = areal ? Positive(*areal, which, kMaxMass, " kg/m^2")
                                    : Positive(*density, which, kMaxMass, " kg/m^3") * t;
    material_.thickness = t;
    inst_.material = Instance::Material{material_.areal_density, t};
    if (!inst_.face) {
      return;  // a defaults file: the mass comes with each part's face
    }
    const double mass = material_.areal_density * Area(*inst_.face);
    if (!(mass <= kMaxMass)) {
      Fail(which, "gives a mass of " + Num(mass) + " kg (at most " + Num(kMaxMass) + " kg)");
    }
    const Eigen::Vector2d c = Centroid(*inst_.face);
    inst_.part.mass = mass;
    inst_.part.com = {c.x(), c.y(), -0.5 * t};
    has_mass_ = has_com_ = true;
  }

  // kg m^2, never scaled by units.length; symmetric within 1e-9 of its largest entry.
  Eigen::Matrix3d Inertia(const Json& v, const std::string& path) {
    const Json& rows = Tuple(v, path, 3, "a 3x3 array [[Ixx, Ixy, Ixz], [...], [...]]");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string row_path = Item(path, r);
      const Json& row = Tuple(rows[r], row_path, 3, "a row of 3 numbers");
      for (int c = 0; c < 3; ++c) {
        m(r, c) = Number(row[c], Item(row_path, c), kMaxInertia, " kg m^2");
      }
    }
    const double scale = m.cwiseAbs().maxCoeff();
    for (int r = 0; r < 3; ++r) {
      for (int c = r + 1; c < 3; ++c) {
        if (std::abs(m(r, c) - m(c, r)) > 1e-9 * scale) {
          Fail(path, "must be symmetric: [" + std::to_string(r) + "][" + std::to_string(c) +
                         "] = " + Num(m(r, c)) + " but [" + std::to_string(c) + "][" +
                         std::to_string(r) + "] = " + Num(m(c, r)));
        }
      }
    }
    return 0.5 * (m + m.transpose());
  }

  // part.face: a polygon with holes and keep-outs in file units, or a DXF file (its `scale` in m
  // per drawing unit) with keep-outs in file units; validated (ValidateFace) and kept, in metres.
  void ParseFace(const Json& v, const std::string& path) {
    const Json& obj = Object(v, path);
    WarnUnknown(obj, path,
                {"outer", "holes", "keep_out", "dxf", "scale", "ignore_layers", "subtract_holes"});
    const Json* outer = Find(obj, "outer");
    const Json* dxf = Find(obj, "dxf");
    if (outer && dxf) {
      Fail(path, "give either 'outer' or 'dxf', not both");
    }
    if (!outer && !dxf) {
      Fail(path, "needs 'outer' (a polygon [[x, y], ...]) or 'dxf' (a file)");
    }
    Face face;
    face.source = source_ + ": " + path;
    if (outer) {
      face.outer = FacePolygon(*outer, Field(path, "outer"));
      if (const Json* holes = Find(obj, "holes")) {
        const std::string holes_path = Field(path, "holes");
        const Json& list = Array(*holes, holes_path);
        for (std::size_t i = 0; i < list.size(); ++i) {
          face.holes.push_back(FacePolygon(list[i], Item(holes_path, i)));
        }
      }
      for (const char* key : {"scale", "ignore_layers", "subtract_holes"}) {
        if (Find(obj, key)) {
          Warn("field '" + Field(path, key) + "' applies only to 'dxf'");
        }
      }
    } else {
      face = DxfFacePart(obj, *dxf, path);
    }
    if (const Json* keep = Find(obj, "keep_out")) {
      const std::string keep_path = Field(path, "keep_out");
      const Json& list = Array(*keep, keep_path);
      for (std::size_t i = 0; i < list.size(); ++i) {
        face.keep_outs.push_back(FacePolygon(list[i], Item(keep_path, i)));
      }
    }
    FaceCheckOptions options;
    options.max_abs_coordinate = kMaxLength;
    options.message_unit = unit_;
    const FaceCheck check = ValidateFace(&face, options);
    for (const std::string& w : check.warnings) {  // "outer: 1 repeated ..."
      const std::size_t colon = w.find(": ");
      Warn("field '" + Field(path, w.substr(0, colon)) + "'" + w.substr(colon));
    }
    if (!check.ok()) {
      Fail(Field(path, check.field), check.problem);
    }
    inst_.face = std::move(face);
  }

  // The face of part.face.dxf (outline and holes, in metres); its errors name the field.
  Face DxfFacePart(const Json& obj, const Json& dxf, const std::string& path) {
    const std::string dxf_path = Field(path, "dxf");
    const std::string file = String(dxf, dxf_path);
    if (file.empty()) {
      Fail(dxf_path, "must name a file");
    }
    DxfFaceOptions options;
    if (const Json* s = Find(obj, "scale")) {
      options.scale = Positive(*s, Field(path, "scale"), kMaxLength, " m");
    }
    if (Find(obj, "holes")) {
      Warn("field '" + Field(path, "holes") + "' applies only to 'outer'");
    }
    if (const Json* sub = Find(obj, "subtract_holes")) {
      current_ = Field(path, "subtract_holes");
      if (!sub->is_boolean()) {
        TypeError(*sub, current_, "true or false");
      }
      options.subtract_holes = sub->get<bool>();
    }
    if (const Json* layers = Find(obj, "ignore_layers")) {
      const std::string l_path = Field(path, "ignore_layers");
      const Json& list = Array(*layers, l_path);
      for (std::size_t i = 0; i < list.size(); ++i) {
        std::string prefix = String(list[i], Item(l_path, i));
        if (prefix.empty()) {
          Fail(Item(l_path, i), "must not be empty (it would ignore every layer)");
        }
        options.ignored_layer_prefixes.push_back(std::move(prefix));
      }
    }
    std::filesystem::path p(file);
    if (p.is_relative()) {
      p = base_dir_ / p;
    }
    std::error_code ec;
    const auto status = std::filesystem::status(p, ec);
    if (ec || !std::filesystem::exists(status)) {
      Fail(dxf_path, "cannot read file '" + p.string() +
                         "': " + (ec ? ec.message() : std::string("no such file")));
    }
    if (std::filesystem::is_directory(status)) {
      Fail(dxf_path, "cannot read file '" + p.string() + "': is a directory");
    }
    try {
      DxfFace read = ReadDxfFace(p, options);
      for (const std::string& w : read.warnings) {
        Warn("field '" + dxf_path + "': " + w);
      }
      return std::move(read.face);
    } catch (const InputError& e) {
      Fail(dxf_path, e.what());
    }
  }

  // At least three [x, y] points, in metres.
  Ring FacePolygon(const Json& v, const std::string& path) {
    auto pts = Points(v, path);
    if (pts.size() < 3) {
      Fail(path, "a polygon needs at least 3 points (got " + std::to_string(pts.size()) + ")");
    }
    return pts;
  }

  void ParseCups(const Json& v) {
    const Json& cups = Array(v, "cups");
    inst_.cups.reserve(cups.size());
    for (std::size_t i = 0; i < cups.size(); ++i) {
      inst_.cups.push_back(ParseCup(cups[i], Item("cups", i)));
    }
  }

  Cup ParseCup(const Json& v, const std::string& path) {
    const Json& obj = Object(v, path);
    if (const Json* id = Find(obj, "catalog")) {
      return CatalogCup(obj, *id, path);
    }
    const Json& shape_json =
        Require(obj, path, "shape", std::string(" (valid: ") + kValidShapes + ")");
    const std::string shape_name = String(shape_json, Field(path, "shape"));
    LipShape shape{};
    try {
      shape = LipShapeFromString(shape_name);
    } catch (const std::invalid_argument&) {
      Fail(Field(path, "shape"),
           "unknown shape '" + Printable(shape_name) + "' (valid: " + kValidShapes + ")");
    }
    switch (shape) {
      case LipShape::kCircle:
        WarnUnknown(obj, path,
                    {"shape", "center", "angle_deg", "stiffness", "name", "diameter", "radius",
                     "vacuum_level"});
        break;
      case LipShape::kSquare:
        WarnUnknown(obj, path,
                    {"shape", "center", "angle_deg", "stiffness", "name", "side", "vacuum_level"});
        break;
      case LipShape::kRectangle:
        WarnUnknown(obj, path,
                    {"shape", "center", "angle_deg", "stiffness", "name", "size", "vacuum_level"});
        break;
      case LipShape::kRoundedRectangle:
        WarnUnknown(obj, path,
                    {"shape", "center", "angle_deg", "stiffness", "name", "size", "corner_radius",
                     "vacuum_level"});
        break;
      case LipShape::kPolygon:
        WarnUnknown(obj, path,
                    {"shape", "center", "angle_deg", "stiffness", "name", "lip", "vacuum_level"});
        break;
    }

    const auto [center, angle] = Placement(obj, path);
    double stiffness = 1.0;
    if (const Json* k = Find(obj, "stiffness")) {
      const std::string k_path = Field(path, "stiffness");
      stiffness = Positive(*k, k_path, kMaxFactor);
      if (stiffness < kMinStiffness) {
        Fail(k_path,
             "is too small: at least " + Num(kMinStiffness) + " (got " + Num(stiffness) + ")");
      }
    }
    std::string name;
    if (const Json* n = Find(obj, "name")) {
      name = String(*n, Field(path, "name"));
    }
    CupVacuumLevel(obj, path);

    // Lip errors on a polygon are about its vertex list; on the other shapes about the cup.
    const std::string lip_path = shape == LipShape::kPolygon ? Field(path, "lip") : path;
    try {
      Cup cup{MakeLip(obj, path, shape, center, angle), stiffness, std::move(name)};
      const double area = cup.lip.Area();
      if (!(std::isfinite(area) && area > 0.0) || !(cup.lip.Radius() >= kMinSize)) {
        Fail(lip_path, "lip is too small or degenerate (area " + Num(area) + " m^2)");
      }
      return cup;
    } catch (const std::invalid_argument& e) {  // GeometryError
      Fail(lip_path, e.what());
    }
  }

  // A cup's "center" (file units, default [0, 0]) and "angle_deg" (default 0), in m and rad.
  std::pair<Eigen::Vector2d, double> Placement(const Json& obj, const std::string& path) {
    Eigen::Vector2d center = Eigen::Vector2d::Zero();
    if (const Json* c = Find(obj, "center")) {
      center = Point2(*c, Field(path, "center"));
    }
    double angle = 0.0;
    if (const Json* a = Find(obj, "angle_deg")) {
      angle = AngleDeg(*a, Field(path, "angle_deg")) * std::numbers::pi / 180.0;
    }
    return {center, angle};
  }

  // A cup's own vacuum circuit, "vacuum_level" (fraction of p_atm): remembered with the cup's
  // index and turned into Cup::vacuum_ratio once vacuum.level is known (ApplyCupVacuumLevels).
  void CupVacuumLevel(const Json& obj, const std::string& path) {
    if (const Json* l = Find(obj, "vacuum_level")) {
      cup_levels_.push_back(
          {inst_.cups.size(), InRange(*l, Field(path, "vacuum_level"), 0.0, 1.0)});
    }
  }

  void ApplyCupVacuumLevels() {
    for (const auto& [index, level] : cup_levels_) {
      const std::string path = Field(Item("cups", index), "vacuum_level");
      if (!(inst_.hold.vacuum_level > 0.0)) {
        Fail(path, "needs vacuum.level > 0: a cup's own level is taken relative to it");
      }
      inst_.cups[index].vacuum_ratio = level / inst_.hold.vacuum_level;
    }
  }

  // {"catalog": "flat-50", "center", "angle_deg", "name", "vacuum_level"}: a cup of the
  // catalogue placed on the gripper.
  Cup CatalogCup(const Json& obj, const Json& id_json, const std::string& path) {
    const std::string id_path = Field(path, "catalog");
    const std::string id = String(id_json, id_path);
    if (Find(obj, "shape")) {
      Fail(path, "give either 'catalog' (a catalogue cup) or 'shape' (its geometry), not both");
    }
    WarnUnknown(obj, path, {"catalog", "center", "angle_deg", "name", "vacuum_level"});
    const Catalog& catalog = catalog_ ? *catalog_ : BuiltinCatalog();
    const CatalogEntry* entry = catalog.Find(id);
    if (!entry) {
      std::string some;
      for (std::size_t k = 0; k < catalog.entries.size() && k < 4; ++k) {
        some += (k ? ", " : "") + catalog.entries[k].id;
      }
      Fail(id_path, "unknown catalogue cup '" + Printable(id) + "' in " + catalog.source +
                        " (e.g. " + some + "; `holdfast catalog` lists them all)");
    }
    const auto [center, angle] = Placement(obj, path);
    Cup cup = entry->cup;
    const Eigen::Matrix2d q = Eigen::Rotation2Dd(angle).toRotationMatrix();
    cup.lip = cup.lip.Transformed(q, center);
    cup.name = entry->id;
    if (const Json* n = Find(obj, "name")) {
      cup.name = String(*n, Field(path, "name"));
    }
    CupVacuumLevel(obj, path);
    return cup;
  }

  Lip MakeLip(const Json& obj, const std::string& path, LipShape shape,
              const Eigen::Vector2d& center, double angle) {
    switch (shape) {
      case LipShape::kCircle: {
        const Json* d = Find(obj, "diameter");
        const Json* r = Find(obj, "radius");
        if (d && r) {
          Fail(path, "give either 'diameter' or 'radius' of a circle, not both");
        }
        if (!d && !r) {
          Fail(Field(path, "diameter"), "is required for a circle (or 'radius')");
        }
        const double radius =
            d ? 0.5 * Size(*d, Field(path, "diameter")) : Size(*r, Field(path, "radius"));
        return Lip::Circle(radius, center);
      }
      case LipShape::kSquare:
        return Lip::Square(Size(Require(obj, path, "side"), Field(path, "side")), center, angle);
      case LipShape::kRectangle:
        return Lip::Rectangle(RectSize(obj, path), center, angle);
      case LipShape::kRoundedRectangle: {
        const Eigen::Vector2d size = RectSize(obj, path);
        const double half_min = 0.5 * size.minCoeff();
        double r = half_min;  // an oval (slot cup) by default
        if (const Json* c = Find(obj, "corner_radius")) {
          const std::string c_path = Field(path, "corner_radius");
          const double given = Number(*c, c_path, kMaxLength / unit_, LengthUnitSuffix());
          r = given * unit_;
          if (!(r >= 0.0 && r <= half_min * (1.0 + 1e-12))) {
            Fail(c_path, "must be in [0, min(size)/2] = [0, " + Num(half_min / unit_) + "] (got " +
                             Num(given) + ")");
          }
          r = std::min(r, half_min);
        }
        return Lip::RoundedRectangle(size, r, center, angle);
      }
      case LipShape::kPolygon: {
        const std::string lip_path = Field(path, "lip");
        const auto pts =
            Points(Require(obj, path, "lip", " for a polygon: [[x, y], ...]"), lip_path);
        if (pts.size() < 3) {
          Fail(lip_path,
               "a polygon lip needs at least 3 vertices (got " + std::to_string(pts.size()) + ")");
        }
        return Lip::Polygon(pts, center, angle);
      }
    }
    Fail(path, "unhandled shape");  // unreachable: every LipShape is listed
  }

  Eigen::Vector2d RectSize(const Json& obj, const std::string& path) {
    const std::string size_path = Field(path, "size");
    const Json& a =
        Tuple(Require(obj, path, "size", ": [width, height]"), size_path, 2, "[width, height]");
    return {Size(a[0], Item(size_path, 0)), Size(a[1], Item(size_path, 1))};
  }

  void ParseVacuum(const Json* v) {
    if (!v) {
      if (!inst_.cups.empty()) {
        Fail("vacuum", "is required when there are cups: {\"level\": ...}");
      }
      return;
    }
    const Json& vac = Object(*v, "vacuum");
    WarnUnknown(vac, "vacuum", {"level", "max"});
    const Json* level = Find(vac, "level");
    if (!level && !inst_.cups.empty()) {
      Fail("vacuum.level", "is required when there are cups (a fraction of p_atm in [0, 1])");
    }
    if (level) {
      inst_.hold.vacuum_level = InRange(*level, "vacuum.level", 0.0, 1.0);
    }
    if (const Json* m = Find(vac, "max")) {
      inst_.vacuum_max = InRange(*m, "vacuum.max", 0.0, 1.0);
      if (level && inst_.hold.vacuum_level > *inst_.vacuum_max) {
        Warn("vacuum.level " + Num(inst_.hold.vacuum_level) + " is above vacuum.max " +
             Num(*inst_.vacuum_max));
      }
    }
  }

  void ParseSafety(const Json& v) {
    const Json& s = Object(v, "safety");
    WarnUnknown(s, "safety", {"detach", "slip"});
    if (const Json* d = Find(s, "detach")) {
      inst_.hold.safety_detach = AtLeast(*d, "safety.detach", 1.0, kMaxFactor);
    }
    if (const Json* d = Find(s, "slip")) {
      inst_.hold.safety_slip = AtLeast(*d, "safety.slip", 1.0, kMaxFactor);
    }
  }

  void ParseLoads(const Json& v) {
    const Json& loads = Array(v, "loads");
    // Case name -> the load entry it came from: results and "worst" are reported by name.
    std::unordered_map<std::string, std::string> used;
    for (std::size_t i = 0; i < loads.size(); ++i) {
      const std::string path = Item("loads", i);
      const std::size_t first = inst_.loads.size();
      ParseLoad(loads[i], path, i);
      for (std::size_t k = first; k < inst_.loads.size(); ++k) {
        const auto [it, fresh] = used.emplace(inst_.loads[k].name, path);
        if (!fresh) {
          Fail(Field(path, "name"), "load case '" + Printable(inst_.loads[k].name) +
                                        "' is already defined by " + it->second);
        }
      }
    }
  }

  // Bounds of the motion fields beyond any physical handling (as the constants above).
  static constexpr double kMaxAngularVelocity = 1e5;      // rad/s
  static constexpr double kMaxAngularAcceleration = 1e8;  // rad/s^2
  static constexpr double kMaxSpeed = 1e4;                // m/s
  static constexpr double kMaxDuration = 1e9;             // s, of a straight move

  void ParseLoad(const Json& v, const std::string& path, std::size_t index) {
    const Json& obj = Object(v, path);
    constexpr std::array<std::string_view, 4> kKinds = {"wrench", "pose", "sweep", "trajectory"};
    constexpr const char* kOneOf = "'wrench', 'pose', 'sweep' or 'trajectory'";
    std::vector<std::string> kinds;
    for (const auto kind : kKinds) {
      if (Find(obj, kind)) {
        kinds.push_back(std::string(kind));
      }
    }
    if (kinds.empty()) {
      std::string others;
      for (const auto& [key, value] : obj.items()) {
        if (key != "name" && !IsMotionKey(key)) {
          others += (others.empty() ? "" : ", ") + ("'" + Printable(key) + "'");
        }
      }
      Fail(path, std::string("unknown load type: expected exactly one of ") + kOneOf +
                     (others.empty() ? std::string() : " (got " + others + ")"));
    }
    if (kinds.size() > 1) {
      std::string list = "'" + kinds[0] + "'";
      for (std::size_t k = 1; k < kinds.size(); ++k) {
        list += " and '" + kinds[k] + "'";
      }
      Fail(path, "has " + list + ": give exactly one of " + kOneOf);
    }
    WarnUnknown(obj, path,
                {"name", "wrench", "pose", "sweep", "trajectory", "acceleration",
                 "acceleration_frame", "omega", "alpha", "angular_frame", "rotation_center"});

    std::string name = "load" + std::to_string(index);
    if (const Json* n = Find(obj, "name")) {
      name = String(*n, Field(path, "name"));
      if (name.empty()) {
        Fail(Field(path, "name"), "must not be empty");
      }
    }
    const std::string& kind = kinds[0];
    const std::string kind_path = Field(path, kind);
    const Json& body = *Find(obj, kind);

    if (kind == "wrench" || kind == "trajectory") {
      for (const auto key : kMotionKeys) {
        if (Find(obj, key)) {
          Fail(Field(path, key),
               std::string("applies only to a 'pose' or a 'sweep' load") +
                   (kind == "trajectory" ? " (give it in each waypoint of a trajectory)" : ""));
        }
      }
    }
    if (kind == "wrench") {
      const Json& a = Tuple(body, kind_path, 6, "[Fx, Fy, Fz, Tx, Ty, Tz]");
      std::array<double, 6> w{};
      // N and N m: never scaled by units.length.
      for (std::size_t k = 0; k < 6; ++k) {
        w[k] = Number(a[k], Item(kind_path, k), kMaxWrench, k < 3 ? " N" : " N m");
      }
      LoadCase c;
      c.name = name;
      c.wrench = Wrench::FromArray(w);
      AddCases({std::move(c)});
      return;
    }

    if (!inst_.has_part) {
      std::string missing = !has_mass_ && !has_com_ ? "part.mass and part.com"
                            : !has_mass_            ? "part.mass"
                                                    : "part.com";
      Fail(kind_path,
           "a " + kind + " load needs part.mass and part.com (missing: " + missing + ")");
    }
    if (kind == "trajectory") {
      ParseTrajectory(body, kind_path, name);
      return;
    }
    const Json& spec = Object(body, kind_path);
    if (kind == "pose") {
      WarnUnknown(spec, kind_path,
                  {"axis", "angle_deg", "rpy_deg", "matrix", "acceleration", "acceleration_frame",
                   "omega", "alpha", "angular_frame", "rotation_center"});
      const Motion motion =
          ParseMotion(spec, kind_path, &obj, path, ParseOrientation(spec, kind_path, true));
      AddCases({MakeMotionCase(name, inst_.part, motion, inst_.g)});
      return;
    }
    ParseSweep(obj, path, spec, kind_path, name);
  }

  // The fields of a state of motion (Motion), in a pose, a sweep or a waypoint; in a pose or a
  // sweep they may instead be given at the load's level.
  static constexpr std::array<std::string_view, 6> kMotionKeys = {
      "acceleration", "omega", "alpha", "acceleration_frame", "angular_frame", "rotation_center"};

  static bool IsMotionKey(std::string_view key) {
    return std::find(kMotionKeys.begin(), kMotionKeys.end(), key) != kMotionKeys.end();
  }

  // The gripper's orientation in `spec`: "angle_deg" about "axis" (default "x"), "rpy_deg"
  // [roll, pitch, yaw] or "matrix" (3x3, gripper frame to world); at most one form. Without any,
  // the identity, or an error naming angle_deg when `required`. "axis" alone needs "angle_deg".
  Orientation ParseOrientation(const Json& spec, const std::string& path, bool required,
                               bool angle_swept = false) {
    const Json* axis = Find(spec, "axis");
    const Json* angle = Find(spec, "angle_deg");
    const Json* rpy = Find(spec, "rpy_deg");
    const Json* matrix = Find(spec, "matrix");
    std::vector<std::string> forms;
    if (axis || angle) {
      forms.emplace_back(angle ? "'angle_deg'" : "'axis'");
    }
    if (rpy) {
      forms.emplace_back("'rpy_deg'");
    }
    if (matrix) {
      forms.emplace_back("'matrix'");
    }
    if (forms.size() > 1) {
      Fail(path, "has " + forms[0] + " and " + forms[1] +
                     ": give one orientation, 'angle_deg' (about 'axis'), 'rpy_deg' or 'matrix'");
    }
    Orientation o;
    if (rpy) {
      const std::string rpy_path = Field(path, "rpy_deg");
      const Json& a = Tuple(*rpy, rpy_path, 3, "[roll, pitch, yaw] in deg");
      o.form = Orientation::Form::kRollPitchYaw;
      for (int k = 0; k < 3; ++k) {
        o.rpy_deg[k] = AngleDeg(a[k], Item(rpy_path, k));
      }
      return o;
    }
    if (matrix) {
      o.form = Orientation::Form::kMatrix;
      o.matrix = RotationMatrix(*matrix, Field(path, "matrix"));
      return o;
    }
    if (axis) {
      o.axis = Axis(*axis, Field(path, "axis"));
    }
    const std::string angle_path = Field(path, "angle_deg");
    if (angle_swept) {
      if (angle) {
        Fail(angle_path, "is what this sweep varies: give 'from', 'to' and 'step' only");
      }
    } else if (angle) {
      o.angle_deg = AngleDeg(*angle, angle_path);
    } else if (required) {
      Fail(angle_path, "is required (or give the orientation as 'rpy_deg' or 'matrix')");
    } else if (axis) {
      Fail(angle_path, "is required with 'axis'");
    }
    return o;
  }

  // A 3x3 rotation, gripper frame to world: rows of 3 numbers, orthonormal with determinant +1
  // within 1e-6.
  Eigen::Matrix3d RotationMatrix(const Json& v, const std::string& path) {
    const Json& rows = Tuple(v, path, 3, "a 3x3 array [[r11, r12, r13], [...], [...]]");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string row_path = Item(path, r);
      const Json& row = Tuple(rows[r], row_path, 3, "a row of 3 numbers");
      for (int c = 0; c < 3; ++c) {
        m(r, c) = Number(row[c], Item(row_path, c));
      }
    }
    std::string why;
    if (!IsRotation(m, 1e-6, &why)) {
      Fail(path, "is not a rotation matrix: it " + why + " (gripper frame to world)");
    }
    return m;
  }

  Eigen::Vector3d Vector3(const Json& v, const std::string& path, std::string_view form, double max,
                          const std::string& unit) {
    const Json& a = Tuple(v, path, 3, form);
    Eigen::Vector3d out;
    for (int k = 0; k < 3; ++k) {
      out[k] = Number(a[k], Item(path, k), max, unit);
    }
    return out;
  }

  Frame FrameName(const Json& v, const std::string& path) {
    const std::string s = String(v, path);
    try {
      return FrameFromString(s);
    } catch (const std::invalid_argument&) {
      Fail(path, "unknown frame '" + Printable(s) + "' (valid: \"world\", \"gripper\")");
    }
  }

  // omega and alpha turn the part's inertia into a load: without it they would silently add
  // nothing.
  void RequireInertia(const std::string& path) {
    if (inst_.part.inertia.isZero(0.0)) {
      Fail(path,
           "needs part.inertia (the inertia tensor about G in gripper axes, kg m^2), which is "
           "missing or zero");
    }
  }

  // The state of motion in `spec` (at `path`) with `orientation`. With `outer` (the load's
  // object, at `outer_path`) each motion field may be given there instead, not in both.
  // Accelerations are m/s^2, rates rad/s and rad/s^2: never scaled by units.length; the
  // rotation centre is a point, in file units.
  Motion ParseMotion(const Json& spec, const std::string& path, const Json* outer,
                     const std::string& outer_path, const Orientation& orientation) {
    Motion m;
    m.orientation = orientation;
    auto field = [&](std::string_view key, std::string* where) -> const Json* {
      const Json* a = outer ? Find(*outer, key) : nullptr;
      const Json* b = Find(spec, key);
      if (a && b) {
        Fail(Field(outer_path, key), "is given twice: both here and in " + Field(path, key));
      }
      *where = a ? Field(outer_path, key) : Field(path, key);
      return a ? a : b;
    };
    std::string where;
    if (const Json* a = field("acceleration", &where)) {
      m.acceleration = Vector3(*a, where, "[ax, ay, az]", kMaxAcceleration, " m/s^2");
    }
    if (const Json* f = field("acceleration_frame", &where)) {
      m.acceleration_frame = FrameName(*f, where);
    }
    if (const Json* w = field("omega", &where)) {
      m.omega = Vector3(*w, where, "[wx, wy, wz]", kMaxAngularVelocity, " rad/s");
      RequireInertia(where);
    }
    if (const Json* a = field("alpha", &where)) {
      m.alpha = Vector3(*a, where, "[ax, ay, az]", kMaxAngularAcceleration, " rad/s^2");
      RequireInertia(where);
    }
    if (const Json* f = field("angular_frame", &where)) {
      m.angular_frame = FrameName(*f, where);
    }
    if (const Json* c = field("rotation_center", &where)) {
      m.rotation_center = Point3(*c, where);
    }
    return m;
  }

  // Sweep bound `key` ("from", "to" or "step") of parameter p, in its unit: for an angle also
  // as "KEY_deg" (the only spelling of the default angle sweep's messages).
  double SweepBound(const Json& spec, const std::string& path, std::string_view key,
                    SweepParameter p, bool parameter_given, std::string* where) {
    const std::string deg_key = std::string(key) + "_deg";
    const bool angle = IsOrientationParameter(p);
    const Json* plain = Find(spec, key);
    const Json* deg = Find(spec, deg_key);
    if (deg && !angle) {
      Fail(Field(path, deg_key), "is for an angle: give '" + std::string(key) + "' in " +
                                     std::string(SweepParameterUnit(p)) + " for '" +
                                     std::string(ToString(p)) + "'");
    }
    if (plain && deg) {
      Fail(path, "has '" + std::string(key) + "' and '" + deg_key + "': give one");
    }
    if (!plain && !deg) {
      Fail(Field(path, angle && !parameter_given ? deg_key : std::string(key)), "is required");
    }
    *where = Field(path, plain ? std::string(key) : deg_key);
    const std::string unit = " " + std::string(SweepParameterUnit(p));
    const double max = angle                                 ? kMaxAngleDeg
                       : p <= SweepParameter::kAccelerationZ ? kMaxAcceleration
                       : p <= SweepParameter::kOmegaZ        ? kMaxAngularVelocity
                                                             : kMaxAngularAcceleration;
    const Json& v = plain ? *plain : *deg;
    return key == "step" ? Positive(v, *where, max, unit) : Number(v, *where, max, unit);
  }

  // "sweep": the pose angle by default (from_deg, to_deg, step_deg), or any SweepParameter
  // named by "parameter" (from, to, step in its unit), over a base state of motion given as
  // in a pose (its orientation optional).
  void ParseSweep(const Json& obj, const std::string& path, const Json& spec,
                  const std::string& kind_path, const std::string& name) {
    WarnUnknown(spec, kind_path,
                {"parameter", "from", "to", "step", "from_deg", "to_deg", "step_deg", "axis",
                 "angle_deg", "rpy_deg", "matrix", "acceleration", "acceleration_frame", "omega",
                 "alpha", "angular_frame", "rotation_center"});
    SweepParameter p = SweepParameter::kAngle;
    const Json* parameter = Find(spec, "parameter");
    const std::string p_path = Field(kind_path, "parameter");
    if (parameter) {
      const std::string s = String(*parameter, p_path);
      try {
        p = SweepParameterFromString(s);
      } catch (const std::invalid_argument&) {
        Fail(p_path, "unknown sweep parameter '" + Printable(s) +
                         "' (valid: " + SweepParameterNames() + ")");
      }
    }
    const bool rpy_parameter = IsOrientationParameter(p) && p != SweepParameter::kAngle;
    if (p == SweepParameter::kAngle) {
      for (const char* key : {"rpy_deg", "matrix"}) {
        if (Find(spec, key)) {
          Fail(Field(kind_path, key),
               "does not go with a sweep of the angle about 'axis' (sweep "
               "'roll', 'pitch' or 'yaw' to turn an rpy_deg orientation)");
        }
      }
    } else if (rpy_parameter) {
      for (const char* key : {"axis", "angle_deg", "matrix"}) {
        if (Find(spec, key)) {
          Fail(Field(kind_path, key), "does not go with a sweep of '" + std::string(ToString(p)) +
                                          "': give the other angles as 'rpy_deg'");
        }
      }
    }
    Orientation orientation = ParseOrientation(spec, kind_path, false, p == SweepParameter::kAngle);
    if (rpy_parameter) {
      orientation.form = Orientation::Form::kRollPitchYaw;
    }
    const Motion base = ParseMotion(spec, kind_path, &obj, path, orientation);
    if (IsAngularParameter(p)) {
      RequireInertia(p_path);
    }

    std::string from_path, to_path, step_path;
    const double from = SweepBound(spec, kind_path, "from", p, parameter, &from_path);
    const double to = SweepBound(spec, kind_path, "to", p, parameter, &to_path);
    const double step = SweepBound(spec, kind_path, "step", p, parameter, &step_path);
    const double steps = std::abs(to - from) / step;
    if (steps > kMaxSweepSteps * (1.0 + 1e-12)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.0f", std::floor(steps));
      Fail(step_path, "gives " + std::string(buf) + " steps from " + Num(from) + " to " + Num(to) +
                          " " + std::string(SweepParameterUnit(p)) + " (at most " +
                          Num(kMaxSweepSteps) + ")");
    }
    try {
      AddCases(ExpandSweep(name, inst_.part, base, p, from, to, step, inst_.g));
    } catch (const std::invalid_argument& e) {  // unreachable: the bounds are checked above
      Fail(kind_path, e.what());
    }
  }

  // "trajectory": a list of waypoints, {"waypoints": [...]}, or {"straight": {...}}.
  void ParseTrajectory(const Json& v, const std::string& path, const std::string& name) {
    current_ = path;
    if (v.is_array()) {
      ParseWaypoints(v, path, name);
      return;
    }
    if (!v.is_object()) {
      TypeError(v, path, "a list of waypoints, {\"waypoints\": [...]} or {\"straight\": {...}}");
    }
    WarnUnknown(v, path, {"waypoints", "straight"});
    const Json* waypoints = Find(v, "waypoints");
    const Json* straight = Find(v, "straight");
    if (waypoints && straight) {
      Fail(path, "has 'waypoints' and 'straight': give one");
    }
    if (!waypoints && !straight) {
      Fail(path, "needs 'waypoints' (a list of states of motion) or 'straight' (a move)");
    }
    if (waypoints) {
      ParseWaypoints(*waypoints, Field(path, "waypoints"), name);
    } else {
      ParseStraight(*straight, Field(path, "straight"), name);
    }
  }

  void ParseWaypoints(const Json& v, const std::string& path, const std::string& name) {
    const Json& list = Array(v, path);
    if (list.empty()) {
      Fail(path, "has no waypoints: give at least one {orientation, acceleration, omega, alpha}");
    }
    std::vector<Waypoint> waypoints;
    waypoints.reserve(list.size());
    std::unordered_map<std::string, std::string> labels;  // label -> the waypoint that has it
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string wp_path = Item(path, i);
      const Json& w = Object(list[i], wp_path);
      WarnUnknown(w, wp_path,
                  {"name", "axis", "angle_deg", "rpy_deg", "matrix", "velocity", "acceleration",
                   "acceleration_frame", "omega", "alpha", "angular_frame", "rotation_center"});
      Waypoint wp;
      if (const Json* n = Find(w, "name")) {
        const std::string n_path = Field(wp_path, "name");
        wp.label = String(*n, n_path);
        if (wp.label.empty()) {
          Fail(n_path, "must not be empty");
        }
      }
      const std::string label = wp.label.empty() ? std::to_string(i) : wp.label;
      if (const auto [it, fresh] = labels.emplace(label, wp_path); !fresh) {
        Fail(Field(wp_path, "name"),
             "waypoint '" + Printable(label) + "' is already named by " + it->second);
      }
      // A rigid body's load depends on its accelerations, not on its velocity: checked, unused.
      if (const Json* vel = Find(w, "velocity")) {
        Vector3(*vel, Field(wp_path, "velocity"), "[vx, vy, vz]", kMaxSpeed, " m/s");
      }
      wp.motion = ParseMotion(w, wp_path, nullptr, {}, ParseOrientation(w, wp_path, false));
      waypoints.push_back(std::move(wp));
    }
    AddCases(ExpandWaypoints(name, inst_.part, waypoints, inst_.g));
  }

  // {"from": [x, y, z], "to": [x, y, z]} (file units, world frame), "v_max" (m/s), "a_max"
  // (m/s^2), "samples" (2 to 100000, default 11), and an orientation (default the identity).
  void ParseStraight(const Json& v, const std::string& path, const std::string& name) {
    const Json& s = Object(v, path);
    WarnUnknown(
        s, path,
        {"from", "to", "v_max", "a_max", "samples", "axis", "angle_deg", "rpy_deg", "matrix"});
    StraightMove move;
    move.from = Point3(Require(s, path, "from", ": [x, y, z]"), Field(path, "from"));
    move.to = Point3(Require(s, path, "to", ": [x, y, z]"), Field(path, "to"));
    if (!((move.to - move.from).norm() > 0.0)) {
      Fail(Field(path, "to"), "is the same point as 'from': a straight move needs a distance");
    }
    move.v_max = Positive(Require(s, path, "v_max"), Field(path, "v_max"), kMaxSpeed, " m/s");
    move.a_max =
        Positive(Require(s, path, "a_max"), Field(path, "a_max"), kMaxAcceleration, " m/s^2");
    move.samples = 11;
    if (const Json* n = Find(s, "samples")) {
      const std::string n_path = Field(path, "samples");
      const double x = Number(*n, n_path, std::numeric_limits<double>::max());
      if (!(x == std::floor(x) && x >= 2 && x <= kMaxSweepSteps)) {
        Fail(n_path,
             "must be a whole number in [2, " + Num(kMaxSweepSteps) + "] (got " + Num(x) + ")");
      }
      move.samples = static_cast<int>(x);
    }
    move.orientation = ParseOrientation(s, path, false);
    const TrapezoidalProfile profile = move.Profile();
    std::string why;
    if (!profile.IsValid(&why)) {
      Fail(path, why);
    }
    if (profile.Duration() > kMaxDuration) {
      Fail(path, "takes " + Num(profile.Duration()) + " s (at most " + Num(kMaxDuration) +
                     " s): check v_max and a_max");
    }
    try {
      AddCases(ExpandStraightMove(name, inst_.part, move, inst_.g));
    } catch (const std::invalid_argument& e) {  // unreachable: the fields are checked above
      Fail(path, e.what());
    }
  }

  // "x", "y", "z" or a nonzero [ax, ay, az], returned as a unit vector.
  Eigen::Vector3d Axis(const Json& v, const std::string& path) {
    current_ = path;
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "x") {
        return Eigen::Vector3d::UnitX();
      }
      if (s == "y") {
        return Eigen::Vector3d::UnitY();
      }
      if (s == "z") {
        return Eigen::Vector3d::UnitZ();
      }
      Fail(path,
           "unknown axis '" + Printable(s) + "' (valid: \"x\", \"y\", \"z\" or [ax, ay, az])");
    }
    if (!v.is_array()) {
      TypeError(v, path, "\"x\", \"y\", \"z\" or [ax, ay, az]");
    }
    const Json& a = Tuple(v, path, 3, "\"x\", \"y\", \"z\" or [ax, ay, az]");
    Eigen::Vector3d axis;
    for (int k = 0; k < 3; ++k) {
      axis[k] = Number(a[k], Item(path, k), kMaxLength);
    }
    // stableNorm: [1e-200, 1e-200, 0] is a direction, not zero.
    const double norm = axis.stableNorm();
    if (!(norm > 0.0)) {
      Fail(path, "must be a nonzero vector (got [0, 0, 0])");
    }
    return axis / norm;
  }

  void AddCases(std::vector<LoadCase> cases) {
    if (inst_.loads.size() + cases.size() > kMaxLoadCases) {
      Fail("loads", "has more than " + std::to_string(kMaxLoadCases) +
                        " load cases with the sweeps expanded");
    }
    for (auto& c : cases) {
      inst_.loads.push_back(std::move(c));
    }
  }

  // optimize.count: N, "MIN..MAX" or [MIN, MAX], each in [1, 64].
  std::pair<int, int> CountRange(const Json& v, const std::string& path) {
    auto whole = [&](const Json& j, const std::string& p) {
      const double n = InRange(j, p, 1, 64);
      if (n != std::floor(n)) {
        Fail(p, "must be a whole number");
      }
      return static_cast<int>(n);
    };
    if (v.is_string()) {
      int lo = 0, hi = 0;
      std::string why;
      if (!ParseCupCount(v.get<std::string>(), &lo, &hi, &why)) {
        Fail(path, why);
      }
      return {lo, hi};
    }
    if (v.is_array()) {
      const Json& a = Tuple(v, path, 2, "[MIN, MAX]");
      const int lo = whole(a[0], Item(path, 0)), hi = whole(a[1], Item(path, 1));
      if (hi < lo) {
        Fail(path, "MAX is below MIN");
      }
      return {lo, hi};
    }
    const int n = whole(v, path);
    return {n, n};
  }

  void ParseOptimize(const Json& v) {
    const Json& o = Object(v, "optimize");
    WarnUnknown(o, "optimize",
                {"cup", "count", "objective", "margin", "gap", "envelope", "angle_step_deg"});
    Instance::OptimizeSpec spec;
    if (const Json* c = Find(o, "cup")) {
      auto one = [&](const Json& j, const std::string& path) {
        if (j.is_object() && Find(j, "vacuum_level")) {
          Fail(path + ".vacuum_level", "does not apply to the cup to place");
        }
        const std::size_t levels = cup_levels_.size();
        spec.types.push_back(ParseCup(j, path));
        cup_levels_.resize(levels);
      };
      if (c->is_array()) {
        if (c->empty()) {
          Fail("optimize.cup", "is an empty list: give at least one cup type");
        }
        if (c->size() > 64) {
          Fail("optimize.cup", "lists more than 64 cup types");
        }
        for (std::size_t i = 0; i < c->size(); ++i) {
          one((*c)[i], "optimize.cup[" + std::to_string(i) + "]");
        }
      } else {
        one(*c, "optimize.cup");
      }
      spec.cup = spec.types.front();
    }
    if (const Json* n = Find(o, "count")) {
      const auto [lo, hi] = CountRange(*n, "optimize.count");
      spec.count = lo;
      spec.count_max = hi;
    } else {
      spec.count_max = spec.count;
    }
    if (const Json* e = Find(o, "envelope")) {
      Face ring;
      ring.outer = FacePolygon(*e, "optimize.envelope");
      FaceCheckOptions check;
      check.max_abs_coordinate = kMaxLength;
      check.message_unit = unit_;
      const FaceCheck verdict = ValidateFace(&ring, check);
      if (!verdict.ok()) {
        Fail("optimize.envelope", verdict.problem);
      }
      spec.envelope = ring.outer;
    }
    if (const Json* a = Find(o, "angle_step_deg")) {
      spec.angle_step_deg = InRange(*a, "optimize.angle_step_deg", 0, 360);
    }
    if (const Json* ob = Find(o, "objective")) {
      const std::string name = String(*ob, "optimize.objective");
      try {
        spec.objective = LayoutObjectiveFromString(name);
      } catch (const std::invalid_argument&) {
        Fail("optimize.objective",
             "unknown objective '" + Printable(name) + "' (valid: detach, slip, hold)");
      }
    }
    if (const Json* m = Find(o, "margin")) {
      spec.margin = unit_ * InRange(*m, "optimize.margin", 0, kMaxLength / unit_);
    }
    if (const Json* g = Find(o, "gap")) {
      spec.gap = unit_ * InRange(*g, "optimize.gap", 0, kMaxLength / unit_);
    }
    inst_.optimize = std::move(spec);
  }

  // "catalog": a catalogue file (relative to the instance) used instead of the built-in one.
  void ParseCatalogField(const Json& v) {
    const std::filesystem::path file = base_dir_ / String(v, "catalog");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      Fail("catalog", "cannot read catalogue file '" + Printable(file.string()) + "'");
    }
    own_catalog_ = LoadCatalog(file);
    catalog_ = &own_catalog_;
  }

 public:
  // A catalogue document (catalog.h).
  Catalog ParseCatalogDocument(const Json& root) {
    try {
      return ParseCatalogRoot(root);
    } catch (const Json::exception& e) {
      Fail(current_, "unexpected JSON value: " + ShortReason(e.what()));
    }
  }

 private:
  Catalog ParseCatalogRoot(const Json& root) {
    if (!root.is_object()) {
      Fail("", std::string("expected a JSON object at the top level, got ") + root.type_name());
    }
    WarnUnknown(root, "", {"name", "note", "units", "cups"});
    Catalog cat;
    cat.source = source_;
    if (const Json* v = Find(root, "name")) {
      cat.name = String(*v, "name");
    }
    if (const Json* v = Find(root, "note")) {
      String(*v, "note");
    }
    if (const Json* v = Find(root, "units")) {
      ParseUnits(*v);
    }
    const Json& cups = Array(Require(root, "", "cups"), "cups");
    if (cups.empty()) {
      Fail("cups", "the catalogue has no cups");
    }
    for (std::size_t i = 0; i < cups.size(); ++i) {
      const std::string path = Item("cups", i);
      const Json& obj = Object(cups[i], path);
      const std::string id = String(Require(obj, path, "id"), Field(path, "id"));
      if (id.empty()) {
        Fail(Field(path, "id"), "must not be empty");
      }
      if (cat.Find(id)) {
        Fail(Field(path, "id"), "cup '" + Printable(id) + "' is listed twice");
      }
      std::string family, description;
      if (const Json* f = Find(obj, "family")) {
        family = String(*f, Field(path, "family"));
      }
      if (const Json* d = Find(obj, "description")) {
        description = String(*d, Field(path, "description"));
      }
      // The geometry is an instance cup's, without placement or a circuit of its own.
      Json geometry = obj;
      for (const char* key : {"id", "family", "description", "outer_diameter", "outer_size"}) {
        geometry.erase(key);
      }
      for (const char* key : {"center", "angle_deg", "vacuum_level", "catalog"}) {
        if (geometry.contains(key)) {
          Fail(Field(path, key),
               "does not belong in a catalogue entry (give it where the cup is used)");
        }
      }
      CatalogEntry e{id, std::move(family), std::move(description), ParseCup(geometry, path)};
      e.cup.name = id;
      e.cup.catalog_id = id;
      e.cup.rim = Rim(obj, path, e.cup.lip);
      cat.entries.push_back(std::move(e));
    }
    return cat;
  }

  // Half the difference between the footprint ("outer_diameter" of a circle, "outer_size" of
  // the others) and the lip; 0 when neither is given.
  double Rim(const Json& obj, const std::string& path, const Lip& lip) {
    const Json* od = Find(obj, "outer_diameter");
    const Json* os = Find(obj, "outer_size");
    if (od && os) {
      Fail(path, "give either 'outer_diameter' or 'outer_size', not both");
    }
    if (!od && !os) {
      return 0.0;
    }
    const Eigen::Vector2d lip_size = lip.BoundingBox().sizes();
    Eigen::Vector2d outer;
    std::string field;
    if (od) {
      field = Field(path, "outer_diameter");
      const double d = Size(*od, field);
      outer = {d, d};
    } else {
      field = Field(path, "outer_size");
      const Json& a = Tuple(*os, field, 2, "[width, height]");
      outer = {Size(a[0], Item(field, 0)), Size(a[1], Item(field, 1))};
    }
    const double rim = 0.5 * (outer - lip_size).minCoeff();
    if (rim < 0.0) {
      Fail(field, "is smaller than the lip (" + Num(lip_size.x() / unit_) + " x " +
                      Num(lip_size.y() / unit_) + LengthUnitSuffix() + ")");
    }
    return rim;
  }

  std::string source_;
  std::filesystem::path base_dir_;
  Instance inst_;
  const Catalog* catalog_ = nullptr;  // the instance's own catalogue; null: the built-in one
  Catalog own_catalog_;
  std::vector<std::pair<std::size_t, double>> cup_levels_;  // (cup index, vacuum_level)
  double unit_ = 1.0;                                       // metres per file length unit
  std::string unit_name_ = "m";
  bool has_mass_ = false;
  bool has_com_ = false;
  Instance::Material material_;
  std::string current_;  // the field being read, for the last-resort error
};

}  // namespace

Instance ParseInstance(const std::string& text, const std::string& source,
                       const std::filesystem::path& base_dir) {
  const Json root = ParseJson(text, source);
  return InstanceParser(source, base_dir).Parse(root);
}

bool ParseCupCount(std::string_view text, int* lo, int* hi, std::string* why) {
  auto number = [](std::string_view t, int* out) {
    if (t.empty() || t.size() > 3) {
      return false;
    }
    int v = 0;
    for (char ch : t) {
      if (ch < '0' || ch > '9') {
        return false;
      }
      v = 10 * v + (ch - '0');
    }
    *out = v;
    return true;
  };
  const std::size_t dots = text.find("..");
  const std::string shown = Printable(std::string(text));
  bool ok = dots == std::string_view::npos
                ? number(text, lo) && (*hi = *lo, true)
                : number(text.substr(0, dots), lo) && number(text.substr(dots + 2), hi);
  if (!ok) {
    if (why) {
      *why = "expected N or MIN..MAX (whole numbers), got '" + shown + "'";
    }
    return false;
  }
  if (*lo < 1 || *hi > 64) {
    if (why) {
      *why = "cup counts must be in [1, 64], got '" + shown + "'";
    }
    return false;
  }
  if (*hi < *lo) {
    if (why) {
      *why = "MAX is below MIN in '" + shown + "'";
    }
    return false;
  }
  return true;
}

Instance LoadInstance(const std::filesystem::path& path) {
  return ParseInstance(ReadInputFile(path, kMaxFileBytes), path.string(), path.parent_path());
}

Catalog ParseCatalog(const std::string& text, const std::string& source) {
  const Json root = ParseJson(text, source);
  return InstanceParser(source, {}).ParseCatalogDocument(root);
}

Catalog LoadCatalog(const std::filesystem::path& path) {
  return ParseCatalog(ReadInputFile(path, kMaxFileBytes), path.string());
}

}  // namespace holdfast
