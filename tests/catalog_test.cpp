// The cup catalogue: the embedded copy equals the file, every entry against its own JSON
// numbers (read independently with nlohmann), catalogue cups and per-cup vacuum levels in an
// instance, and one InputError with the right field for each class of bad catalogue input.
#include "holdfast/io/catalog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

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
                          "outer_size": [0.32, 0.32], "stiffness": 2}]})");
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
      {R"({"cups": [{"id": "a", "shape": "circle", "diameter": 0.05},
                    {"id": "a", "shape": "circle", "diameter": 0.06}]})",
       "cups[1].id", "listed twice"},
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
