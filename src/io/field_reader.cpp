#include "io/field_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "holdfast/io/input_error.h"
#include "text/number_text.h"

namespace holdfast::detail {
namespace {

using text::Compact;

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

// The edit distance of a and b, ignoring ASCII case, a swap of neighbours counting one
// (optimal string alignment): "acceleraton" is 1 from "acceleration", "lenght" 1 from "length".
std::size_t EditDistance(std::string_view a, std::string_view b) {
  auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  const std::size_t n = a.size(), m = b.size();
  // d[i][j]: distance of a's first i characters to b's first j, rows i-2, i-1, i kept.
  std::vector<std::size_t> before(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) {
    prev[j] = j;
  }
  for (std::size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const bool same = lower(a[i - 1]) == lower(b[j - 1]);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1])) {
        cur[j] = std::min(cur[j], before[j - 2] + 1);
      }
    }
    before.swap(prev);
    prev.swap(cur);
  }
  return prev[m];
}

// Where nlohmann stopped at `idx` of `text`, the common mistakes that JSON does not allow: a
// comment (// ..., /* ... */, # ...) or a comma before a closing bracket. Empty for others.
std::string SyntaxHint(const std::string& text, std::size_t idx) {
  if (idx >= text.size()) {
    return {};
  }
  const std::string_view at = std::string_view(text).substr(idx);
  if (at.rfind("//", 0) == 0 || at.rfind("/*", 0) == 0 || at.front() == '#') {
    return " (JSON allows no comments: remove it, or keep the remark in a \"note\" field)";
  }
  if (at.front() == '}' || at.front() == ']') {
    const std::size_t before = text.find_last_not_of(" \t\r\n", idx == 0 ? 0 : idx - 1);
    if (idx > 0 && before != std::string::npos && text[before] == ',') {
      return std::string(" (JSON allows no trailing comma before '") + at.front() + "')";
    }
  }
  return {};
}

}  // namespace

std::optional<UnitGuess> PlausibleUnit(double number, double current, double lo, double hi,
                                       bool inch) {
  constexpr std::array<UnitGuess, 4> kUnits = {
      {{"mm", 0.001}, {"m", 1.0}, {"cm", 0.01}, {"inch", 0.0254}}};
  for (const UnitGuess& u : kUnits) {
    if ((u.name == "inch" && !inch) || std::abs(u.metres - current) <= 1e-9 * current) {
      continue;
    }
    if (number * u.metres >= lo && number * u.metres <= hi) {
      return u;
    }
  }
  return std::nullopt;
}

bool IsRemarkKey(std::string_view key) {
  return std::find(kRemarkKeys.begin(), kRemarkKeys.end(), key) != kRemarkKeys.end();
}

std::string ClosestName(std::string_view key, std::initializer_list<std::string_view> known) {
  std::string best;
  std::size_t best_distance = std::min<std::size_t>(3, std::max<std::size_t>(1, key.size() / 3));
  for (const std::string_view name : known) {
    const std::size_t d = EditDistance(key, name);
    if (d <= best_distance && (best.empty() || d < best_distance)) {
      best = std::string(name);
      best_distance = d;
    }
  }
  return best;
}

std::string Field(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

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
                         std::to_string(column) + ": " + reason + SyntaxHint(text, idx));
  }
}

const Json* Find(const Json& obj, std::string_view key) {
  const auto it = obj.find(std::string(key));
  return it == obj.end() ? nullptr : &*it;
}

void FieldReader::Fail(const std::string& field, const std::string& problem) const {
  throw InputError(source_, field, problem);
}

void FieldReader::Warn(const std::string& message) {
  warnings_->push_back(source_ + ": " + message);
}

void FieldReader::RejectUnknown(const Json& obj, const std::string& path,
                                std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : obj.items()) {
    if (IsRemarkKey(key) || std::find(known.begin(), known.end(), key) != known.end()) {
      continue;
    }
    const std::string closest = ClosestName(key, known);
    std::string problem = "unknown field";
    if (!closest.empty()) {
      problem += " (did you mean '" + closest + "'?)";
    } else {
      std::string valid;
      for (const std::string_view name : known) {
        valid += (valid.empty() ? "" : ", ") + std::string(name);
      }
      problem += " (valid here: " + valid + "; remarks go in \"note\")";
    }
    Fail(Printable(Field(path, key)), problem);
  }
}

std::string FieldReader::UnitsHint(double size, double lo, double hi) const {
  const std::optional<UnitGuess> u = PlausibleUnit(size / unit_, unit_, lo, hi);
  if (!u) {
    return {};
  }
  const std::string name(u->name);
  if (!units_given_) {
    return "units.length is not given, so lengths are metres: did you mean \"units\": "
           "{\"length\": \"" +
           name + "\"}?";
  }
  return "units.length is \"" + unit_name_ + "\": did you mean \"" + name + "\"?";
}

bool FieldReader::WarnImplausibleSize(const std::string& path, const std::string& what, double size,
                                      double lo, double hi, const std::string& hint) {
  if (size >= lo && size <= hi) {
    return false;
  }
  const bool big = size > hi;
  std::string message = "field '" + path + "': " + text::Significant(size / unit_, 4) +
                        LengthUnitSuffix() + " across: implausible for " + what + " (" +
                        (big ? "more than " : "less than ") +
                        text::Significant((big ? hi : lo) / unit_, 4) + LengthUnitSuffix() + ")";
  const std::string advice = hint.empty() ? UnitsHint(size, lo, hi) : hint;
  if (!advice.empty()) {
    message += "; " + advice;
  }
  Warn(message);
  return true;
}

void FieldReader::FailUnexpected(const Json::exception& e) const {
  Fail(current_, "unexpected JSON value: " + ShortReason(e.what()));
}

const Json& FieldReader::Require(const Json& obj, const std::string& path, std::string_view key,
                                 const std::string& hint) {
  const Json* v = Find(obj, key);
  if (!v) {
    Fail(Field(path, key), "is required" + hint);
  }
  return *v;
}

void FieldReader::TypeError(const Json& v, const std::string& path, std::string_view expected) {
  Fail(path, "expected " + std::string(expected) + ", got " + v.type_name());
}

const Json& FieldReader::Object(const Json& v, const std::string& path) {
  current_ = path;
  if (!v.is_object()) {
    TypeError(v, path, "an object");
  }
  return v;
}

const Json& FieldReader::Array(const Json& v, const std::string& path) {
  current_ = path;
  if (!v.is_array()) {
    TypeError(v, path, "an array");
  }
  return v;
}

std::string FieldReader::String(const Json& v, const std::string& path) {
  current_ = path;
  if (!v.is_string()) {
    TypeError(v, path, "a string");
  }
  return v.get<std::string>();
}

bool FieldReader::Boolean(const Json& v, const std::string& path) {
  current_ = path;
  if (!v.is_boolean()) {
    TypeError(v, path, "true or false");
  }
  return v.get<bool>();
}

double FieldReader::Number(const Json& v, const std::string& path, double max,
                           const std::string& unit) {
  current_ = path;
  if (!v.is_number()) {
    TypeError(v, path, "a number");
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    Fail(path, "must be a finite number (got " + Compact(x) + ")");
  }
  if (std::abs(x) > max) {
    Fail(path,
         "is too large: magnitude at most " + Compact(max) + unit + " (got " + Compact(x) + ")");
  }
  return x;
}

double FieldReader::Positive(const Json& v, const std::string& path, double max,
                             const std::string& unit) {
  const double x = Number(v, path, std::numeric_limits<double>::max());
  if (!(x > 0.0)) {
    Fail(path, "must be a positive number (got " + Compact(x) + ")");
  }
  if (x > max) {
    Fail(path, "must be at most " + Compact(max) + unit + " (got " + Compact(x) + ")");
  }
  return x;
}

double FieldReader::InRange(const Json& v, const std::string& path, double lo, double hi) {
  const double x = Number(v, path, std::numeric_limits<double>::max());
  if (!(x >= lo && x <= hi)) {
    Fail(path, "must be in [" + Compact(lo) + ", " + Compact(hi) + "] (got " + Compact(x) + ")");
  }
  return x;
}

double FieldReader::AtLeast(const Json& v, const std::string& path, double lo, double max) {
  const double x = Number(v, path, std::numeric_limits<double>::max());
  if (!(x >= lo)) {
    Fail(path, "must be a number >= " + Compact(lo) + " (got " + Compact(x) + ")");
  }
  if (x > max) {
    Fail(path, "must be at most " + Compact(max) + " (got " + Compact(x) + ")");
  }
  return x;
}

double FieldReader::AngleDeg(const Json& v, const std::string& path) {
  return Number(v, path, kMaxAngleDeg, " deg");
}

const Json& FieldReader::Tuple(const Json& v, const std::string& path, std::size_t n,
                               std::string_view form) {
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

Eigen::Vector3d FieldReader::Vector3(const Json& v, const std::string& path, std::string_view form,
                                     double max, const std::string& unit) {
  const Json& a = Tuple(v, path, 3, form);
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    out[k] = Number(a[k], Item(path, k), max, unit);
  }
  return out;
}

void FieldReader::ReadUnits(const Json& v) {
  const Json& units = Object(v, "units");
  RejectUnknown(units, "units", {"length"});
  if (const Json* l = Find(units, "length")) {
    units_given_ = true;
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
}

double FieldReader::Coordinate(const Json& v, const std::string& path) {
  return unit_ * Number(v, path, kMaxLength / unit_, LengthUnitSuffix());
}

double FieldReader::Size(const Json& v, const std::string& path) {
  const double x = Positive(v, path, kMaxLength / unit_, LengthUnitSuffix());
  if (x * unit_ < kMinSize) {
    Fail(path, "is too small: at least " + Compact(kMinSize / unit_) + LengthUnitSuffix() +
                   " (got " + Compact(x) + ")");
  }
  return unit_ * x;
}

Eigen::Vector2d FieldReader::Point2(const Json& v, const std::string& path) {
  const Json& a = Tuple(v, path, 2, "[x, y]");
  return {Coordinate(a[0], Item(path, 0)), Coordinate(a[1], Item(path, 1))};
}

Eigen::Vector3d FieldReader::Point3(const Json& v, const std::string& path) {
  const Json& a = Tuple(v, path, 3, "[x, y, z]");
  return {Coordinate(a[0], Item(path, 0)), Coordinate(a[1], Item(path, 1)),
          Coordinate(a[2], Item(path, 2))};
}

std::vector<Eigen::Vector2d> FieldReader::Points(const Json& v, const std::string& path) {
  const Json& a = Array(v, path);
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    pts.push_back(Point2(a[i], Item(path, i)));
  }
  return pts;
}

Ring FieldReader::Polygon(const Json& v, const std::string& path) {
  auto pts = Points(v, path);
  if (pts.size() < 3) {
    Fail(path, "a polygon needs at least 3 points (got " + std::to_string(pts.size()) + ")");
  }
  return pts;
}

}  // namespace holdfast::detail
