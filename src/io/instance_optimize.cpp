// The "optimize" block of an instance: the cup types to place, their count, the objective, the
// margins, the gripper's envelope and the angle step; only its form is checked here (the
// optimiser validates the rest). And ParseCupCount, the count's "MIN..MAX" form.

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "holdfast/geometry/face.h"
#include "holdfast/io/instance.h"
#include "io/field_reader.h"
#include "io/instance_sections.h"

namespace holdfast {
namespace detail {
namespace {

// optimize.count: N, "MIN..MAX" or [MIN, MAX], each in [1, 64].
std::pair<int, int> CountRange(FieldReader& reader, const Json& v, const std::string& path) {
  auto whole = [&](const Json& j, const std::string& p) {
    const double n = reader.InRange(j, p, 1, 64);
    if (n != std::floor(n)) {
      reader.Fail(p, "must be a whole number");
    }
    return static_cast<int>(n);
  };
  if (v.is_string()) {
    int lo = 0, hi = 0;
    std::string why;
    if (!ParseCupCount(v.get<std::string>(), &lo, &hi, &why)) {
      reader.Fail(path, why);
    }
    return {lo, hi};
  }
  if (v.is_array()) {
    const Json& a = reader.Tuple(v, path, 2, "[MIN, MAX]");
    const int lo = whole(a[0], Item(path, 0)), hi = whole(a[1], Item(path, 1));
    if (hi < lo) {
      reader.Fail(path, "MAX is below MIN");
    }
    return {lo, hi};
  }
  const int n = whole(v, path);
  return {n, n};
}

}  // namespace

DesignSpec::OptimizeSpec ReadOptimize(FieldReader& reader, const Json& v, const Catalog* catalog) {
  const Json& o = reader.Object(v, "optimize");
  reader.RejectUnknown(
      o, "optimize", {"cup", "count", "objective", "margin", "gap", "envelope", "angle_step_deg"});
  DesignSpec::OptimizeSpec spec;
  if (const Json* c = Find(o, "cup")) {
    auto one = [&](const Json& j, const std::string& path) {
      if (j.is_object() && Find(j, "vacuum_level")) {
        reader.Fail(path + ".vacuum_level", "does not apply to the cup to place");
      }
      std::optional<double> level;  // none: an object with its own level failed above
      spec.types.push_back(ReadCup(reader, j, path, catalog, &level));
      spec.type_hardware.push_back(ReadCupHardware(reader, j, path, catalog));
    };
    if (c->is_array()) {
      if (c->empty()) {
        reader.Fail("optimize.cup", "is an empty list: give at least one cup type");
      }
      if (c->size() > 64) {
        reader.Fail("optimize.cup", "lists more than 64 cup types");
      }
      for (std::size_t i = 0; i < c->size(); ++i) {
        one((*c)[i], "optimize.cup[" + std::to_string(i) + "]");
      }
    } else {
      one(*c, "optimize.cup");
    }
    WarnImplausibleCups(reader, spec.types, "optimize.cup", c->is_array());
    spec.cup = spec.types.front();
  }
  if (const Json* n = Find(o, "count")) {
    const auto [lo, hi] = CountRange(reader, *n, "optimize.count");
    spec.count = lo;
    spec.count_max = hi;
  } else {
    spec.count_max = spec.count;
  }
  if (const Json* e = Find(o, "envelope")) {
    Face ring;
    ring.outer = reader.Polygon(*e, "optimize.envelope");
    FaceCheckOptions check;
    check.max_abs_coordinate = kMaxLength;
    check.message_unit = reader.length_unit();
    const FaceCheck verdict = ValidateFace(&ring, check);
    if (!verdict.ok()) {
      reader.Fail("optimize.envelope", verdict.problem);
    }
    spec.envelope = ring.outer;
  }
  if (const Json* a = Find(o, "angle_step_deg")) {
    spec.angle_step =
        reader.InRange(*a, "optimize.angle_step_deg", 0, 360) * std::numbers::pi / 180.0;
  }
  if (const Json* ob = Find(o, "objective")) {
    const std::string name = reader.String(*ob, "optimize.objective");
    try {
      spec.objective = LayoutObjectiveFromString(name);
    } catch (const std::invalid_argument& e) {
      reader.Fail("optimize.objective", e.what());
    }
  }
  if (const Json* m = Find(o, "margin")) {
    spec.margin = reader.length_unit() *
                  reader.InRange(*m, "optimize.margin", 0, kMaxLength / reader.length_unit());
  }
  if (const Json* g = Find(o, "gap")) {
    spec.gap = reader.length_unit() *
               reader.InRange(*g, "optimize.gap", 0, kMaxLength / reader.length_unit());
  }
  return spec;
}

}  // namespace detail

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
  const std::string shown = detail::Printable(std::string(text));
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

}  // namespace holdfast
