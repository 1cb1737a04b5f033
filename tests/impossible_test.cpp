// Impossible designs are results (issue 6 item 2, docs/outputs.md exit 1): a vacuum too weak for
// the load, a load that pulls harder than any vacuum, friction that no vacuum makes enough, and
// cups that do not fit on the face. Each runs the real binary and expects exit 1, the report
// (table, JSON or report.md) still written, and one sentence with the deciding numbers. The
// numbers are checked against closed forms of the model (one square cup of side L centred under
// a pure force: vl_min = -Fz / (p_atm L^2); pure translation: f_min = F / (vl p_atm L^2)) or
// against the binary's own JSON document.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_holdfast.h"

namespace {

using holdfast_test::kSourceDir;
using holdfast_test::RunHoldfast;
using holdfast_test::RunResult;
namespace fs = std::filesystem;

std::string Pct(double vl) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * vl);
  return buf;
}

// A file in the temporary folder, removed at the end of the test.
class ImpossibleTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& stem, const nlohmann::json& doc) {
    const fs::path p = fs::temp_directory_path() /
                       ("holdfast_impossible_" + stem + "_" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << doc.dump(1);
    files_.push_back(p);
    return p;
  }
  fs::path OutDir(const std::string& stem) {
    const fs::path p = fs::temp_directory_path() /
                       ("holdfast_impossible_" + stem + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    files_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& f : files_) fs::remove_all(f);
  }

 private:
  std::vector<fs::path> files_;
};

constexpr double kPatm = 97500.0;
constexpr double kSide = 0.2;  // m: the square cup, area 0.04 m^2

// One square cup of side 0.2 m at the origin under `wrench` (N, N m).
nlohmann::json OneSquare(const nlohmann::json& wrench, double vl) {
  return {{"environment", {{"p_atm", kPatm}}},
          {"cups", {{{"shape", "square"}, {"side", kSide}}}},
          {"vacuum", {{"level", vl}, {"max", 0.8}}},
          {"loads", {{{"name", "load"}, {"wrench", wrench}}}}};
}

void ExpectHas(const std::string& text, const std::string& piece) {
  EXPECT_NE(text.find(piece), std::string::npos) << "lacks '" << piece << "' in:\n" << text;
}

void ExpectOneSentence(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  ASSERT_NE(at, std::string::npos) << text;
  const auto end = text.find('\n', at);
  ASSERT_NE(end, std::string::npos) << text;
  EXPECT_EQ(text.find(prefix, at + 1), std::string::npos) << "said twice: " << text;
}

TEST_F(ImpossibleTest, AVacuumTooWeakSaysWhichCaseNeedsHowMuch) {
  // The paper's part at vl = 0.5, below the 61.7 % its worst tilt needs (cli_test); the
  // numbers of the sentence are those of the binary's JSON document.
  std::ifstream in(kSourceDir / "instances/paper_example.json");
  nlohmann::json inst = nlohmann::json::parse(in);
  inst["vacuum"]["level"] = 0.5;
  const fs::path file = Write("weak", inst);
  const RunResult json = RunHoldfast({"analyze", file.string(), "--json"});
  ASSERT_EQ(json.exit_code, 1) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  const std::string worst = doc["worst"]["vl_required_case"];
  const double need = doc["worst"]["vl_required"];
  const std::string sentence = "does not hold: load case '" + worst + "' detaches: it needs " +
                               Pct(need) + " vacuum, more than vacuum.level 50.0 %";
  // --json: stdout is the document alone, the sentence is on stderr.
  ExpectHas(json.err, "holdfast: " + sentence);
  const RunResult table = RunHoldfast({"analyze", file.string()});
  EXPECT_EQ(table.exit_code, 1) << table.err;
  ExpectHas(table.out, sentence);
  ExpectHas(table.out, "load cases do not hold)");
  ExpectOneSentence(table.out, "does not hold: ");
}

TEST_F(ImpossibleTest, ALoadHarderThanAnyVacuumSaysNoVacuumHolds) {
  // Fz = -10 kN pulls off a cup that a perfect vacuum holds with p_atm L^2 = 3900 N:
  // vl_min = 10000 / 3900 = 256.4 %.
  const fs::path file = Write("pull", OneSquare({0, 0, -10000, 0, 0, 0}, 0.64));
  const RunResult r = RunHoldfast({"analyze", file.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  ExpectHas(r.out,
            "does not hold: no vacuum holds load case 'load': against detachment it "
            "needs " +
                Pct(10000.0 / (kPatm * kSide * kSide)) +
                " vacuum, more than a perfect vacuum (100 %)");
  ExpectOneSentence(r.out, "does not hold: ");
}

TEST_F(ImpossibleTest, FrictionTooLowSaysTheFrictionAndTheVacuumThatWouldHold) {
  // Fx = 1000 N pushes the centred square sideways (pure translation): f_min = F / (vl p_atm
  // L^2) = 0.641 at vl = 0.4 against mu = 0.5; it holds from vl = F / (mu p_atm L^2) = 51.3 %,
  // within vacuum.max.
  nlohmann::json inst = OneSquare({1000, 0, 0, 0, 0, 0}, 0.4);
  inst["part"] = {{"friction", 0.5}};
  const fs::path file = Write("slip", inst);
  const RunResult r = RunHoldfast({"analyze", file.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  char f[16];
  std::snprintf(f, sizeof f, "%.3g", 1000.0 / (0.4 * kPatm * kSide * kSide));
  ExpectHas(r.out, std::string("does not hold: load case 'load' slips: it needs friction ") + f +
                       " at vacuum.level 40.0 % but part.friction is 0.5; it would hold at " +
                       Pct(1000.0 / (0.5 * kPatm * kSide * kSide)) +
                       " vacuum (the generator's vacuum.max of 80.0 % would do)");
}

TEST_F(ImpossibleTest, FrictionNoVacuumCanMakeEnoughSaysSo) {
  // The same push of 2000 N with mu = 0.1 needs F / (mu p_atm L^2) = 512.8 % vacuum.
  nlohmann::json inst = OneSquare({2000, 0, 0, 0, 0, 0}, 0.64);
  inst["part"] = {{"friction", 0.1}};
  const fs::path file = Write("slip_hopeless", inst);
  const RunResult r = RunHoldfast({"analyze", file.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  ExpectHas(r.out, "; no vacuum holds it: it would take " +
                       Pct(2000.0 / (0.1 * kPatm * kSide * kSide)) +
                       ", more than a perfect vacuum (100 %)");
}

TEST_F(ImpossibleTest, CupsOffTheFaceOrOverlappingDoNotHold) {
  // A 0.3 m square face: a 0.2 m cup centred 0.1 m off reaches x = 0.2 > 0.15 (off the face);
  // two 0.1 m cups 0.09 m apart overlap by 10 mm. The model alone says both hold.
  nlohmann::json inst = OneSquare({0, 0, -100, 0, 0, 0}, 0.64);
  inst["part"] = {
      {"face", {{"outer", {{-0.15, -0.15}, {0.15, -0.15}, {0.15, 0.15}, {-0.15, 0.15}}}}}};
  inst["cups"][0]["center"] = {0.1, 0};
  const RunResult off = RunHoldfast({"analyze", Write("off_face", inst).string()});
  EXPECT_EQ(off.exit_code, 1) << off.err;
  ExpectHas(off.out,
            "does not hold: every load case holds, but the cups do not fit on "
            "part.face: cup 0 crosses or leaves the outline");
  inst["cups"] = {{{"shape", "square"}, {"side", 0.1}, {"center", {-0.06, 0}}},
                  {{"shape", "square"}, {"side", 0.1}, {"center", {0.03, 0}}}};
  const RunResult overlap = RunHoldfast({"analyze", Write("overlap", inst).string(), "--json"});
  EXPECT_EQ(overlap.exit_code, 1) << overlap.err;
  ExpectHas(overlap.err,
            "holdfast: does not hold: every load case holds, but the cups do not "
            "fit on part.face: cups 0 and 1 overlap");
  // Moved apart and onto the face, the same cups hold.
  inst["cups"][1]["center"] = {0.06, 0};
  EXPECT_EQ(RunHoldfast({"analyze", Write("apart", inst).string()}).exit_code, 0);
}

// A square face of side `side` (m) for `count` round cups of 50 mm.
nlohmann::json SquareFace(double side, int count, double vl, double mass) {
  return {{"environment", {{"p_atm", kPatm}}},
          {"part",
           {{"mass", mass},
            {"com", {side / 2, side / 2, -0.01}},
            {"friction", 0.5},
            {"face", {{"outer", {{0, 0}, {side, 0}, {side, side}, {0, side}}}}}}},
          {"vacuum", {{"level", vl}}},
          {"loads",
           {{{"name", "lift"},
             {"pose", {{"axis", "x"}, {"angle_deg", 0}}},
             {"acceleration", {0, 0, 5}}}}},
          {"optimize",
           {{"cup", {{"shape", "circle"}, {"diameter", 0.05}}},
            {"count", count},
            {"objective", "detach"},
            {"margin", 0.005},
            {"gap", 0.005}}}};
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `holdfast optimize FILE --out OUT` with one start: an impossible design exits 1.
RunResult Optimize(const fs::path& file, const fs::path& out) {
  const RunResult r =
      RunHoldfast({"optimize", file.string(), "--out", out.string(), "--starts", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;
  return r;
}

TEST_F(ImpossibleTest, MoreCupsThanTheFaceHoldsIsNoLayoutWithTheReport) {
  // 12 discs of 50 mm, each grown by half the 5 mm gap (less than the margin), are disjoint in
  // the face and cover 12 pi 0.0275^2 = 285.1 cm^2 > the 0.12 m face's 144 cm^2: provably no
  // layout; the sentence says so with both areas.
  const fs::path out = OutDir("crowded");
  const RunResult r = Optimize(Write("crowded", SquareFace(0.12, 12, 0.6, 1.0)), out);
  const std::string sentence =
      "no layout: no place found for 12 cups of 50 mm across on the face with margin 5 mm and "
      "gap 5 mm: they cannot fit, their 12 footprints, each grown by half the gap or the margin "
      "(the smaller), are disjoint and cover 285.1 cm^2, and the face has 144 cm^2";
  ExpectHas(r.out, sentence);
  const std::string report = ReadAll(out / "report.md");
  ExpectHas(report, "**No layout**: no place found for 12 cups");
  EXPECT_FALSE(fs::exists(out / "layout.json"));  // nothing to re-analyse
}

TEST_F(ImpossibleTest, CupsThatFitByAreaButNotByPlaceAreNoLayout) {
  // Centres of 50 mm cups with 5 mm margin on a 0.12 m square lie in a 60 mm square and must be
  // 55 mm apart; the square cut into 2 x 2 cells of diameter 42 mm < 55 mm holds one centre a
  // cell (pigeonhole): no layout of 5, though 5 discs (98 cm^2) are less than the face
  // (144 cm^2). The verdict says "cannot fit" with that proof.
  const fs::path out = OutDir("packed");
  const RunResult r = Optimize(Write("packed", SquareFace(0.12, 5, 0.6, 1.0)), out);
  ExpectHas(r.out,
            "no layout: no place found for 5 cups of 50 mm across on the face with "
            "margin 5 mm and gap 5 mm: they cannot fit, the region of the cup centres "
            "holds at most 4 centres 55 mm apart");
  EXPECT_TRUE(fs::is_regular_file(out / "report.md"));
}

TEST_F(ImpossibleTest, ALoadThatPressesThePartOnHoldsWithoutVacuumAndSaysSo) {
  // Fz = +500 N presses the part onto the square cup: the detachment root is
  // vl_min = -500 / (p_atm L^2) = -12.8 % (closed form, one cup under a pure normal load). The
  // JSON keeps that raw root; the table reads it as "holds without vacuum", never as -12.8.
  const fs::path file = Write("push", OneSquare({0, 0, 500, 0, 0, 0}, 0.5));
  const RunResult json = RunHoldfast({"analyze", file.string(), "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  const double raw = -500.0 / (kPatm * kSide * kSide);
  EXPECT_NEAR(doc["worst"]["vl_min"].get<double>(), raw, 1e-12);
  const RunResult table = RunHoldfast({"analyze", file.string()});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  ExpectHas(table.out, "holds without vacuum (the load presses the part on)");
  // The table gives the words, not the raw negative root (that stays in the JSON).
  ExpectHas(table.out, "worst vl_min none at ");
  EXPECT_EQ(table.out.find(Pct(raw).substr(0, Pct(raw).size() - 2)), std::string::npos)
      << table.out;
}

TEST_F(ImpossibleTest, ALayoutThatNoVacuumHoldsIsWrittenAndSaysWhy) {
  // 4 cups of 50 mm hold at most 4 p_atm pi 0.025^2 = 765.8 N; a 500 kg part lifted at 5 m/s^2
  // beyond g weighs 500 (9.81 + 5) = 7405 N: vl_min >= 967 %, whatever the layout.
  const fs::path out = OutDir("heavy");
  const RunResult r = Optimize(Write("heavy", SquareFace(0.4, 4, 0.6, 500.0)), out);
  ExpectHas(r.out,
            "does not hold: no vacuum holds load case 'lift': against detachment it "
            "needs ");
  const double bound = 500.0 * (9.81 + 5.0) / (4 * kPatm * 3.14159265358979 * 0.025 * 0.025);
  const auto at = r.out.find("it needs ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(std::stod(r.out.substr(at + 9)), 100.0 * bound * (1 - 1e-3)) << r.out;
  for (const char* f : {"layout.json", "layout.dxf", "layout.step", "layout.svg", "report.md"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  ExpectHas(ReadAll(out / "report.md"), "**Does not hold**: no vacuum holds load case 'lift'");
}

}  // namespace
