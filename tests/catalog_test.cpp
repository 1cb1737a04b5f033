// The cup catalogue: the embedded copy equals the file, every entry against its own JSON
// numbers (read independently with nlohmann), catalogue cups and per-cup vacuum levels in an
// instance, and one InputError with the right field for each class of bad catalogue input.
#include "holdfast/io/catalog.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "holdfast/io/cup_hardware.h"
#include "holdfast/io/instance.h"
#include "holdfast/model/gripper.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;
const std::filesystem::path kCatalogFile =
    std::filesystem::path(HOLDFAST_SOURCE_DIR) / "instances/catalog/cups.json";

nlohmann::json ReadJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(CatalogTest, BuiltinEqualsTheFileAndEveryEntryItsNumbers) {
  // Reference: the catalogue file itself, read with nlohmann (mm), against the parsed cups (m).
  const Catalog& builtin = BuiltinCatalog();
  const Catalog file = LoadCatalog(kCatalogFile);
  const nlohmann::json doc = ReadJson(kCatalogFile);
  ASSERT_EQ(doc["units"]["length"], "mm");
  ASSERT_EQ(builtin.entries.size(), doc["cups"].size());
  ASSERT_EQ(file.entries.size(), doc["cups"].size());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < builtin.entries.size(); ++i) {
    const CatalogEntry& e = builtin.entries[i];
    const nlohmann::json& j = doc["cups"][i];
    SCOPED_TRACE(e.id);
    EXPECT_TRUE(ids.insert(e.id).second) << "duplicate id";
    EXPECT_EQ(e.id, j["id"]);
    EXPECT_EQ(file.entries[i].id, e.id);
    EXPECT_EQ(file.entries[i].cup.lip.Area(), e.cup.lip.Area());
    EXPECT_EQ(e.cup.catalog_id, e.id);
    EXPECT_DOUBLE_EQ(e.cup.stiffness, j["stiffness"].get<double>());
    EXPECT_NEAR(e.cup.lip.center().norm(), 0.0, 1e-15);
    if (j["shape"] == "circle") {
      const double r = 0.5e-3 * j["diameter"].get<double>();
      EXPECT_NEAR(e.cup.lip.Area(), kPi * r * r, 1e-12 * r * r);
      EXPECT_NEAR(e.cup.rim,
                  0.5e-3 * (j["outer_diameter"].get<double>() - j["diameter"].get<double>()),
                  1e-15);
    } else {
      // Oval: a rectangle with half-disc ends, w x h with h < w: area = (w - h) h + pi h^2 / 4.
      const double w = 1e-3 * j["size"][0].get<double>(), h = 1e-3 * j["size"][1].get<double>();
      EXPECT_NEAR(e.cup.lip.Area(), (w - h) * h + kPi * h * h / 4.0, 1e-12 * w * h);
      const double rim_w = 0.5e-3 * (j["outer_size"][0].get<double>() - j["size"][0].get<double>());
      const double rim_h = 0.5e-3 * (j["outer_size"][1].get<double>() - j["size"][1].get<double>());
      EXPECT_NEAR(e.cup.rim, std::min(rim_w, rim_h), 1e-15);
    }
    EXPECT_GE(e.cup.rim, 0.0);
    // The hardware fields, the height in the file's mm.
    EXPECT_EQ(e.hardware.vendor, j["vendor"]);
    EXPECT_EQ(e.hardware.part_number, j["part_number"]);
    EXPECT_NEAR(e.hardware.height, 1e-3 * j["height"].get<double>(), 1e-15);
  }
}

TEST(CatalogTest, BundledHardwareSaysItIsGenericAndFollowsTheStatedHeightRule) {
  // The note's rule, restated here from the outer sizes in the file: flat round 0.5 D + 10 mm,
  // oval 0.5 x the outer width (shorter side) + 10 mm, bellows 1.0 D + 10 mm, to 0.5 mm.
  const nlohmann::json doc = ReadJson(kCatalogFile);
  for (const auto& j : doc["cups"]) {
    const std::string id = j["id"];
    SCOPED_TRACE(id);
    EXPECT_EQ(j["vendor"], "generic");
    std::string upper = id;
    for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    EXPECT_EQ(j["part_number"], "GEN-" + upper);
    double rule = 0.0;
    if (id.rfind("flat-", 0) == 0) {
      rule = 0.5 * j["outer_diameter"].get<double>() + 10.0;
    } else if (id.rfind("oval-", 0) == 0) {
      rule = 0.5 * j["outer_size"][1].get<double>() + 10.0;
    } else {
      ASSERT_EQ(id.rfind("bellows-", 0), 0u);
      rule = 1.0 * j["outer_diameter"].get<double>() + 10.0;
    }
    EXPECT_DOUBLE_EQ(j["height"].get<double>(), std::round(2.0 * rule) / 2.0);
  }
}

TEST(CatalogTest, HoldsTheUsualFamilies) {
  // Issue 3: flat round cups from 10 to 200 mm, oval cups, bellows with a softer lip.
  const Catalog& c = BuiltinCatalog();
  for (const char* id : {"flat-10", "flat-50", "flat-200", "oval-60x20", "bellows-50"})
    EXPECT_NE(c.Find(id), nullptr) << id;
  EXPECT_EQ(c.Find("flat-49"), nullptr);
  EXPECT_LT(c.Find("bellows-50")->cup.stiffness, c.Find("flat-50")->cup.stiffness);
  EXPECT_EQ(c.Find("oval-60x20")->cup.lip.shape(), LipShape::kRoundedRectangle);
}

TEST(CatalogTest, InstanceCupFromTheCatalogIsPlacedAndTurned) {
  const Instance inst = ParseInstance(R"({"units": {"length": "mm"},
      "cups": [{"catalog": "flat-50", "center": [100, -20]},
               {"catalog": "oval-60x20", "center": [0, 50], "angle_deg": 90, "name": "slot"}],
      "vacuum": {"level": 0.6},
      "loads": [{"wrench": [0, 0, -10, 0, 0, 0]}]})",
                                      "cat.json");
  ASSERT_EQ(inst.cups.size(), 2u);
  const Cup& round = inst.cups[0];
  EXPECT_EQ(round.name, "flat-50");
  EXPECT_EQ(round.catalog_id, "flat-50");
  EXPECT_NEAR((round.lip.AreaCentroid() - Eigen::Vector2d(0.1, -0.02)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(round.lip.Area(), kPi * 0.022 * 0.022, 1e-15);
  EXPECT_NEAR(round.rim, 0.003, 1e-15);
  const Cup& slot = inst.cups[1];
  EXPECT_EQ(slot.name, "slot");
  // Turned by 90 degrees: the 55.5 mm length lies along y.
  const Eigen::Vector2d box = slot.lip.BoundingBox().sizes();
  EXPECT_NEAR(box.x(), 0.0155, 1e-12);
  EXPECT_NEAR(box.y(), 0.0555, 1e-12);
}

TEST(CatalogTest, EveryCupHasItsHardwareAndTheTcpIsRead) {
  // A catalogue cup takes its entry's hardware (cups.json read with nlohmann); a geometry cup its
  // own optional fields (mm -> m); an optimised copy of a type, moved and turned, the type's.
  const Instance inst = ParseInstance(R"({"units": {"length": "mm"}, "tcp": [10, -20, 150],
      "cups": [{"catalog": "bellows-30", "center": [100, -20]},
               {"shape": "rectangle", "size": [60, 30], "center": [0, 50], "angle_deg": 30,
                "part_number": "ACME-R60", "vendor": "acme", "height": 42},
               {"shape": "circle", "diameter": 30, "center": [-80, 0]}],
      "vacuum": {"level": 0.6},
      "loads": [{"wrench": [0, 0, -10, 0, 0, 0]}],
      "optimize": {"cup": [{"catalog": "flat-50"},
                           {"shape": "square", "side": 40, "part_number": "SQ-40"}]}})",
                                      "hw.json");
  EXPECT_NEAR((inst.tcp - Eigen::Vector3d(0.010, -0.020, 0.150)).norm(), 0.0, 1e-15);
  const nlohmann::json doc = ReadJson(kCatalogFile);
  auto entry = [&](const std::string& id) {
    for (const auto& j : doc["cups"])
      if (j["id"] == id) return j;
    return nlohmann::json();
  };
  ASSERT_EQ(inst.cup_hardware.size(), 3u);
  EXPECT_EQ(inst.cup_hardware[0].part_number, entry("bellows-30")["part_number"]);
  EXPECT_NEAR(CupHeight(inst, inst.cups[0]), 1e-3 * entry("bellows-30")["height"].get<double>(),
              1e-15);
  const CupHardware rect = CupHardwareOf(inst, inst.cups[1]);
  EXPECT_EQ(rect.part_number, "ACME-R60");
  EXPECT_EQ(rect.vendor, "acme");
  EXPECT_NEAR(rect.height, 0.042, 1e-15);
  // No height given: the flat-cup rule, 0.5 x 30 mm + 10 mm = 25 mm (no rim).
  EXPECT_EQ(CupHardwareOf(inst, inst.cups[2]).part_number, "");
  EXPECT_NEAR(CupHeight(inst, inst.cups[2]), 0.025, 1e-15);
  EXPECT_EQ(CupTypeName(inst.cups[1]), "rectangle 60 x 30 mm");  // turned 30 deg, same words
  EXPECT_EQ(CupTypeName(inst.cups[2]), "circle 30 mm");
  // Copies of the optimize.cup types, moved and turned as the optimiser places them.
  ASSERT_TRUE(inst.optimize);
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(0.7).toRotationMatrix();
  for (std::size_t t = 0; t < inst.optimize->types.size(); ++t) {
    Cup copy = inst.optimize->types[t];
    copy.lip = copy.lip.Transformed(q, Eigen::Vector2d(0.3, -0.1));
    copy.name = "copy-1";
    EXPECT_EQ(CupHardwareOf(inst, copy).part_number,
              t == 0 ? entry("flat-50")["part_number"] : nlohmann::json("SQ-40"));
  }
  // A geometry cup that is no copy of any has no record.
  const Cup other(Lip::Circle(0.011, Eigen::Vector2d::Zero()));
  EXPECT_EQ(CupHardwareOf(inst, other).part_number, "");
}

TEST(CatalogTest, PerCupVacuumLevelIsARatioToTheOperatingLevel) {
  // docs/model.md: F_V,i = vl_i p_atm A_i; a cup with its own level 0.3 at an operating level 0.6
  // has vacuum_ratio 0.5 and half the force of its twin on the shared generator.
  const Instance inst = ParseInstance(R"({"environment": {"p_atm": 100000},
      "cups": [{"shape": "circle", "diameter": 0.05, "center": [-0.1, 0]},
               {"shape": "circle", "diameter": 0.05, "center": [0.1, 0], "vacuum_level": 0.3}],
      "vacuum": {"level": 0.6},
      "loads": [{"wrench": [0, 0, -10, 0, 0, 0]}]})",
                                      "v.json");
  EXPECT_DOUBLE_EQ(inst.cups[0].vacuum_ratio, 1.0);
  EXPECT_DOUBLE_EQ(inst.cups[1].vacuum_ratio, 0.5);
  const Gripper g(inst.cups, inst.p_atm);
  const double area = kPi * 0.025 * 0.025;
  EXPECT_NEAR(g.VacuumForce(0, 0.6), 0.6 * 1e5 * area, 1e-12);
  EXPECT_NEAR(g.VacuumForce(1, 0.6), 0.3 * 1e5 * area, 1e-12);
}

void ExpectError(const std::string& text, const std::string& field, const std::string& substring,
                 const std::filesystem::path& base = {}) {
  SCOPED_TRACE(text);
  try {
    ParseInstance(text, "test.json", base);
    ADD_FAILURE() << "no InputError; expected field '" << field << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.problem().find(substring), std::string::npos) << e.what();
  }
}

std::string WithCup(const std::string& cup, const std::string& extra = {}) {
  return R"({"cups": [)" + cup + R"(], "vacuum": {"level": 0.6},
            "loads": [{"wrench": [0, 0, -10, 0, 0, 0]}])" +
         extra + "}";
}

TEST(CatalogTest, BadTcpAndCupHeightNameTheField) {
  ExpectError(R"({"tcp": [0, 0], "cups": []})", "tcp", "[x, y, z]");
  ExpectError(WithCup(R"({"shape": "circle", "diameter": 0.05, "height": 0})"), "cups[0].height",
              "positive");
  ExpectError(WithCup(R"({"shape": "circle", "diameter": 0.05, "part_number": 5})"),
              "cups[0].part_number", "expected a string");
}

TEST(CatalogTest, BadCatalogueCupsNameTheField) {
  ExpectError(WithCup(R"({"catalog": "flat-49"})"), "cups[0].catalog",
              "unknown catalogue cup 'flat-49'");
  ExpectError(WithCup(R"({"catalog": 50})"), "cups[0].catalog", "expected a string");
  ExpectError(WithCup(R"({"catalog": "flat-50", "shape": "circle"})"), "cups[0]", "not both");
  ExpectError(WithCup(R"({"catalog": "flat-50", "vacuum_level": 1.5})"), "cups[0].vacuum_level",
              "must be in [0, 1]");
  ExpectError(R"({"cups": [{"shape": "circle", "diameter": 0.05, "vacuum_level": 0.3}],
                  "vacuum": {"level": 0}, "loads": [{"wrench": [0, 0, -10, 0, 0, 0]}]})",
              "cups[0].vacuum_level", "needs vacuum.level > 0");
  ExpectError(WithCup(R"({"catalog": "x"})", R"(, "catalog": "no_such_catalogue.json")"), "catalog",
              "cannot read catalogue file");
}

class CatalogFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("holdfast_catalog_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::filesystem::path dir_;
};

TEST_F(CatalogFile, InstanceMayNameItsOwnCatalogue) {
  Write("mine.json", R"({"name": "mine", "cups": [{"id": "big", "shape": "square", "side": 0.3,
                          "outer_size": [0.32, 0.32], "stiffness": 2,
                          "part_number": "BIG-1", "height": 0.08}]})");
  const Instance inst = ParseInstance(
      WithCup(R"({"catalog": "big", "center": [1, 0]})", R"(, "catalog": "mine.json")"),
      "test.json", dir_);
  EXPECT_NEAR(inst.cups[0].lip.Area(), 0.09, 1e-15);
  EXPECT_DOUBLE_EQ(inst.cups[0].stiffness, 2.0);
  EXPECT_NEAR(inst.cups[0].rim, 0.01, 1e-15);
  ExpectError(WithCup(R"({"catalog": "flat-50"})", R"(, "catalog": "mine.json")"),
              "cups[0].catalog", "unknown catalogue cup", dir_);
}

TEST_F(CatalogFile, BadCatalogueFilesNameTheFileAndField) {
  struct Case {
    const char* text;
    const char* field;
    const char* substring;
  };
  const Case cases[] = {
      {R"({"cups": []})", "cups", "no cups"},
      {R"({"name": "x"})", "cups", "is required"},
      {R"({"cups": [{"shape": "circle", "diameter": 0.05}]})", "cups[0].id", "is required"},
      {R"({"cups": [{"id": "", "shape": "circle", "diameter": 0.05}]})", "cups[0].id",
       "must not be empty"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "part_number": "A",
                     "height": 0.03},
                    {"id": "a", "shape": "circle", "diameter": 0.06}]})",
       "cups[1].id", "listed twice"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "height": 0.03}]})",
       "cups[0].part_number", "is required"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "part_number": "",
                     "height": 0.03}]})",
       "cups[0].part_number", "must not be empty"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "part_number": "A"}]})",
       "cups[0].height", "is required"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "part_number": "A",
                     "height": -1}]})",
       "cups[0].height", "positive"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "part_number": "A",
                     "height": 0.03, "vendor": 7}]})",
       "cups[0].vendor", "expected a string"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "outer_diameter": 0.04}]})",
       "cups[0].outer_diameter", "smaller than the lip"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05, "center": [0, 0]}]})",
       "cups[0].center", "does not belong in a catalogue entry"},
      {R"({"cups": [{"id": "a", "shape": "hexagon"}]})", "cups[0].shape", "unknown shape"},
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": -1}]})", "cups[0].diameter",
       "positive"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const auto path = Write("bad.json", c.text);
    try {
      LoadCatalog(path);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(e.problem().find(c.substring), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace holdfast
