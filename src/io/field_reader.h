#pragma once
// The JSON field reader of the input files (internal to io and the runs): the instance file's
// sections (instance*.cpp), the cup catalogue (catalog.cpp) and the batch defaults file
// (runs/batch_defaults.cpp) read their fields through it. Its typed getters check the JSON type
// and the range before they convert, and name the field's JSON path in the InputError they
// throw; it rejects unknown fields (naming the closest valid one), warns about sizes no gripped
// part or cup has (naming the unit mistake that would explain them) and converts lengths from
// the file's units to metres.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "holdfast/geometry/face.h"
#include "text/printable.h"

namespace holdfast::detail {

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

// Sizes no vacuum gripper meets: within the hard bounds above, but a factor 1000 off what the
// largest and smallest gripped parts and suction cups are, which is what a length unit read
// wrong does (a 500 x 300 mm plate read in metres). Beyond them the parser warns, naming the unit
// that would make the size plausible. Panels of 6 x 3 m and micro cups of 1 mm exist; a part
// face over 20 m or under 1 mm across, a cup over 1 m or under 0.5 mm, a part over 10 t does not
// hang on suction cups.
constexpr double kPlausibleFaceMax = 20.0;     // m across (the larger side of its bounding box)
constexpr double kPlausibleFaceMin = 1e-3;     // m across
constexpr double kPlausibleCupMax = 1.0;       // m across (lip or footprint)
constexpr double kPlausibleCupMin = 0.5e-3;    // m across (lip)
constexpr double kPlausibleMassMax = 10000.0;  // kg

// Keys allowed in every object of an input file and ignored: remarks for people.
constexpr std::array<std::string_view, 3> kRemarkKeys = {"note", "description", "comment"};
bool IsRemarkKey(std::string_view key);

// A length unit a file may have been written in, for the advice on implausible sizes.
struct UnitGuess {
  std::string_view name;  // "mm"
  double metres = 0.0;    // metres per unit
};
// The first of mm, m, cm (and inch, with `inch`) other than `current` (m per unit) in which a
// length written as `number` would be in [lo, hi] m; none when no unit would do. mm comes first:
// drawings and catalogues are in mm.
std::optional<UnitGuess> PlausibleUnit(double number, double current, double lo, double hi,
                                       bool inch = false);

// The name in `known` closest to `key` (edit distance with transpositions, ignoring case) when
// it is close enough to be a misspelling of it (at most a third of its letters off, and at most
// 3); empty otherwise.
std::string ClosestName(std::string_view key, std::initializer_list<std::string_view> known);

// "path.key", or "key" at the top level.
std::string Field(const std::string& path, std::string_view key);

// "path[i]".
std::string Item(const std::string& path, std::size_t i);

// Text quoted back to the user (a key, a value, nlohmann's error text): on one printable line
// and short.
using text::Printable;

// "syntax error while parsing value - unexpected end of input; ..." out of
// "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ...".
std::string ShortReason(std::string what);

// The JSON document, or InputError (source, "", "malformed JSON at line L, column C: reason").
Json ParseJson(const std::string& text, const std::string& source);

// The value of `key` in the object `obj`, or nullptr.
const Json* Find(const Json& obj, std::string_view key);

// Reads the fields of one JSON document named `source`; warnings go to `warnings` as
// "SOURCE: message". Every getter takes the field's JSON path ("cups[1].diameter") and throws
// InputError(source, path, problem) when the value is not what it should be. Lengths are read in
// the document's unit (ReadUnits; metres by default) and returned in metres.
class FieldReader {
 public:
  FieldReader(std::string source, std::filesystem::path base_dir,
              std::vector<std::string>* warnings)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), warnings_(warnings) {}

  const std::string& source() const { return source_; }
  // The folder that relative file names in the document resolve against.
  const std::filesystem::path& base_dir() const { return base_dir_; }

  [[noreturn]] void Fail(const std::string& field, const std::string& problem) const;
  void Warn(const std::string& message);
  // InputError at the first key of `obj` neither in `known` nor a remark (kRemarkKeys): "unknown
  // field (did you mean 'acceleration'?)", or the valid fields when none is close. A misspelt
  // key must not drop its value silently.
  void RejectUnknown(const Json& obj, const std::string& path,
                     std::initializer_list<std::string_view> known);

  // Warns when `size` (m) is outside [lo, hi] m: "field 'PATH': 500 m across: implausible for WHAT
  // (more than 20 m); units.length is not given, so lengths are metres: did you mean ...?",
  // naming the length unit that would make it plausible. `what` names the thing ("a gripped
  // part's face"); `hint` replaces the units.length advice when not empty (a DXF's scale).
  // Returns whether it warned.
  bool WarnImplausibleSize(const std::string& path, const std::string& what, double size, double lo,
                           double hi, const std::string& hint = {});
  // The advice for a length `size` (m) that would be plausible in [lo, hi] m in another
  // units.length, e.g. "units.length is not given, so lengths are metres: did you mean
  // \"units\": {\"length\": \"mm\"} (500 mm)?"; empty when no unit would do.
  std::string UnitsHint(double size, double lo, double hi) const;

  // The field being read, for the last resort: a JSON type error that escaped the checks.
  void SetCurrent(const std::string& path) { current_ = path; }
  // InputError at the field being read: "unexpected JSON value: ...".
  [[noreturn]] void FailUnexpected(const Json::exception& e) const;

  // `key` of `obj`, or InputError at path.key "is required" + hint.
  const Json& Require(const Json& obj, const std::string& path, std::string_view key,
                      const std::string& hint = {});
  // InputError "expected EXPECTED, got TYPE".
  [[noreturn]] void TypeError(const Json& v, const std::string& path, std::string_view expected);

  const Json& Object(const Json& v, const std::string& path);
  const Json& Array(const Json& v, const std::string& path);
  std::string String(const Json& v, const std::string& path);
  bool Boolean(const Json& v, const std::string& path);

  // A finite number with |v| <= max; `unit` names the bound's unit in the message.
  double Number(const Json& v, const std::string& path, double max = kMaxFactor,
                const std::string& unit = {});
  // A number in (0, max].
  double Positive(const Json& v, const std::string& path, double max, const std::string& unit = {});
  // A number in [lo, hi].
  double InRange(const Json& v, const std::string& path, double lo, double hi);
  // A number in [lo, max].
  double AtLeast(const Json& v, const std::string& path, double lo, double max);
  // An angle in degrees (not converted), |v| <= kMaxAngleDeg.
  double AngleDeg(const Json& v, const std::string& path);

  // An array of exactly n elements; `form` shows the expected shape, e.g. "[x, y]".
  const Json& Tuple(const Json& v, const std::string& path, std::size_t n, std::string_view form);
  // Three numbers |v| <= max, in `unit` (not converted).
  Eigen::Vector3d Vector3(const Json& v, const std::string& path, std::string_view form, double max,
                          const std::string& unit);

  // "units": {"length": "m" | "cm" | "mm"}, the unit of the document's lengths from here on.
  void ReadUnits(const Json& v);
  // Metres per unit of the document's lengths (1 until ReadUnits reads another).
  double length_unit() const { return unit_; }
  // Whether the document gave units.length (else its lengths are metres).
  bool units_given() const { return units_given_; }
  // " m" or " mm": the unit of the file's lengths, for bounds quoted in file units.
  std::string LengthUnitSuffix() const { return " " + unit_name_; }

  // A coordinate in file units, returned in metres.
  double Coordinate(const Json& v, const std::string& path);
  // A size (a cup's side, diameter, ...; a thickness) in file units, returned in metres.
  double Size(const Json& v, const std::string& path);
  // [x, y] and [x, y, z] in file units, in metres.
  Eigen::Vector2d Point2(const Json& v, const std::string& path);
  Eigen::Vector3d Point3(const Json& v, const std::string& path);
  // A list of [x, y] points, in metres.
  std::vector<Eigen::Vector2d> Points(const Json& v, const std::string& path);
  // At least three [x, y] points, in metres.
  Ring Polygon(const Json& v, const std::string& path);

 private:
  std::string source_;
  std::filesystem::path base_dir_;
  std::vector<std::string>* warnings_;
  double unit_ = 1.0;  // metres per file length unit
  std::string unit_name_ = "m";
  bool units_given_ = false;
  std::string current_;  // the field being read, for the last-resort error
};

}  // namespace holdfast::detail
