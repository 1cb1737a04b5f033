// The instance file of docs/outputs.md: values read back, unit scaling, sweep expansion, and one
// InputError with the right field for each class of bad input.
#include "holdfast/io/instance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "sanitizer_slowdown.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

const std::filesystem::path kSourceDir = HOLDFAST_SOURCE_DIR;

// A minimal valid instance with `extra` spliced into the top-level object.
std::string Minimal(const std::string& extra = {}) {
  return R"({"cups": [{"shape": "square", "side": 0.2}], "vacuum": {"level": 0.64},
            "part": {"mass": 10, "com": [0, 0, -0.1]},
            "loads": [{"name": "w", "wrench": [0, 0, -10, 0, 0, 0]}])" +
         (extra.empty() ? std::string() : ", " + extra) + "}";
}

// Expects ParseInstance(text) to throw InputError naming `field` exactly, with `substring` in
// the problem.
void ExpectInputError(const std::string& text, const std::string& field,
                      const std::string& substring) {
  SCOPED_TRACE(text);
  try {
    ParseInstance(text, "test.json");
    ADD_FAILURE() << "no InputError; expected field '" << field << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "test.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.problem().find(substring), std::string::npos)
        << "problem '" << e.problem() << "' lacks '" << substring << "'";
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

class TempDir {
 public:
  TempDir() {
    // The process id keeps concurrent runs (other build trees, ctest -j) apart.
    path_ = std::filesystem::temp_directory_path() /
            ("holdfast_instance_test_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

TEST(InstanceTest, PaperExampleValues) {
  // The numbers of instances/paper_example.json (docs/model.md "Reproducing the paper").
  const Instance inst = LoadInstance(kSourceDir / "instances" / "paper_example.json");
  EXPECT_EQ(inst.name, "paper-example");
  EXPECT_DOUBLE_EQ(inst.length_unit, 1.0);
  EXPECT_DOUBLE_EQ(inst.p_atm, 97500.0);
  EXPECT_DOUBLE_EQ(inst.g, 9.81);
  ASSERT_TRUE(inst.has_part);
  EXPECT_NEAR(inst.part.mass * inst.g, 333.0, 1e-12);  // Mg = 333 N
  EXPECT_EQ(inst.part.com, Eigen::Vector3d(0.162, 0.0, -0.424));
  EXPECT_TRUE(inst.part.inertia.isZero());  // "inertia neglected"
  ASSERT_TRUE(inst.hold.friction.has_value());
  EXPECT_DOUBLE_EQ(*inst.hold.friction, 0.5);
  EXPECT_DOUBLE_EQ(inst.hold.vacuum_level, 0.64);
  ASSERT_TRUE(inst.vacuum_max.has_value());
  EXPECT_DOUBLE_EQ(*inst.vacuum_max, 0.8);
  EXPECT_DOUBLE_EQ(inst.hold.safety_detach, 1.0);
  EXPECT_DOUBLE_EQ(inst.hold.safety_slip, 1.0);
  ASSERT_EQ(inst.cups.size(), 1u);
  EXPECT_EQ(inst.cups[0].lip.shape(), LipShape::kSquare);
  EXPECT_NEAR(inst.cups[0].lip.Area(), 0.04, 1e-15);
  EXPECT_NEAR(inst.cups[0].lip.Length(), 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(inst.cups[0].stiffness, 1.0);
  EXPECT_TRUE(inst.warnings.empty());

  ASSERT_EQ(inst.loads.size(), 91u);
  // beta = 90: F = (0, -Mg, 0), T = (Mg z_G, 0, -Mg x_G) (docs/model.md; docs/outputs.md's
  // example).
  const LoadCase& last = inst.loads.back();
  EXPECT_EQ(last.name, "tilt@90");
  EXPECT_NEAR(last.wrench.force.x(), 0.0, 1e-12);
  EXPECT_NEAR(last.wrench.force.y(), -333.0, 1e-9);
  EXPECT_NEAR(last.wrench.force.z(), 0.0, 1e-9);
  EXPECT_NEAR(last.wrench.torque.x(), 333.0 * -0.424, 1e-9);
  EXPECT_NEAR(last.wrench.torque.y(), 0.0, 1e-9);
  EXPECT_NEAR(last.wrench.torque.z(), -333.0 * 0.162, 1e-9);
  // beta = 0: the weight pulls straight off, F = (0, 0, -Mg), T = (0, Mg x_G, 0).
  const LoadCase& first = inst.loads.front();
  EXPECT_NEAR(first.wrench.force.z(), -333.0, 1e-9);
  EXPECT_NEAR(first.wrench.torque.y(), 333.0 * 0.162, 1e-9);
}

TEST(InstanceTest, SweepNamesTiltAt0To90) {
  const Instance inst = LoadInstance(kSourceDir / "instances" / "paper_example.json");
  ASSERT_EQ(inst.loads.size(), 91u);
  for (int i = 0; i <= 90; ++i) {
    EXPECT_EQ(inst.loads[i].name, "tilt@" + std::to_string(i));
    EXPECT_EQ(inst.loads[i].group, "tilt");
    ASSERT_TRUE(inst.loads[i].parameter.has_value());
    EXPECT_DOUBLE_EQ(*inst.loads[i].parameter, i);
  }
}

TEST(InstanceTest, MillimetresScaleLengthsOnly) {
  const std::string text = R"({
    "units": {"length": "mm"},
    "part": {"mass": 2.5, "com": [10, 20, -30], "inertia": [[1, 0, 0], [0, 2, 0], [0, 0, 3]]},
    "cups": [
      {"shape": "circle", "diameter": 50, "center": [100, -40]},
      {"shape": "square", "side": 20, "center": [0, 0], "angle_deg": 30},
      {"shape": "rectangle", "size": [60, 30], "center": [-200, 100], "stiffness": 2},
      {"shape": "oval", "size": [40, 20]},
      {"shape": "rounded_rectangle", "size": [40, 20], "corner_radius": 5},
      {"shape": "polygon", "lip": [[0, 0], [40, 0], [20, 30]], "center": [0, -100]}
    ],
    "vacuum": {"level": 0.5},
    "loads": [{"name": "given", "wrench": [1, 2, 3, 4, 5, 6]},
              {"name": "up", "pose": {"axis": "x", "angle_deg": 0}}]
  })";
  const Instance inst = ParseInstance(text, "mm.json");
  EXPECT_DOUBLE_EQ(inst.length_unit, 0.001);
  EXPECT_EQ(inst.name, "mm");
  // Mass (kg) and inertia (kg m^2) are never scaled.
  EXPECT_DOUBLE_EQ(inst.part.mass, 2.5);
  EXPECT_NEAR((inst.part.com - Eigen::Vector3d(0.010, 0.020, -0.030)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(inst.part.inertia(2, 2), 3.0);
  ASSERT_EQ(inst.cups.size(), 6u);
  const auto& c = inst.cups;
  EXPECT_NEAR(c[0].lip.Area(), kPi * 0.025 * 0.025, 1e-15);
  EXPECT_NEAR((c[0].lip.center() - Eigen::Vector2d(0.1, -0.04)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(c[1].lip.Area(), 0.02 * 0.02, 1e-15);
  // The square turned by 30 deg: its first corner (-L/2, -L/2) rotated.
  const Eigen::Vector2d corner =
      Eigen::Rotation2Dd(kPi / 6).toRotationMatrix() * Eigen::Vector2d(-0.01, -0.01);
  bool found = false;
  for (const auto& v : c[1].lip.Vertices()) found = found || (v - corner).norm() < 1e-15;
  EXPECT_TRUE(found);
  EXPECT_NEAR(c[2].lip.Area(), 0.06 * 0.03, 1e-15);
  EXPECT_DOUBLE_EQ(c[2].stiffness, 2.0);
  EXPECT_NEAR((c[2].lip.AreaCentroid() - Eigen::Vector2d(-0.2, 0.1)).norm(), 0.0, 1e-15);
  // Oval: the default corner radius min(size)/2 = 10 mm; area w h - (4 - pi) r^2.
  EXPECT_EQ(c[3].lip.shape(), LipShape::kRoundedRectangle);
  EXPECT_NEAR(c[3].lip.Area(), 0.04 * 0.02 - (4 - kPi) * 0.01 * 0.01, 1e-15);
  EXPECT_NEAR(c[4].lip.Area(), 0.04 * 0.02 - (4 - kPi) * 0.005 * 0.005, 1e-15);
  // Polygon given relative to its centre: triangle of base 40 mm and height 30 mm.
  EXPECT_NEAR(c[5].lip.Area(), 0.5 * 0.04 * 0.03, 1e-15);
  EXPECT_NEAR((c[5].lip.AreaCentroid() - Eigen::Vector2d(0.02, -0.09)).norm(), 0.0, 1e-15);
  // Wrenches are in N and N m: not scaled.
  ASSERT_EQ(inst.loads.size(), 2u);
  EXPECT_EQ(inst.loads[0].wrench.ToArray(), (std::array<double, 6>{1, 2, 3, 4, 5, 6}));
  // The pose's torque uses the scaled com: T = r_G x (0, 0, -m g).
  const double w = 2.5 * 9.81;
  EXPECT_NEAR(inst.loads[1].wrench.torque.x(), -0.020 * w, 1e-12);
  EXPECT_NEAR(inst.loads[1].wrench.torque.y(), 0.010 * w, 1e-12);
}

TEST(InstanceTest, CentimetresAndRadius) {
  const Instance inst = ParseInstance(
      R"({"units": {"length": "cm"}, "cups": [{"shape": "circle", "radius": 2.5}],
          "vacuum": {"level": 0.5}})",
      "cm.json");
  ASSERT_EQ(inst.cups.size(), 1u);
  EXPECT_NEAR(inst.cups[0].lip.Area(), kPi * 0.025 * 0.025, 1e-15);
  EXPECT_TRUE(inst.loads.empty());  // allowed here; the command reports it
}

TEST(InstanceTest, DefaultsAndOptionalSections) {
  const Instance inst =
      ParseInstance(R"({"loads": [{"wrench": [0, 0, -1, 0, 0, 0]}]})", "some/dir/defaults.json");
  EXPECT_EQ(inst.name, "defaults");
  EXPECT_EQ(inst.source, "some/dir/defaults.json");
  EXPECT_DOUBLE_EQ(inst.p_atm, 101325.0);
  EXPECT_DOUBLE_EQ(inst.g, 9.81);
  EXPECT_FALSE(inst.has_part);
  EXPECT_FALSE(inst.hold.friction.has_value());
  EXPECT_FALSE(inst.vacuum_max.has_value());
  EXPECT_TRUE(inst.cups.empty());
  ASSERT_EQ(inst.loads.size(), 1u);
  EXPECT_EQ(inst.loads[0].name, "load0");
  EXPECT_TRUE(inst.loads[0].group.empty());
  EXPECT_FALSE(inst.loads[0].parameter.has_value());
}

TEST(InstanceTest, PoseWithAccelerationAndVectorAxis) {
  // At angle 0 the gripper's Z is up: F = m (g_world - a) = (0, 0, -m (g + a_z)).
  const Instance inst = ParseInstance(Minimal(R"("safety": {"detach": 1.5, "slip": 2})"), "t.json");
  EXPECT_DOUBLE_EQ(inst.hold.safety_detach, 1.5);
  EXPECT_DOUBLE_EQ(inst.hold.safety_slip, 2.0);
  EXPECT_EQ(inst.hold.redundancy, 0);
  EXPECT_EQ(ParseInstance(Minimal(R"("safety": {"redundancy": 1})"), "t.json").hold.redundancy, 1);
  const Instance lift = ParseInstance(
      R"({"part": {"mass": 2, "com": [0, 0, 0]}, "environment": {"g": 10},
          "loads": [{"name": "lift", "pose": {"axis": "x", "angle_deg": 0},
                     "acceleration": [0, 0, 5]},
                    {"name": "side", "pose": {"axis": [0, 2, 0], "angle_deg": 90}},
                    {"name": "inner", "pose": {"angle_deg": 0, "acceleration": [0, 0, -10]}}]})",
      "t.json");
  ASSERT_EQ(lift.loads.size(), 3u);
  EXPECT_NEAR(lift.loads[0].wrench.force.z(), -2 * 15.0, 1e-12);
  // Turned 90 deg about Y: gravity (0, 0, -g) seen in the gripper frame is along +X.
  EXPECT_NEAR(std::abs(lift.loads[1].wrench.force.x()), 20.0, 1e-12);
  EXPECT_NEAR(lift.loads[1].wrench.force.z(), 0.0, 1e-12);
  // Free fall: no load.
  EXPECT_NEAR(lift.loads[2].wrench.force.norm(), 0.0, 1e-12);
}

TEST(InstanceTest, SweepDownwardsAndFractionalStep) {
  const Instance inst = ParseInstance(
      R"({"part": {"mass": 1, "com": [0, 0, 0]},
          "loads": [{"name": "b", "sweep": {"axis": "y", "from_deg": 1, "to_deg": 0,
                                             "step_deg": 0.25}}]})",
      "t.json");
  ASSERT_EQ(inst.loads.size(), 5u);
  EXPECT_EQ(inst.loads[0].name, "b@1");
  EXPECT_EQ(inst.loads[1].name, "b@0.75");
  EXPECT_EQ(inst.loads[4].name, "b@0");
}

TEST(InstanceTest, UnknownFieldsAreErrorsNamingTheClosestField) {
  // A misspelt key would drop its value (a load's acceleration, a cup's size): an error at its
  // path, with the valid key one edit away (a letter dropped, added, changed or two swapped;
  // case ignored), or the valid keys when none is that close.
  ExpectInputError(Minimal(R"("colour": "red")"), "colour",
                   "unknown field (valid here: name, description, units, environment, tcp, part");
  ExpectInputError(Minimal(R"("optimize": {"anything": [1, 2]})"), "optimize.anything",
                   "unknown field (valid here: cup, count");
  ExpectInputError(
      R"({"part": {"mass": 1, "com": [0, 0, 0]},
          "loads": [{"name": "up", "pose": {"axis": "x", "angle_deg": 0}, "acceleraton": [0, 0, 5]}]})",
      "loads[0].acceleraton", "unknown field (did you mean 'acceleration'?)");
  ExpectInputError(
      R"({"part": {"mass": 1, "com": [0, 0, 0]},
          "loads": [{"name": "up", "pose": {"axis": "x", "angle_deg": 0, "omgea": [0, 0, 1]}}]})",
      "loads[0].pose.omgea", "did you mean 'omega'?");  // two letters swapped: one edit
  ExpectInputError(R"({"cups": [{"shape": "circle", "Diameter": 0.05}], "vacuum": {"level": 0.5}})",
                   "cups[0].Diameter", "did you mean 'diameter'?");
  ExpectInputError(
      R"({"cups": [{"catalog": "flat-50", "centre": [0, 0]}], "vacuum": {"level": 0.5}})",
      "cups[0].centre", "did you mean 'center'?");
  ExpectInputError(Minimal(R"("environment": {"gravity": 9.81})"), "environment.gravity",
                   "unknown field (valid here: p_atm, g;");
  ExpectInputError(R"({"part": {"mass": 1, "com": [0, 0, 0], "frictoin": 0.5}})", "part.frictoin",
                   "did you mean 'friction'?");
  ExpectInputError(R"({"part": {"density": 2500, "thicknes": 0.006}})", "part.thicknes",
                   "did you mean 'thickness'?");
  ExpectInputError(R"({"vacuum": {"levl": 0.5}})", "vacuum.levl", "did you mean 'level'?");
  ExpectInputError(R"({"units": {"lenght": "mm"}})", "units.lenght", "did you mean 'length'?");
  ExpectInputError(
      Minimal(R"("optimize": {"cup": {"shape": "circle", "diameter": 0.05, "sise": 1}})"),
      "optimize.cup.sise", "unknown field (valid here: shape, center");
}

TEST(InstanceTest, RemarksAreAllowedInEveryObject) {
  // "note", "description" and "comment" are for people: read nowhere, rejected nowhere.
  const Instance inst = ParseInstance(
      R"({"note": "n", "description": "d", "units": {"length": "mm", "comment": "c"},
          "environment": {"g": 9.81, "note": "n"},
          "part": {"mass": 10, "com": [0, 0, -100], "description": "steel",
                   "face": {"outer": [[-300, -200], [300, -200], [300, 200], [-300, 200]],
                            "note": "top"}},
          "cups": [{"shape": "square", "side": 200, "comment": "c"},
                   {"catalog": "flat-50", "center": [200, 0], "note": "n"}],
          "vacuum": {"level": 0.64, "note": "n"}, "safety": {"detach": 1.5, "note": "n"},
          "loads": [{"name": "w", "wrench": [0, 0, -10, 0, 0, 0], "comment": "weight"},
                    {"name": "p", "pose": {"axis": "x", "angle_deg": 10, "note": "n"}}],
          "optimize": {"cup": {"shape": "circle", "diameter": 50, "note": "n"}, "note": "n"}})",
      "r.json");
  EXPECT_TRUE(inst.warnings.empty()) << inst.warnings.front();
  EXPECT_EQ(inst.cups.size(), 2u);
  EXPECT_EQ(inst.loads.size(), 2u);
}

TEST(InstanceTest, VacuumAboveMaxWarns) {
  const Instance inst = ParseInstance(
      R"({"cups": [{"shape": "circle", "diameter": 0.05}], "vacuum": {"level": 0.9, "max": 0.8}})",
      "w.json");
  const std::vector<std::string> expected = {"w.json: vacuum.level 0.9 is above vacuum.max 0.8"};
  EXPECT_EQ(inst.warnings, expected);
}

TEST(InstanceTest, MissingVacuumWarnsWithTheDefault) {
  // Without cups the vacuum block may be left out (an optimize instance), but the level the
  // layout is judged at, 64 % (HoldOptions' default), must not be taken silently.
  const Instance none = ParseInstance(R"({"part": {"mass": 1, "com": [0, 0, 0]}})", "v.json");
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_EQ(none.warnings[0],
            "v.json: field 'vacuum': not given, so vacuum.level is 64.0 % of p_atm (the default) "
            "and nothing bounds it: give \"vacuum\": {\"level\": ..., \"max\": ...}");
  EXPECT_DOUBLE_EQ(none.hold.vacuum_level, 0.64);
  const Instance no_level = ParseInstance(R"({"vacuum": {"max": 0.9}})", "v.json");
  ASSERT_EQ(no_level.warnings.size(), 1u);
  EXPECT_NE(no_level.warnings[0].find("field 'vacuum.level': not given, so it is 64.0 %"),
            std::string::npos)
      << no_level.warnings[0];
}

// A plate of 500 x 300 with a 50 across cup, both in `unit` of the file ("" for none).
std::string Plate(const std::string& units, double scale = 1.0) {
  const std::string u = units.empty() ? "" : R"("units": {"length": ")" + units + R"("}, )";
  auto n = [scale](double v) { return std::to_string(v * scale); };
  return "{" + u + R"("part": {"mass": 1.15, "com": [)" + n(250) + ", " + n(150) + R"(, 0],
          "face": {"outer": [[0, 0], [)" +
         n(500) + R"(, 0], [)" + n(500) + ", " + n(300) + R"(], [0, )" + n(300) + R"(]]}},
          "cups": [{"shape": "circle", "diameter": )" +
         n(50) + R"(, "center": [)" + n(250) + ", " + n(150) + R"(]}], "vacuum": {"level": 0.64}})";
}

TEST(InstanceTest, ImplausibleSizesNameTheUnitMistake) {
  // A 500 x 300 mm plate with a 50 mm cup, written without units: read in metres, its face is
  // 500 m across (over the 20 m of kPlausibleFaceMax) and its cup 50 m (over 1 m).
  const Instance metres = ParseInstance(Plate(""), "p.json");
  const std::vector<std::string> expected = {
      "p.json: field 'part.face': 500 m across: implausible for a gripped part's face (more than "
      "20 m); units.length is not given, so lengths are metres: did you mean \"units\": "
      "{\"length\": \"mm\"}?",
      "p.json: field 'cups[0]': 50 m across: implausible for a suction cup (more than 1 m); "
      "units.length is not given, so lengths are metres: did you mean \"units\": {\"length\": "
      "\"mm\"}?"};
  EXPECT_EQ(metres.warnings, expected);
  // The same with units.length "m" given: the advice names it.
  const Instance m = ParseInstance(Plate("m"), "p.json");
  ASSERT_EQ(m.warnings.size(), 2u);
  EXPECT_NE(m.warnings[0].find("500 m across: implausible for a gripped part's face (more than "
                               "20 m); units.length is \"m\": did you mean \"mm\"?"),
            std::string::npos)
      << m.warnings[0];
  // Given in mm, it is a plate of 0.5 m and a cup of 50 mm: nothing to say.
  EXPECT_TRUE(ParseInstance(Plate("mm"), "p.json").warnings.empty());
  // A plate in metres (0.5 x 0.3) read as mm: 0.5 mm across, under kPlausibleFaceMin (1 mm),
  // and a cup of 0.05 mm, under kPlausibleCupMin (0.5 mm); in metres both are plausible.
  const Instance tiny = ParseInstance(Plate("mm", 0.001), "p.json");
  ASSERT_EQ(tiny.warnings.size(), 2u);
  EXPECT_NE(tiny.warnings[0].find("field 'part.face': 0.5 mm across: implausible for a gripped "
                                  "part's face (less than 1 mm); units.length is \"mm\": did you "
                                  "mean \"m\"?"),
            std::string::npos)
      << tiny.warnings[0];
  EXPECT_NE(tiny.warnings[1].find("field 'cups[0]': 0.05 mm across"), std::string::npos)
      << tiny.warnings[1];
  // 20 m is the limit itself, not beyond it (its cup, 2 m, is beyond 1 m).
  const Instance limit = ParseInstance(Plate("m", 0.04), "p.json");
  ASSERT_EQ(limit.warnings.size(), 1u);
  EXPECT_NE(limit.warnings[0].find("field 'cups[0]': 2 m across"), std::string::npos)
      << limit.warnings[0];
}

TEST(InstanceTest, ImplausibleMassWarns) {
  // Over kPlausibleMassMax (10 t), given or derived: 2 mm steel (15.7 kg/m^2) over a face of
  // 500 x 300 read as metres is 15.7 * 150000 = 2355000 kg.
  const Instance given = ParseInstance(
      R"({"units": {"length": "mm"}, "part": {"mass": 20000, "com": [0, 0, 0]}})", "m.json");
  ASSERT_GE(given.warnings.size(), 1u);
  EXPECT_NE(given.warnings[0].find("field 'part.mass': 2e+04 kg: implausible"), std::string::npos)
      << given.warnings[0];
  const Instance derived = ParseInstance(
      R"({"part": {"areal_density": 15.7, "thickness": 0.002,
                   "face": {"outer": [[0, 0], [500, 0], [500, 300], [0, 300]]}},
          "vacuum": {"level": 0.6}})",
      "m.json");
  ASSERT_EQ(derived.warnings.size(), 2u);  // the face, then the mass
  EXPECT_NE(derived.warnings[1].find("field 'part.areal_density': gives a mass of 2.355e+06 kg "
                                     "(15.7 kg/m^2 over 1.5e+05 m^2 of face)"),
            std::string::npos)
      << derived.warnings[1];
}

TEST(InstanceTest, CatalogueWarningsAndErrorsReachTheInstance) {
  TempDir dir;
  // A catalogue cup with a misspelt key: an error naming the catalogue, the cup and the key.
  dir.Write("typo.json", R"({"cups": [{"id": "a", "shape": "circle", "diametre": 50,
                                        "part_number": "A-1", "height": 30}],
                             "units": {"length": "mm"}})");
  const auto inst_typo = dir.Write("i.json", R"({"catalog": "typo.json"})");
  try {
    LoadInstance(inst_typo);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir.path() / "typo.json").string());
    EXPECT_EQ(e.field(), "cups[0].diametre");
    EXPECT_EQ(e.problem(), "unknown field (did you mean 'diameter'?)");
  }
  // A catalogue cup of 50 m (in a catalogue without units): its warning is the instance's.
  dir.Write("big.json", R"({"cups": [{"id": "a", "shape": "circle", "diameter": 50,
                                       "part_number": "A-1", "height": 0.03}]})");
  const Instance inst = LoadInstance(dir.Write("j.json", R"({"catalog": "big.json",
      "vacuum": {"level": 0.6}})"));
  ASSERT_EQ(inst.warnings.size(), 1u);
  EXPECT_EQ(inst.warnings[0].rfind((dir.path() / "big.json").string() +
                                       ": field 'cups[0]': 50 m across: implausible for a suction "
                                       "cup (more than 1 m); units.length is not given",
                                   0),
            0u)
      << inst.warnings[0];
}

// A DXF of a W x H rectangle (closed LWPOLYLINE) with $INSUNITS = `insunits` in its header.
std::string RectangleDxf(int insunits, int w, int h) {
  const std::string W = std::to_string(w), H = std::to_string(h);
  return "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n" + std::to_string(insunits) +
         "\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n90\n4\n70\n1\n10\n0\n20\n0\n10\n" +
         W + "\n20\n0\n10\n" + W + "\n20\n" + H + "\n10\n0\n20\n" + H + "\n0\nENDSEC\n0\nEOF\n";
}

TEST(InstanceTest, DxfUnitsThatNameNoUnitAndImplausibleDrawingsWarn) {
  TempDir dir;
  // $INSUNITS 0 (unitless) and 3 (no length unit in the DXF reference): read as mm, said so.
  for (const int code : {0, 3}) {
    SCOPED_TRACE(code);
    dir.Write("plate.dxf", RectangleDxf(code, 500, 300));
    const Instance inst = LoadInstance(dir.Write(
        "i.json", R"({"part": {"face": {"dxf": "plate.dxf"}}, "vacuum": {"level": 0.6}})"));
    EXPECT_NEAR(Area(*inst.face), 0.5 * 0.3, 1e-15);  // 500 x 300 mm
    ASSERT_EQ(inst.warnings.size(), 1u);
    EXPECT_NE(
        inst.warnings[0].find("field 'part.face.dxf': " + (dir.path() / "plate.dxf").string() +
                              ": $INSUNITS = " + std::to_string(code)),
        std::string::npos)
        << inst.warnings[0];
    EXPECT_NE(inst.warnings[0].find(": the drawing is read in mm (0.001 m per unit)"),
              std::string::npos)
        << inst.warnings[0];
  }
  // $INSUNITS 6 (m) on a drawing of 500 x 300: 500 m across, and the advice is the DXF's scale,
  // not units.length (which the drawing does not use).
  dir.Write("plate.dxf", RectangleDxf(6, 500, 300));
  const Instance m = LoadInstance(
      dir.Write("i.json", R"({"part": {"face": {"dxf": "plate.dxf"}}, "vacuum": {"level": 0.6}})"));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("field 'part.face': 500 m across: implausible for a gripped part's "
                               "face (more than 20 m); the drawing is read at 1 m per unit "
                               "($INSUNITS = 6 (m)): if it is drawn in mm, give "
                               "\"part.face.scale\": 0.001"),
            std::string::npos)
      << m.warnings[0];
}

TEST(InstanceTest, FaceDxfResolvesAgainstBaseDir) {
  TempDir dir;
  // A 10 x 10 square as a closed LWPOLYLINE.
  dir.Write("face.dxf",
            "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n90\n4\n70\n1\n10\n0\n20\n0\n10\n10\n20\n0\n"
            "10\n10\n20\n10\n10\n0\n20\n10\n0\nENDSEC\n0\nEOF\n");
  const std::string text =
      R"({"part": {"face": {"dxf": "face.dxf", "scale": 0.001}}, "loads": []})";
  const auto file = dir.Write("with_dxf.json", text);
  EXPECT_NO_THROW(LoadInstance(file));
  EXPECT_NEAR(Area(*LoadInstance(file).face), 1e-4, 1e-18);  // (10 mm)^2
  const auto missing =
      dir.Write("missing_dxf.json", R"({"part": {"face": {"dxf": "nowhere.dxf"}}})");
  try {
    LoadInstance(missing);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "part.face.dxf");
    EXPECT_NE(e.problem().find("cannot read file"), std::string::npos);
  }
}

TEST(InstanceTest, UnreadableFiles) {
  TempDir dir;
  for (const auto& p : {dir.path() / "absent.json", dir.path()}) {
    try {
      LoadInstance(p);
      ADD_FAILURE() << "no InputError for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.field(), "");
      EXPECT_EQ(e.problem().rfind("cannot read file: ", 0), 0u) << e.problem();
    }
  }
}

TEST(InstanceTest, MalformedJsonGivesLineAndColumn) {
  ExpectInputError("{\n  \"name\": \"x\",\n  \"cups\": [1, 2,,]\n}", "",
                   "malformed JSON at line 3, column 17");
  // Truncated: the position is the end of the text.
  ExpectInputError("{\"cups\": [\n", "", "malformed JSON at line 2, column 1");
  ExpectInputError("", "", "malformed JSON at line 1, column 1: empty file");
  // Overflowing numbers are not representable: nlohmann reports them without a position.
  ExpectInputError("{\n\"part\": {\"mass\": 1e400}}", "", "malformed JSON at line 2, column ");
  ExpectInputError("{\"a\": NaN}", "", "malformed JSON at line 1, column 7");
  ExpectInputError(std::string("\x89PNG\r\n\x1a\n\0\0", 10), "", "malformed JSON at line 1");
  ExpectInputError("[1, 2]", "", "expected a JSON object at the top level, got array");
}

struct BadCase {
  const char* what;
  std::string text;
  const char* field;
  const char* substring;
};

// One line per case for gtest's messages (else a byte dump of the struct): its name, the field
// and the words the error must name, and the instance text, control characters escaped.
void PrintTo(const BadCase& c, std::ostream* os) {
  *os << "'" << c.what << "': field '" << c.field << "', problem containing '" << c.substring
      << "', text ";
  for (const char ch : c.text) {
    if (ch == '\n') {
      *os << "\\n";
    } else if (std::iscntrl(static_cast<unsigned char>(ch))) {
      *os << "\\x" << std::hex << static_cast<int>(static_cast<unsigned char>(ch)) << std::dec;
    } else {
      *os << ch;
    }
  }
}

class InstanceErrorTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(InstanceErrorTest, NamesTheField) {
  ExpectInputError(GetParam().text, GetParam().field, GetParam().substring);
}

const std::string kPart = R"("part": {"mass": 10, "com": [0, 0, -0.1]})";
const std::string kVac = R"("vacuum": {"level": 0.64})";

std::string Cups(const std::string& cup) {
  return "{" + kVac + R"(, "cups": [{"shape": "square", "side": 0.1}, )" + cup + "]}";
}
std::string Loads(const std::string& load, const std::string& part = kPart) {
  return "{" + part + R"(, "loads": [{"name": "ok", "wrench": [0, 0, 0, 0, 0, 0]}, )" + load + "]}";
}

INSTANTIATE_TEST_SUITE_P(
    Classes, InstanceErrorTest,
    ::testing::Values(
        BadCase{"name type", R"({"name": 3})", "name", "expected a string, got number"},
        BadCase{"unit", R"({"units": {"length": "ft"}})", "units.length",
                "unknown length unit 'ft' (valid: m, mm, cm)"},
        BadCase{"p_atm", R"({"environment": {"p_atm": 0}})", "environment.p_atm",
                "must be a positive number (got 0)"},
        BadCase{"g type", R"({"environment": {"g": "9.81"}})", "environment.g",
                "expected a number, got string"},
        BadCase{"mass", R"({"part": {"mass": -1}})", "part.mass",
                "must be a positive number (got -1)"},
        BadCase{"mass huge", R"({"part": {"mass": 1e308}})", "part.mass", "must be at most"},
        BadCase{"com size", R"({"part": {"com": [0, 0]}})", "part.com",
                "expected [x, y, z], got an array of 2 elements"},
        BadCase{"com type", R"({"part": {"com": [0, "a", 0]}})", "part.com[1]",
                "expected a number, got string"},
        BadCase{"inertia", R"({"part": {"inertia": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}})",
                "part.inertia", "must be symmetric"},
        BadCase{"inertia rows", R"({"part": {"inertia": [[1, 0, 0], [0, 1], [0, 0, 1]]}})",
                "part.inertia[1]", "got an array of 2 elements"},
        BadCase{"friction", R"({"part": {"friction": -0.1}})", "part.friction", ">= 0"},
        BadCase{"face", R"({"part": {"face": {"outer": [[0, 0], [1, 0]]}}})", "part.face.outer",
                "at least 3 points"},
        BadCase{"face neither", R"({"part": {"face": {}}})", "part.face", "'outer'"},
        BadCase{"cups type", R"({"cups": {"shape": "circle"}})", "cups",
                "expected an array, got object"},
        BadCase{"cup type", Cups("7"), "cups[1]", "expected an object, got number"},
        BadCase{"shape missing", Cups(R"({"side": 1})"), "cups[1].shape", "is required"},
        BadCase{"circuit empty", Cups(R"({"shape": "square", "side": 0.1, "circuit": ""})"),
                "cups[1].circuit", "must not be empty"},
        BadCase{"circuit number", Cups(R"({"catalog": "flat-50", "circuit": 2})"),
                "cups[1].circuit", "expected a string"},
        BadCase{"shape unknown", Cups(R"({"shape": "hexagon"})"), "cups[1].shape",
                "unknown shape 'hexagon' (valid: circle, square"},
        BadCase{"diameter", Cups(R"({"shape": "circle", "diameter": -0.05})"), "cups[1].diameter",
                "must be a positive number (got -0.05)"},
        BadCase{"diameter missing", Cups(R"({"shape": "circle"})"), "cups[1].diameter",
                "is required"},
        BadCase{"both", Cups(R"({"shape": "circle", "diameter": 1, "radius": 1})"), "cups[1]",
                "not both"},
        BadCase{"side huge", Cups(R"({"shape": "square", "side": 1e300})"), "cups[1].side",
                "must be at most 1000000 m"},
        BadCase{"side tiny", Cups(R"({"shape": "square", "side": 1e-300})"), "cups[1].side",
                "too small"},
        BadCase{"size", Cups(R"({"shape": "rectangle", "size": [0.1, 0]})"), "cups[1].size[1]",
                "must be a positive number (got 0)"},
        BadCase{"corner", Cups(R"({"shape": "slot", "size": [0.1, 0.04], "corner_radius": 0.03})"),
                "cups[1].corner_radius", "must be in [0, min(size)/2] = [0, 0.02] (got 0.03)"},
        BadCase{"center", Cups(R"({"shape": "square", "side": 1, "center": [0, 1e300]})"),
                "cups[1].center[1]", "too large"},
        BadCase{"angle", Cups(R"({"shape": "square", "side": 1, "angle_deg": true})"),
                "cups[1].angle_deg", "expected a number, got boolean"},
        BadCase{"stiffness", Cups(R"({"shape": "square", "side": 1, "stiffness": -1})"),
                "cups[1].stiffness", "must be a positive number (got -1)"},
        BadCase{"polygon 2", Cups(R"({"shape": "polygon", "lip": [[0, 0], [1, 0]]})"),
                "cups[1].lip", "at least 3 vertices"},
        BadCase{"polygon repeated",
                Cups(R"({"shape": "polygon", "lip": [[0, 0], [1, 0], [1, 0], [0, 1]]})"),
                "cups[1].lip", "repeated vertices"},
        BadCase{"polygon zero area",
                Cups(R"({"shape": "polygon", "lip": [[0, 0], [1, 0], [2, 0]]})"), "cups[1].lip",
                "zero area"},
        BadCase{"polygon bowtie",
                Cups(R"({"shape": "polygon", "lip": [[0, 0], [2, 2], [2, 0], [0, 1]]})"),
                "cups[1].lip", "self-intersecting"},
        BadCase{"polygon vertex", Cups(R"({"shape": "polygon", "lip": [[0, 0], [1, 0], [1]]})"),
                "cups[1].lip[2]", "expected [x, y]"},
        BadCase{"vacuum missing", R"({"cups": [{"shape": "square", "side": 0.1}]})", "vacuum",
                "is required"},
        BadCase{"level missing",
                R"({"cups": [{"shape": "square", "side": 0.1}], "vacuum": {"max": 0.8}})",
                "vacuum.level", "is required"},
        BadCase{"level range", R"({"vacuum": {"level": 1.2}})", "vacuum.level",
                "must be in [0, 1] (got 1.2)"},
        BadCase{"max range", R"({"vacuum": {"level": 0.5, "max": -0.1}})", "vacuum.max",
                "must be in [0, 1]"},
        BadCase{"safety", R"({"safety": {"slip": 0.5}})", "safety.slip", ">= 1 (got 0.5)"},
        BadCase{"redundancy 2", R"({"safety": {"redundancy": 2}})", "safety.redundancy",
                "in [0, 1]"},
        BadCase{"redundancy half", R"({"safety": {"redundancy": 0.5}})", "safety.redundancy",
                "must be 0 (every cup needed) or 1 (any one cup may be lost), got 0.5"},
        BadCase{"redundancy text", R"({"safety": {"redundancy": "one"}})", "safety.redundancy",
                "expected a number"},
        BadCase{"loads type", R"({"loads": 3})", "loads", "expected an array, got number"},
        BadCase{"load type unknown", Loads(R"({"spline": []})"), "loads[1]", "unknown load type"},
        BadCase{"load two types",
                Loads(R"({"wrench": [0, 0, 0, 0, 0, 0], "pose": {"angle_deg": 0}})"), "loads[1]",
                "has 'wrench' and 'pose'"},
        BadCase{"wrench size", Loads(R"({"wrench": [0, 0, 0]})"), "loads[1].wrench",
                "expected [Fx, Fy, Fz, Tx, Ty, Tz], got an array of 3 elements"},
        BadCase{"wrench value", Loads(R"({"wrench": [0, 0, 0, null, 0, 0]})"), "loads[1].wrench[3]",
                "expected a number, got null"},
        BadCase{"load name", Loads(R"({"name": 1, "wrench": [0, 0, 0, 0, 0, 0]})"), "loads[1].name",
                "expected a string"},
        BadCase{"duplicate", Loads(R"({"name": "ok", "wrench": [0, 0, 0, 0, 0, 0]})"),
                "loads[1].name", "already defined by loads[0]"},
        BadCase{"pose no part", Loads(R"({"pose": {"axis": "x", "angle_deg": 0}})", R"("note": 0)"),
                "loads[1].pose", "missing: part.mass and part.com"},
        BadCase{"sweep no mass",
                Loads(R"({"sweep": {"from_deg": 0, "to_deg": 1, "step_deg": 1}})",
                      R"("part": {"com": [0, 0, 0]})"),
                "loads[1].sweep", "missing: part.mass"},
        BadCase{"axis", Loads(R"({"pose": {"axis": "w", "angle_deg": 0}})"), "loads[1].pose.axis",
                "unknown axis 'w'"},
        BadCase{"axis zero", Loads(R"({"pose": {"axis": [0, 0, 0], "angle_deg": 0}})"),
                "loads[1].pose.axis", "nonzero"},
        BadCase{"angle missing", Loads(R"({"pose": {"axis": "x"}})"), "loads[1].pose.angle_deg",
                "is required"},
        BadCase{"step 0", Loads(R"({"sweep": {"from_deg": 0, "to_deg": 90, "step_deg": 0}})"),
                "loads[1].sweep.step_deg", "must be a positive number (got 0)"},
        BadCase{"step many",
                Loads(R"({"sweep": {"from_deg": 0, "to_deg": 1000000, "step_deg": 0.001}})"),
                "loads[1].sweep.step_deg", "at most 100000"},
        BadCase{"to missing", Loads(R"({"sweep": {"from_deg": 0, "step_deg": 1}})"),
                "loads[1].sweep.to_deg", "is required"},
        BadCase{"acceleration on wrench",
                Loads(R"({"wrench": [0, 0, 0, 0, 0, 0], "acceleration": [0, 0, 1]})"),
                "loads[1].acceleration", "only to a 'pose' or a 'sweep'"},
        BadCase{"acceleration size", Loads(R"({"pose": {"angle_deg": 0}, "acceleration": [0, 1]})"),
                "loads[1].acceleration", "expected [ax, ay, az]"},
        BadCase{"optimize type", R"({"optimize": []})", "optimize",
                "expected an object, got array"},
        BadCase{"count range reversed", R"({"optimize": {"count": "5..2"}})", "optimize.count",
                "MAX is below MIN"},
        BadCase{"count range text", R"({"optimize": {"count": "two..4"}})", "optimize.count",
                "expected N or MIN..MAX"},
        BadCase{"count range array", R"({"optimize": {"count": [3, 100]}})", "optimize.count[1]",
                "must be in [1, 64] (got 100)"},
        BadCase{"cup list empty", R"({"optimize": {"cup": []}})", "optimize.cup", "empty list"},
        BadCase{"cup list item",
                R"({"optimize": {"cup": [{"catalog": "flat-40"}, {"shape": "blob"}]}})",
                "optimize.cup[1].shape", "unknown shape"},
        BadCase{"envelope crossed",
                R"({"optimize": {"envelope": [[0, 0], [1, 1], [1, 0], [0, 1]]}})",
                "optimize.envelope", "intersect"},
        BadCase{"angle step", R"({"optimize": {"angle_step_deg": -5}})", "optimize.angle_step_deg",
                "must be in [0, 360] (got -5)"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.what;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(InstanceTest, OptimizeTakesCupTypesACountRangeAndAnEnvelope) {
  // The fields as written, in mm: types in order, the range's ends, the envelope scaled to m and
  // made counter-clockwise (given clockwise), the angle step.
  const Instance inst = ParseInstance(R"({"units": {"length": "mm"}, "optimize": {
      "cup": [{"catalog": "flat-40"}, {"shape": "circle", "diameter": 30}],
      "count": "2..5", "angle_step_deg": 15,
      "envelope": [[0, 0], [0, 100], [200, 100], [200, 0]]}})",
                                      "o.json");
  ASSERT_TRUE(inst.optimize);
  ASSERT_EQ(inst.optimize->types.size(), 2u);
  EXPECT_EQ(inst.optimize->types[0].name, "flat-40");
  EXPECT_NEAR(inst.optimize->types[1].lip.Radius(), 0.015, 1e-15);
  EXPECT_EQ(inst.optimize->count, 2);
  EXPECT_EQ(inst.optimize->count_max, 5);
  EXPECT_DOUBLE_EQ(inst.optimize->angle_step, 15.0 * kPi / 180.0);
  ASSERT_EQ(inst.optimize->envelope.size(), 4u);
  EXPECT_NEAR(SignedArea(inst.optimize->envelope), 0.2 * 0.1, 1e-15);
  const Instance arr = ParseInstance(R"({"optimize": {"count": [3, 4]}})", "a.json");
  EXPECT_EQ(arr.optimize->count, 3);
  EXPECT_EQ(arr.optimize->count_max, 4);
  const Instance one = ParseInstance(R"({"optimize": {"count": 6}})", "b.json");
  EXPECT_EQ(one.optimize->count_max, 6);
}

TEST(InstanceTest, CupCountText) {
  int lo = 0, hi = 0;
  std::string why;
  EXPECT_TRUE(ParseCupCount("7", &lo, &hi, &why));
  EXPECT_EQ(lo, 7);
  EXPECT_EQ(hi, 7);
  EXPECT_TRUE(ParseCupCount("2..16", &lo, &hi, &why));
  EXPECT_EQ(lo, 2);
  EXPECT_EQ(hi, 16);
  for (const char* bad : {"", "0", "65", "3..", "..3", "4..3", "2...4", "-1", "1e3", " 3"}) {
    EXPECT_FALSE(ParseCupCount(bad, &lo, &hi, &why)) << bad;
    EXPECT_FALSE(why.empty());
  }
}

// Issue 3, item 2: load cases from motion. The wrenches are checked against the model's own
// functions only where the parser's job is to pass the fields on; motion_test.cpp checks the
// model against hand computations.

// `loads` spliced into an instance with a part that has an inertia (kg m^2).
std::string MotionInstance(const std::string& loads, const std::string& units = "m") {
  return R"({"units": {"length": ")" + units + R"("},
            "part": {"mass": 2, "com": [0, 0, -0.1],
                     "inertia": [[2, 0.3, -0.2], [0.3, 3, 0.1], [-0.2, 0.1, 4]]},
            "environment": {"g": 10}, "loads": )" +
         loads + "}";
}

TEST(InstanceTest, ThreeOrientationFormsGiveOneLoad) {
  // Rz(90) Rx(90) is the cyclic permutation x -> y -> z, 120 deg about (1, 1, 1).
  const Instance inst = ParseInstance(MotionInstance(R"([
      {"name": "rpy", "pose": {"rpy_deg": [90, 0, 90]}},
      {"name": "matrix", "pose": {"matrix": [[0, 0, 1], [1, 0, 0], [0, 1, 0]]}},
      {"name": "axis", "pose": {"axis": [1, 1, 1], "angle_deg": 120}}])"),
                                      "t.json");
  ASSERT_EQ(inst.loads.size(), 3u);
  // R^T (0, 0, -g) = -g (third row of R) = (0, -10, 0) per kg.
  for (const LoadCase& c : inst.loads) {
    SCOPED_TRACE(c.name);
    EXPECT_NEAR(c.wrench.force.x(), 0.0, 1e-12);
    EXPECT_NEAR(c.wrench.force.y(), -20.0, 1e-12);
    EXPECT_NEAR(c.wrench.force.z(), 0.0, 1e-12);
  }
}

TEST(InstanceTest, MotionFieldsReachTheModel) {
  // The spin of motion_test.cpp (G on the cup axis, omega = (0, 0, 2), alpha = (0, 0, 3)):
  // T = (1.0, 0.5, -12) N m; given in the pose, at the load's level, or in gripper axes.
  const Instance inst = ParseInstance(MotionInstance(R"([
      {"name": "in", "pose": {"angle_deg": 0, "omega": [0, 0, 2], "alpha": [0, 0, 3]}},
      {"name": "out", "pose": {"angle_deg": 0}, "omega": [0, 0, 2], "alpha": [0, 0, 3]},
      {"name": "turned", "pose": {"axis": "x", "angle_deg": 90, "omega": [0, 0, 2],
                                  "alpha": [0, 0, 3], "angular_frame": "gripper"}},
      {"name": "up", "pose": {"axis": "x", "angle_deg": 90, "acceleration": [0, 0, 5],
                              "acceleration_frame": "gripper"}},
      {"name": "pivot", "pose": {"angle_deg": 0, "omega": [0, 0, 2],
                                 "rotation_center": [-100, 0, -100]}}])",
                                                     "mm"),
                                      "t.json");
  ASSERT_EQ(inst.loads.size(), 5u);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(inst.loads[i].name);
    const Wrench& w = inst.loads[i].wrench;
    const Eigen::Vector3d euler = w.torque - inst.part.com.cross(w.force);
    EXPECT_NEAR(euler.x(), 1.0, 1e-12);
    EXPECT_NEAR(euler.y(), 0.5, 1e-12);
    EXPECT_NEAR(euler.z(), -12.0, 1e-12);
  }
  // Gripper axes: (0, 0, 5) is along the gripper's Z whatever the pose: F_z = -2 * 5.
  EXPECT_NEAR(inst.loads[3].wrench.force.z(), -10.0, 1e-12);
  EXPECT_NEAR(inst.loads[3].wrench.force.y(), -20.0, 1e-12);
  // A pivot 0.1 m from G along X (mm scaled): a_G = -omega^2 (0.1, 0, 0) = (-0.4, 0, 0).
  EXPECT_NEAR(inst.loads[4].wrench.force.x(), 0.8, 1e-12);
}

TEST(InstanceTest, SweepOfAnyParameter) {
  const Instance inst = ParseInstance(MotionInstance(R"([
      {"name": "lift", "sweep": {"parameter": "acceleration.z", "from": 0, "to": 10,
                                 "step": 5}},
      {"name": "roll", "sweep": {"parameter": "roll", "rpy_deg": [0, 0, 30], "from_deg": 0,
                                 "to_deg": 90, "step_deg": 90}},
      {"name": "spin", "sweep": {"parameter": "omega.z", "from": 0, "to": 2, "step": 2}},
      {"name": "tilt", "sweep": {"axis": "y", "from": 0, "to": 90, "step": 90}}])"),
                                      "t.json");
  ASSERT_EQ(inst.loads.size(), 9u);
  EXPECT_EQ(inst.loads[2].name, "lift@10");
  EXPECT_EQ(inst.loads[2].group, "lift");
  EXPECT_EQ(inst.loads[2].parameter, 10.0);
  EXPECT_EQ(inst.loads[2].parameter_name, "acceleration.z");
  EXPECT_EQ(inst.loads[2].parameter_unit, "m/s^2");
  EXPECT_NEAR(inst.loads[2].wrench.force.z(), -2.0 * 20.0, 1e-12);
  // Roll 90 with yaw 30 kept: R = Rz(30) Rx(90); R^T (0, 0, -g) = -g (third row) = (0, -g, 0).
  EXPECT_EQ(inst.loads[4].name, "roll@90");
  EXPECT_EQ(inst.loads[4].parameter_unit, "deg");
  EXPECT_NEAR(inst.loads[4].wrench.force.y(), -20.0, 1e-12);
  // omega.z = 2: the gyroscopic term omega x I omega = (-0.4, -0.8, 0) is subtracted.
  EXPECT_EQ(inst.loads[6].parameter_unit, "rad/s");
  EXPECT_NEAR(inst.loads[6].wrench.torque.x(), 0.4, 1e-12);
  EXPECT_NEAR(inst.loads[6].wrench.torque.y(), 0.8, 1e-12);
  // The angle sweep also takes plain from/to/step, and keeps its name and unit.
  EXPECT_EQ(inst.loads[8].name, "tilt@90");
  EXPECT_EQ(inst.loads[8].parameter_name, "angle");
  EXPECT_EQ(inst.loads[8].parameter_unit, "deg");
}

TEST(InstanceTest, TrajectoryWaypointsAndStraightMove) {
  const Instance inst = ParseInstance(MotionInstance(R"([
      {"name": "cycle", "trajectory": [
          {"name": "pick", "acceleration": [0, 0, 5]},
          {"axis": "x", "angle_deg": 90, "velocity": [0.5, 0, 0]}]},
      {"name": "cycle2", "trajectory": {"waypoints": [{"rpy_deg": [0, 0, 0]}]}},
      {"name": "move", "trajectory": {"straight": {"from": [0, 0, 0], "to": [0, 0, 1000],
                                                   "v_max": 0.5, "a_max": 1}}}])",
                                                     "mm"),
                                      "t.json");
  ASSERT_EQ(inst.loads.size(), 3u + 11u);
  EXPECT_EQ(inst.loads[0].name, "cycle@pick");
  EXPECT_NEAR(inst.loads[0].wrench.force.z(), -2.0 * 15.0, 1e-12);
  EXPECT_EQ(inst.loads[1].name, "cycle@1");
  EXPECT_EQ(inst.loads[1].parameter_name, "waypoint");
  EXPECT_NEAR(inst.loads[1].wrench.force.y(), -20.0, 1e-12);
  EXPECT_EQ(inst.loads[2].name, "cycle2@0");
  // 1000 mm = 1 m: the 2.5 s profile of motion_test.cpp, sampled 11 times by default.
  EXPECT_EQ(inst.loads[3].name, "move@t=0");
  EXPECT_EQ(inst.loads[13].name, "move@t=2.5");
  EXPECT_EQ(inst.loads[13].parameter_unit, "s");
  EXPECT_NEAR(inst.loads[3].wrench.force.z(), -2.0 * 11.0, 1e-12);  // accelerating up
  EXPECT_NEAR(inst.loads[8].wrench.force.z(), -2.0 * 10.0, 1e-12);  // cruising
  EXPECT_NEAR(inst.loads[13].wrench.force.z(), -2.0 * 9.0, 1e-12);  // braking
}

TEST(InstanceTest, HandlingCycleInstance) {
  // instances/handling_cycle.json: the paper's square cup and part, picked, tilted and moved.
  const Instance inst = LoadInstance(kSourceDir / "instances" / "handling_cycle.json");
  EXPECT_TRUE(inst.warnings.empty());
  ASSERT_FALSE(inst.loads.empty());
  std::set<std::string> groups;
  for (const LoadCase& c : inst.loads) groups.insert(c.group);
  EXPECT_GE(groups.size(), 2u);
}

TEST(InstanceTest, MotionLoadErrorsNameTheField) {
  const std::string kNoInertia = R"("part": {"mass": 10, "com": [0, 0, -0.1]})";
  const std::string nope = R"([[1, 0, 0], [0, 1, 0], [0, 0, 1.01]])";
  ExpectInputError(Loads(R"({"pose": {"matrix": )" + nope + "}}"), "loads[1].pose.matrix",
                   "is not a rotation matrix: it is not orthonormal");
  ExpectInputError(Loads(R"({"pose": {"matrix": [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}})"),
                   "loads[1].pose.matrix", "determinant -1");
  ExpectInputError(Loads(R"({"pose": {"matrix": [[1, 0, 0], [0, 1, 0]]}})"), "loads[1].pose.matrix",
                   "got an array of 2 elements");
  ExpectInputError(Loads(R"({"pose": {"rpy_deg": [0, 90]}})"), "loads[1].pose.rpy_deg",
                   "expected [roll, pitch, yaw] in deg, got an array of 2 elements");
  ExpectInputError(Loads(R"({"pose": {"rpy_deg": [0, 0, 0], "angle_deg": 3}})"), "loads[1].pose",
                   "has 'angle_deg' and 'rpy_deg'");
  ExpectInputError(Loads(R"({"pose": {}})"), "loads[1].pose.angle_deg",
                   "is required (or give the orientation as 'rpy_deg' or 'matrix')");
  ExpectInputError(Loads(R"({"pose": {"angle_deg": 0, "acceleration_frame": "tool"}})"),
                   "loads[1].pose.acceleration_frame", "unknown frame 'tool'");
  ExpectInputError(Loads(R"({"pose": {"angle_deg": 0, "omega": [0, 0, 1]}})", kNoInertia),
                   "loads[1].pose.omega", "needs part.inertia");
  ExpectInputError(Loads(R"({"pose": {"angle_deg": 0}, "alpha": [0, 0, 1]})", kNoInertia),
                   "loads[1].alpha", "needs part.inertia");
  ExpectInputError(Loads(R"({"pose": {"angle_deg": 0, "omega": [0, 0, 1]}, "omega": [0, 0, 1]})"),
                   "loads[1].omega", "is given twice");
  ExpectInputError(
      Loads(R"({"sweep": {"parameter": "alpha.x", "from": 0, "to": 1, "step": 1}})", kNoInertia),
      "loads[1].sweep.parameter", "needs part.inertia");
  ExpectInputError(Loads(R"({"sweep": {"parameter": "jerk.z", "from": 0, "to": 1, "step": 1}})"),
                   "loads[1].sweep.parameter", "unknown sweep parameter 'jerk.z' (valid: angle,");
  ExpectInputError(
      Loads(R"({"sweep": {"parameter": "acceleration.z", "from_deg": 0, "to": 1, "step": 1}})"),
      "loads[1].sweep.from_deg", "is for an angle: give 'from' in m/s^2");
  ExpectInputError(Loads(R"({"sweep": {"parameter": "acceleration.y", "to": 1, "step": 1}})"),
                   "loads[1].sweep.from", "is required");
  ExpectInputError(Loads(R"({"sweep": {"from": 0, "from_deg": 0, "to": 1, "step": 1}})"),
                   "loads[1].sweep", "has 'from' and 'from_deg'");
  ExpectInputError(
      Loads(R"({"sweep": {"angle_deg": 5, "from_deg": 0, "to_deg": 1, "step_deg": 1}})"),
      "loads[1].sweep.angle_deg", "is what this sweep varies");
  ExpectInputError(Loads(R"({"sweep": {"parameter": "roll", "matrix": [[1, 0, 0], [0, 1, 0],
                                       [0, 0, 1]], "from": 0, "to": 1, "step": 1}})"),
                   "loads[1].sweep.matrix", "does not go with a sweep of 'roll'");
  ExpectInputError(
      Loads(R"({"sweep": {"parameter": "acceleration.x", "from": 0, "to": 1, "step": 1e-6}})"),
      "loads[1].sweep.step", "steps from 0 to 1 m/s^2 (at most 100000)");
  ExpectInputError(Loads(R"({"trajectory": []})"), "loads[1].trajectory", "has no waypoints");
  ExpectInputError(Loads(R"({"trajectory": {"waypoints": []}})"), "loads[1].trajectory.waypoints",
                   "has no waypoints");
  ExpectInputError(Loads(R"({"trajectory": {}})"), "loads[1].trajectory", "needs 'waypoints'");
  ExpectInputError(Loads(R"({"trajectory": 3})"), "loads[1].trajectory",
                   "expected a list of waypoints");
  ExpectInputError(Loads(R"({"trajectory": [{}], "acceleration": [0, 0, 1]})"),
                   "loads[1].acceleration", "give it in each waypoint");
  ExpectInputError(Loads(R"({"trajectory": [{"name": "a"}, {"name": "a"}]})"),
                   "loads[1].trajectory[1].name", "waypoint 'a' is already named by");
  ExpectInputError(Loads(R"({"trajectory": [{"axis": "y"}]})"), "loads[1].trajectory[0].angle_deg",
                   "is required with 'axis'");
  ExpectInputError(Loads(R"({"trajectory": [{}]})", R"("note": 0)"), "loads[1].trajectory",
                   "a trajectory load needs part.mass and part.com");
  const std::string straight = R"({"trajectory": {"straight": {"from": [0, 0, 0], "to": [1, 0, 0],
                                   "v_max": 1, "a_max": 1, )";
  ExpectInputError(Loads(straight + R"("samples": 0}}})"), "loads[1].trajectory.straight.samples",
                   "must be a whole number in [2, 100000] (got 0)");
  ExpectInputError(Loads(straight + R"("samples": 1e9}}})"), "loads[1].trajectory.straight.samples",
                   "(got 1e+09)");
  ExpectInputError(Loads(straight + R"("samples": 2.5}}})"), "loads[1].trajectory.straight.samples",
                   "whole number");
  ExpectInputError(Loads(R"({"trajectory": {"straight": {"from": [0, 0, 0], "to": [1, 0, 0],
                              "v_max": 0, "a_max": 1}}})"),
                   "loads[1].trajectory.straight.v_max", "must be a positive number (got 0)");
  ExpectInputError(Loads(R"({"trajectory": {"straight": {"from": [0, 0, 0], "to": [1, 0, 0],
                              "v_max": 1}}})"),
                   "loads[1].trajectory.straight.a_max", "is required");
  ExpectInputError(Loads(R"({"trajectory": {"straight": {"from": [1, 0, 0], "to": [1, 0, 0],
                              "v_max": 1, "a_max": 1}}})"),
                   "loads[1].trajectory.straight.to", "same point as 'from'");
  ExpectInputError(Loads(R"({"trajectory": {"straight": {"from": [0, 0, 0], "to": [1, 0, 0],
                              "v_max": 1e-12, "a_max": 1}}})"),
                   "loads[1].trajectory.straight", "check v_max and a_max");
}

// part.face: kept in metres and normalised; repeated vertices are a warning, not an error; the
// faults name the ring's field. Areas against the shoelace of the given rectangles.
TEST(InstanceTest, FaceIsValidatedAndKept) {
  const Instance inst = ParseInstance(
      R"({"units": {"length": "mm"}, "part": {"face": {
            "outer": [[-300, 200], [300, 200], [300, -200], [-300, -200], [-300, 200]],
            "holes": [[[0, 0], [50, 0], [50, 50], [0, 50]]],
            "keep_out": [[[250, -250], [350, -250], [350, -150], [250, -150]]]}},
          "vacuum": {"level": 0.6}})",
      "face.json");
  ASSERT_TRUE(inst.face.has_value());
  const Face& f = *inst.face;
  EXPECT_EQ(f.outer.size(), 4u);      // the closing repeat dropped
  EXPECT_GT(SignedArea(f.outer), 0);  // given clockwise, now counter-clockwise
  EXPECT_LT(SignedArea(f.holes[0]), 0);
  EXPECT_NEAR(Area(f), 0.6 * 0.4 - 0.05 * 0.05, 1e-15);
  ASSERT_EQ(f.keep_outs.size(), 1u);
  ASSERT_EQ(inst.warnings.size(), 1u);
  EXPECT_EQ(inst.warnings[0],
            "face.json: field 'part.face.outer': 1 repeated consecutive vertex removed (vertex 4)");
  EXPECT_FALSE(ParseInstance(Minimal(), "t.json").face.has_value());
}

// Minimal() with `face` as part.face and `extra` at the top level.
std::string WithFace(const std::string& face, const std::string& extra = {}) {
  return R"({"cups": [{"shape": "square", "side": 0.2}], "vacuum": {"level": 0.64},
            "part": {"mass": 10, "com": [0, 0, -0.1], "face": )" +
         face + R"(}, "loads": [{"name": "w", "wrench": [0, 0, -10, 0, 0, 0]}])" +
         (extra.empty() ? std::string() : ", " + extra) + "}";
}

TEST(InstanceTest, FaceFaultsNameTheRing) {
  // Coordinates in messages are in file units (here mm).
  ExpectInputError(WithFace(R"({"outer": [[0, 0], [100, 0], [100, 100], [0, 100]],
                                "holes": [[[80, 40], [120, 40], [120, 60], [80, 60]]]})",
                            R"("units": {"length": "mm"})"),
                   "part.face.holes[0]", "hole crosses the outline at (100, ");
  ExpectInputError(WithFace(R"({"outer": [[0, 0], [1, 0], [0, 1], [1, 1]]})"), "part.face.outer",
                   "is self-intersecting: edges 1 and 3 cross at (0.5, 0.5)");
  ExpectInputError(WithFace(R"({"outer": [[0, 0], [1e12, 0], [0, 1]]})"), "part.face.outer[1][0]",
                   "is too large");
  ExpectInputError(WithFace(R"({"outer": [[0, 0], [1, 0], [1, 1]],
                                "keep_out": [[[0, 0], [1, 0], [0, 1], [1, 1]]]})"),
                   "part.face.keep_out[0]", "is self-intersecting");
}

TEST(InstanceTest, DxfFaceWithKeepOutsInFileUnits) {
  // tests/dxf/circle_hole.dxf: 100 x 100 mm minus a circle R20 at its centre.
  const Instance inst = ParseInstance(
      R"({"units": {"length": "mm"}, "part": {"face": {"dxf": "circle_hole.dxf", "scale": 0.001,
            "keep_out": [[[90, 90], [110, 90], [110, 110], [90, 110]]]}}})",
      "dxf.json", kSourceDir / "tests" / "dxf");
  ASSERT_TRUE(inst.face.has_value());
  EXPECT_EQ(inst.face->holes.size(), 1u);
  ASSERT_EQ(inst.face->keep_outs.size(), 1u);
  EXPECT_EQ(inst.face->keep_outs[0][0].x(), 0.09);
  EXPECT_LE(Area(*inst.face), (1e4 - 400 * kPi) * 1e-6);
  EXPECT_GE(Area(*inst.face), (1e4 - 400 * kPi) * 1e-6 - 2 * kPi * 0.02 * 1e-5);
  try {
    ParseInstance(R"({"part": {"face": {"dxf": "open_loop.dxf"}}})", "bad.json",
                  kSourceDir / "tests" / "dxf");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "part.face.dxf");
    EXPECT_NE(e.problem().find("open_loop.dxf: loop of 3 entities"), std::string::npos)
        << e.problem();
  }
}

TEST(InstanceTest, AMillionVertexFaceLoadsInSeconds) {
  // Issue 6's "face of a million vertices must finish in seconds": parse and validation. Not a
  // timed test: the bound only catches quadratic work. Area against the regular n-gon's
  // closed form n r^2 sin(2 pi / n) / 2 (r = 1 m).
  const int n = 1000000;
  std::string outer = "[";
  char buf[64];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", i ? ", " : "", std::cos(2 * kPi * i / n),
                  std::sin(2 * kPi * i / n));
    outer += buf;
  }
  outer += "]";
  // Processor time, not the wall clock: a machine busy with other builds (or the sanitizer
  // build's own parallel tests) stretches the latter, not the work done.
  const std::clock_t t0 = std::clock();
  const Instance inst =
      ParseInstance(R"({"part": {"face": {"outer": )" + outer + "}}}", "big.json");
  const double seconds = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  EXPECT_LT(seconds, 30.0 * holdfast_test::kSanitizerSlowdown);
  ASSERT_TRUE(inst.face.has_value());
  EXPECT_NEAR(Area(*inst.face), 0.5 * n * std::sin(2 * kPi / n), 1e-9);
}

// part.areal_density / density with thickness instead of mass and com (docs/outputs.md `batch`),
// checked against the closed form of a 500 x 400 mm plate with a 100 x 100 mm hole whose
// centre is at (150, 100) mm: area 0.2 - 0.01 = 0.19 m^2; centroid (0 * 0.2 - 0.15 * 0.01) /
// 0.19 = -0.0078947 m in x and likewise -0.0052632 m in y.
TEST(InstanceTest, MaterialGivesMassAndCom) {
  const std::string face =
      R"("face": {"outer": [[-250, -200], [250, -200], [250, 200], [-250, 200]],
                  "holes": [[[100, 50], [100, 150], [200, 150], [200, 50]]]})";
  const std::string head = R"({"units": {"length": "mm"}, "part": {)" + face + ", ";
  const Instance areal =
      ParseInstance(head + R"("areal_density": 15.7, "thickness": 2}})", "test.json");
  ASSERT_TRUE(areal.has_part);
  EXPECT_NEAR(areal.part.mass, 15.7 * 0.19, 1e-12);
  EXPECT_NEAR(areal.part.com.x(), -0.15 * 0.01 / 0.19, 1e-12);
  EXPECT_NEAR(areal.part.com.y(), -0.10 * 0.01 / 0.19, 1e-12);
  EXPECT_NEAR(areal.part.com.z(), -0.001, 1e-15);  // thickness 2 mm, half below the face
  ASSERT_TRUE(areal.material);
  EXPECT_DOUBLE_EQ(areal.material->areal_density, 15.7);

  // density (kg/m^3) * thickness (m) is the same areal density: 7850 * 0.002 = 15.7 kg/m^2.
  const Instance dense = ParseInstance(head + R"("density": 7850, "thickness": 2}})", "test.json");
  EXPECT_NEAR(dense.part.mass, areal.part.mass, 1e-12);

  // Without a face (a batch defaults file) the material is kept and the mass waits for a face.
  const Instance no_face =
      ParseInstance(R"({"part": {"density": 7850, "thickness": 0.002}})", "test.json");
  EXPECT_FALSE(no_face.has_part);
  ASSERT_TRUE(no_face.material);
  EXPECT_NEAR(no_face.material->areal_density, 15.7, 1e-12);
}

TEST(InstanceTest, MaterialErrorsNameTheField) {
  const std::string face = R"("face": {"outer": [[0, 0], [1, 0], [1, 1], [0, 1]]})";
  ExpectInputError(R"({"part": {)" + face + R"(, "areal_density": 15.7}})", "part.thickness",
                   "is required");
  ExpectInputError(
      R"({"part": {)" + face + R"(, "mass": 2, "areal_density": 15.7, "thickness": 0.002}})",
      "part.areal_density", "contradicts part.mass");
  ExpectInputError(
      R"({"part": {)" + face + R"(, "com": [0, 0, 0], "density": 7850, "thickness": 0.002}})",
      "part.density", "contradicts part.com");
  ExpectInputError(
      R"({"part": {)" + face + R"(, "areal_density": 1, "density": 7850, "thickness": 0.002}})",
      "part.density", "not both");
  ExpectInputError(R"({"part": {)" + face + R"(, "areal_density": -1, "thickness": 0.002}})",
                   "part.areal_density", "positive");
  ExpectInputError(R"({"part": {)" + face + R"(, "density": 7850, "thickness": 0}})",
                   "part.thickness", "positive");
}

}  // namespace
}  // namespace holdfast
