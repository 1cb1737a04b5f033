// The load cases of an instance ("loads"): wrenches, poses, sweeps and trajectories (waypoints
// or a straight move), each expanded into LoadCases (model/motion.h).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/field_reader.h"
#include "io/instance_sections.h"
#include "text/number_text.h"

namespace holdfast::detail {
namespace {

using text::Compact;

// Reads "loads" into spec->loads, with the part and g of `spec` (read before).
class LoadsReader {
 public:
  LoadsReader(FieldReader* reader, PartGiven given, DesignSpec* spec)
      : reader_(reader), given_(given), spec_(spec) {}

  void Read(const Json& v) {
    const Json& loads = reader_->Array(v, "loads");
    // Case name -> the load entry it came from: results and "worst" are reported by name.
    std::unordered_map<std::string, std::string> used;
    for (std::size_t i = 0; i < loads.size(); ++i) {
      const std::string path = Item("loads", i);
      const std::size_t first = spec_->loads.size();
      ParseLoad(loads[i], path, i);
      for (std::size_t k = first; k < spec_->loads.size(); ++k) {
        const auto [it, fresh] = used.emplace(spec_->loads[k].name, path);
        if (!fresh) {
          reader_->Fail(Field(path, "name"), "load case '" + Printable(spec_->loads[k].name) +
                                                 "' is already defined by " + it->second);
        }
      }
    }
  }

 private:
  // Bounds of the motion fields beyond any physical handling (as those of field_reader.h).
  static constexpr double kMaxAngularVelocity = 1e5;      // rad/s
  static constexpr double kMaxAngularAcceleration = 1e8;  // rad/s^2
  static constexpr double kMaxSpeed = 1e4;                // m/s
  static constexpr double kMaxDuration = 1e9;             // s, of a straight move

  void ParseLoad(const Json& v, const std::string& path, std::size_t index) {
    const Json& obj = reader_->Object(v, path);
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
        if (key != "name" && !IsMotionKey(key) && !IsRemarkKey(key)) {
          others += (others.empty() ? "" : ", ") + ("'" + Printable(key) + "'");
        }
      }
      reader_->Fail(path, std::string("unknown load type: expected exactly one of ") + kOneOf +
                              (others.empty() ? std::string() : " (got " + others + ")"));
    }
    if (kinds.size() > 1) {
      std::string list = "'" + kinds[0] + "'";
      for (std::size_t k = 1; k < kinds.size(); ++k) {
        list += " and '" + kinds[k] + "'";
      }
      reader_->Fail(path, "has " + list + ": give exactly one of " + kOneOf);
    }
    reader_->RejectUnknown(
        obj, path,
        {"name", "wrench", "pose", "sweep", "trajectory", "acceleration", "acceleration_frame",
         "omega", "alpha", "angular_frame", "rotation_center"});

    std::string name = "load" + std::to_string(index);
    if (const Json* n = Find(obj, "name")) {
      name = reader_->String(*n, Field(path, "name"));
      if (name.empty()) {
        reader_->Fail(Field(path, "name"), "must not be empty");
      }
    }
    const std::string& kind = kinds[0];
    const std::string kind_path = Field(path, kind);
    const Json& body = *Find(obj, kind);

    if (kind == "wrench" || kind == "trajectory") {
      for (const auto key : kMotionKeys) {
        if (Find(obj, key)) {
          reader_->Fail(
              Field(path, key),
              std::string("applies only to a 'pose' or a 'sweep' load") +
                  (kind == "trajectory" ? " (give it in each waypoint of a trajectory)" : ""));
        }
      }
    }
    if (kind == "wrench") {
      const Json& a = reader_->Tuple(body, kind_path, 6, "[Fx, Fy, Fz, Tx, Ty, Tz]");
      std::array<double, 6> w{};
      // N and N m: never scaled by units.length.
      for (std::size_t k = 0; k < 6; ++k) {
        w[k] = reader_->Number(a[k], Item(kind_path, k), kMaxWrench, k < 3 ? " N" : " N m");
      }
      LoadCase c;
      c.name = name;
      c.wrench = Wrench::FromArray(w);
      AddCases({std::move(c)});
      return;
    }

    if (!spec_->has_part) {
      std::string missing = !given_.mass && !given_.com ? "part.mass and part.com"
                            : !given_.mass              ? "part.mass"
                                                        : "part.com";
      reader_->Fail(kind_path,
                    "a " + kind + " load needs part.mass and part.com (missing: " + missing + ")");
    }
    if (kind == "trajectory") {
      ParseTrajectory(body, kind_path, name);
      return;
    }
    const Json& spec = reader_->Object(body, kind_path);
    if (kind == "pose") {
      reader_->RejectUnknown(
          spec, kind_path,
          {"axis", "angle_deg", "rpy_deg", "matrix", "acceleration", "acceleration_frame", "omega",
           "alpha", "angular_frame", "rotation_center"});
      const Motion motion =
          ParseMotion(spec, kind_path, &obj, path, ParseOrientation(spec, kind_path, true));
      AddCases({MakeMotionCase(name, spec_->part, motion, spec_->g)});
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
      reader_->Fail(
          path, "has " + forms[0] + " and " + forms[1] +
                    ": give one orientation, 'angle_deg' (about 'axis'), 'rpy_deg' or 'matrix'");
    }
    Orientation o;
    if (rpy) {
      const std::string rpy_path = Field(path, "rpy_deg");
      const Json& a = reader_->Tuple(*rpy, rpy_path, 3, "[roll, pitch, yaw] in deg");
      o.form = Orientation::Form::kRollPitchYaw;
      for (int k = 0; k < 3; ++k) {
        o.rpy_deg[k] = reader_->AngleDeg(a[k], Item(rpy_path, k));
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
        reader_->Fail(angle_path, "is what this sweep varies: give 'from', 'to' and 'step' only");
      }
    } else if (angle) {
      o.angle_deg = reader_->AngleDeg(*angle, angle_path);
    } else if (required) {
      reader_->Fail(angle_path, "is required (or give the orientation as 'rpy_deg' or 'matrix')");
    } else if (axis) {
      reader_->Fail(angle_path, "is required with 'axis'");
    }
    return o;
  }

  // A 3x3 rotation, gripper frame to world: rows of 3 numbers, orthonormal with determinant +1
  // within 1e-6.
  Eigen::Matrix3d RotationMatrix(const Json& v, const std::string& path) {
    const Json& rows = reader_->Tuple(v, path, 3, "a 3x3 array [[r11, r12, r13], [...], [...]]");
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string row_path = Item(path, r);
      const Json& row = reader_->Tuple(rows[r], row_path, 3, "a row of 3 numbers");
      for (int c = 0; c < 3; ++c) {
        m(r, c) = reader_->Number(row[c], Item(row_path, c));
      }
    }
    std::string why;
    if (!IsRotation(m, 1e-6, &why)) {
      reader_->Fail(path, "is not a rotation matrix: it " + why + " (gripper frame to world)");
    }
    return m;
  }

  Frame FrameName(const Json& v, const std::string& path) {
    const std::string s = reader_->String(v, path);
    try {
      return FrameFromString(s);
    } catch (const std::invalid_argument& e) {
      reader_->Fail(path, e.what());
    }
  }

  // omega and alpha turn the part's inertia into a load: without it they would silently add
  // nothing.
  void RequireInertia(const std::string& path) {
    if (spec_->part.inertia.isZero(0.0)) {
      reader_->Fail(
          path,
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
        reader_->Fail(Field(outer_path, key),
                      "is given twice: both here and in " + Field(path, key));
      }
      *where = a ? Field(outer_path, key) : Field(path, key);
      return a ? a : b;
    };
    std::string where;
    if (const Json* a = field("acceleration", &where)) {
      m.acceleration = reader_->Vector3(*a, where, "[ax, ay, az]", kMaxAcceleration, " m/s^2");
    }
    if (const Json* f = field("acceleration_frame", &where)) {
      m.acceleration_frame = FrameName(*f, where);
    }
    if (const Json* w = field("omega", &where)) {
      m.omega = reader_->Vector3(*w, where, "[wx, wy, wz]", kMaxAngularVelocity, " rad/s");
      RequireInertia(where);
    }
    if (const Json* a = field("alpha", &where)) {
      m.alpha = reader_->Vector3(*a, where, "[ax, ay, az]", kMaxAngularAcceleration, " rad/s^2");
      RequireInertia(where);
    }
    if (const Json* f = field("angular_frame", &where)) {
      m.angular_frame = FrameName(*f, where);
    }
    if (const Json* c = field("rotation_center", &where)) {
      m.rotation_center = reader_->Point3(*c, where);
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
      reader_->Fail(Field(path, deg_key), "is for an angle: give '" + std::string(key) + "' in " +
                                              std::string(SweepParameterUnit(p)) + " for '" +
                                              std::string(ToString(p)) + "'");
    }
    if (plain && deg) {
      reader_->Fail(path, "has '" + std::string(key) + "' and '" + deg_key + "': give one");
    }
    if (!plain && !deg) {
      reader_->Fail(Field(path, angle && !parameter_given ? deg_key : std::string(key)),
                    "is required");
    }
    *where = Field(path, plain ? std::string(key) : deg_key);
    // Appended, not " " + ...: GCC 12 warns falsely (-Wrestrict) on that here.
    std::string unit(1, ' ');
    unit += SweepParameterUnit(p);
    const double max = angle                                 ? kMaxAngleDeg
                       : p <= SweepParameter::kAccelerationZ ? kMaxAcceleration
                       : p <= SweepParameter::kOmegaZ        ? kMaxAngularVelocity
                                                             : kMaxAngularAcceleration;
    const Json& v = plain ? *plain : *deg;
    return key == "step" ? reader_->Positive(v, *where, max, unit)
                         : reader_->Number(v, *where, max, unit);
  }

  // "sweep": the pose angle by default (from_deg, to_deg, step_deg), or any SweepParameter
  // named by "parameter" (from, to, step in its unit), over a base state of motion given as
  // in a pose (its orientation optional).
  void ParseSweep(const Json& obj, const std::string& path, const Json& spec,
                  const std::string& kind_path, const std::string& name) {
    reader_->RejectUnknown(
        spec, kind_path,
        {"parameter", "from", "to", "step", "from_deg", "to_deg", "step_deg", "axis", "angle_deg",
         "rpy_deg", "matrix", "acceleration", "acceleration_frame", "omega", "alpha",
         "angular_frame", "rotation_center"});
    SweepParameter p = SweepParameter::kAngle;
    const Json* parameter = Find(spec, "parameter");
    const std::string p_path = Field(kind_path, "parameter");
    if (parameter) {
      const std::string s = reader_->String(*parameter, p_path);
      try {
        p = SweepParameterFromString(s);
      } catch (const std::invalid_argument&) {
        reader_->Fail(p_path, "unknown sweep parameter '" + Printable(s) +
                                  "' (valid: " + SweepParameterNames() + ")");
      }
    }
    const bool rpy_parameter = IsOrientationParameter(p) && p != SweepParameter::kAngle;
    if (p == SweepParameter::kAngle) {
      for (const char* key : {"rpy_deg", "matrix"}) {
        if (Find(spec, key)) {
          reader_->Fail(Field(kind_path, key),
                        "does not go with a sweep of the angle about 'axis' (sweep "
                        "'roll', 'pitch' or 'yaw' to turn an rpy_deg orientation)");
        }
      }
    } else if (rpy_parameter) {
      for (const char* key : {"axis", "angle_deg", "matrix"}) {
        if (Find(spec, key)) {
          reader_->Fail(Field(kind_path, key), "does not go with a sweep of '" +
                                                   std::string(ToString(p)) +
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
      reader_->Fail(step_path, "gives " + std::string(buf) + " steps from " + Compact(from) +
                                   " to " + Compact(to) + " " + std::string(SweepParameterUnit(p)) +
                                   " (at most " + Compact(kMaxSweepSteps) + ")");
    }
    try {
      AddCases(ExpandSweep(name, spec_->part, base, p, from, to, step, spec_->g));
    } catch (const std::invalid_argument& e) {  // unreachable: the bounds are checked above
      reader_->Fail(kind_path, e.what());
    }
  }

  // "trajectory": a list of waypoints, {"waypoints": [...]}, or {"straight": {...}}.
  void ParseTrajectory(const Json& v, const std::string& path, const std::string& name) {
    reader_->SetCurrent(path);
    if (v.is_array()) {
      ParseWaypoints(v, path, name);
      return;
    }
    if (!v.is_object()) {
      reader_->TypeError(v, path,
                         "a list of waypoints, {\"waypoints\": [...]} or {\"straight\": {...}}");
    }
    reader_->RejectUnknown(v, path, {"waypoints", "straight"});
    const Json* waypoints = Find(v, "waypoints");
    const Json* straight = Find(v, "straight");
    if (waypoints && straight) {
      reader_->Fail(path, "has 'waypoints' and 'straight': give one");
    }
    if (!waypoints && !straight) {
      reader_->Fail(path, "needs 'waypoints' (a list of states of motion) or 'straight' (a move)");
    }
    if (waypoints) {
      ParseWaypoints(*waypoints, Field(path, "waypoints"), name);
    } else {
      ParseStraight(*straight, Field(path, "straight"), name);
    }
  }

  void ParseWaypoints(const Json& v, const std::string& path, const std::string& name) {
    const Json& list = reader_->Array(v, path);
    if (list.empty()) {
      reader_->Fail(
          path, "has no waypoints: give at least one {orientation, acceleration, omega, alpha}");
    }
    std::vector<Waypoint> waypoints;
    waypoints.reserve(list.size());
    std::unordered_map<std::string, std::string> labels;  // label -> the waypoint that has it
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string wp_path = Item(path, i);
      const Json& w = reader_->Object(list[i], wp_path);
      reader_->RejectUnknown(
          w, wp_path,
          {"name", "axis", "angle_deg", "rpy_deg", "matrix", "velocity", "acceleration",
           "acceleration_frame", "omega", "alpha", "angular_frame", "rotation_center"});
      Waypoint wp;
      if (const Json* n = Find(w, "name")) {
        const std::string n_path = Field(wp_path, "name");
        wp.label = reader_->String(*n, n_path);
        if (wp.label.empty()) {
          reader_->Fail(n_path, "must not be empty");
        }
      }
      const std::string label = wp.label.empty() ? std::to_string(i) : wp.label;
      if (const auto [it, fresh] = labels.emplace(label, wp_path); !fresh) {
        reader_->Fail(Field(wp_path, "name"),
                      "waypoint '" + Printable(label) + "' is already named by " + it->second);
      }
      // A rigid body's load depends on its accelerations, not on its velocity: checked, unused.
      if (const Json* vel = Find(w, "velocity")) {
        reader_->Vector3(*vel, Field(wp_path, "velocity"), "[vx, vy, vz]", kMaxSpeed, " m/s");
      }
      wp.motion = ParseMotion(w, wp_path, nullptr, {}, ParseOrientation(w, wp_path, false));
      waypoints.push_back(std::move(wp));
    }
    AddCases(ExpandWaypoints(name, spec_->part, waypoints, spec_->g));
  }

  // {"from": [x, y, z], "to": [x, y, z]} (file units, world frame), "v_max" (m/s), "a_max"
  // (m/s^2), "samples" (2 to 100000, default 11), and an orientation (default the identity).
  void ParseStraight(const Json& v, const std::string& path, const std::string& name) {
    const Json& s = reader_->Object(v, path);
    reader_->RejectUnknown(
        s, path,
        {"from", "to", "v_max", "a_max", "samples", "axis", "angle_deg", "rpy_deg", "matrix"});
    StraightMove move;
    move.from =
        reader_->Point3(reader_->Require(s, path, "from", ": [x, y, z]"), Field(path, "from"));
    move.to = reader_->Point3(reader_->Require(s, path, "to", ": [x, y, z]"), Field(path, "to"));
    if (!((move.to - move.from).norm() > 0.0)) {
      reader_->Fail(Field(path, "to"),
                    "is the same point as 'from': a straight move needs a distance");
    }
    move.v_max = reader_->Positive(reader_->Require(s, path, "v_max"), Field(path, "v_max"),
                                   kMaxSpeed, " m/s");
    move.a_max = reader_->Positive(reader_->Require(s, path, "a_max"), Field(path, "a_max"),
                                   kMaxAcceleration, " m/s^2");
    move.samples = 11;
    if (const Json* n = Find(s, "samples")) {
      const std::string n_path = Field(path, "samples");
      const double x = reader_->Number(*n, n_path, std::numeric_limits<double>::max());
      if (!(x == std::floor(x) && x >= 2 && x <= kMaxSweepSteps)) {
        reader_->Fail(n_path, "must be a whole number in [2, " + Compact(kMaxSweepSteps) +
                                  "] (got " + Compact(x) + ")");
      }
      move.samples = static_cast<int>(x);
    }
    move.orientation = ParseOrientation(s, path, false);
    const TrapezoidalProfile profile = move.Profile();
    std::string why;
    if (!profile.IsValid(&why)) {
      reader_->Fail(path, why);
    }
    if (profile.Duration() > kMaxDuration) {
      reader_->Fail(path, "takes " + Compact(profile.Duration()) + " s (at most " +
                              Compact(kMaxDuration) + " s): check v_max and a_max");
    }
    try {
      AddCases(ExpandStraightMove(name, spec_->part, move, spec_->g));
    } catch (const std::invalid_argument& e) {  // unreachable: the fields are checked above
      reader_->Fail(path, e.what());
    }
  }

  // "x", "y", "z" or a nonzero [ax, ay, az], returned as a unit vector.
  Eigen::Vector3d Axis(const Json& v, const std::string& path) {
    reader_->SetCurrent(path);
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
      reader_->Fail(
          path, "unknown axis '" + Printable(s) + "' (valid: \"x\", \"y\", \"z\" or [ax, ay, az])");
    }
    if (!v.is_array()) {
      reader_->TypeError(v, path, "\"x\", \"y\", \"z\" or [ax, ay, az]");
    }
    const Json& a = reader_->Tuple(v, path, 3, "\"x\", \"y\", \"z\" or [ax, ay, az]");
    Eigen::Vector3d axis;
    for (int k = 0; k < 3; ++k) {
      axis[k] = reader_->Number(a[k], Item(path, k), kMaxLength);
    }
    // stableNorm: [1e-200, 1e-200, 0] is a direction, not zero.
    const double norm = axis.stableNorm();
    if (!(norm > 0.0)) {
      reader_->Fail(path, "must be a nonzero vector (got [0, 0, 0])");
    }
    return axis / norm;
  }

  void AddCases(std::vector<LoadCase> cases) {
    if (spec_->loads.size() + cases.size() > kMaxLoadCases) {
      reader_->Fail("loads", "has more than " + std::to_string(kMaxLoadCases) +
                                 " load cases with the sweeps expanded");
    }
    for (auto& c : cases) {
      spec_->loads.push_back(std::move(c));
    }
  }

  FieldReader* reader_;
  PartGiven given_;  // which of part.mass and part.com there are, for the messages
  DesignSpec* spec_;
};

}  // namespace

void ReadLoads(FieldReader& reader, const Json& v, PartGiven given, DesignSpec* spec) {
  LoadsReader(&reader, given, spec).Read(v);
}

}  // namespace holdfast::detail
