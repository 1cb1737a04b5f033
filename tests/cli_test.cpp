// The `holdfast` command against docs/outputs.md's contract: exit codes, the one-line error on bad
// input (tests/bad_input/MANIFEST), and the `analyze --json` document of the paper's example
// checked against docs/model.md's "Reproducing the paper" numbers.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_holdfast.h"
#include "sanitizer_slowdown.h"

namespace {

using holdfast_test::ExpectOneLine;
using holdfast_test::kBinary;
using holdfast_test::kSourceDir;
using holdfast_test::RunHoldfast;
using holdfast_test::RunResult;
const std::filesystem::path kBadInputDir = kSourceDir / "tests" / "bad_input";

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::is_regular_file(kBinary))
        << kBinary << " is not built (build the holdfast_cli target first)";
  }
};

struct ManifestLine {
  std::string file;
  int exit_code;
  std::string field;  // "-": the whole file is at fault
  std::string substring;
  std::string command = "analyze";  // or "optimize" (run with --out into a fresh folder)
};

std::vector<ManifestLine> ReadManifest() {
  std::ifstream in(kBadInputDir / "MANIFEST");
  EXPECT_TRUE(in) << "cannot open " << kBadInputDir / "MANIFEST";
  std::vector<ManifestLine> lines;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string col; std::getline(ss, col, '\t');) cols.push_back(col);
    if (cols.size() != 4 && cols.size() != 5) {
      ADD_FAILURE() << "MANIFEST line " << number << " has " << cols.size()
                    << " tab-separated columns, not 4 or 5: " << line;
      continue;
    }
    lines.push_back({cols[0], std::stoi(cols[1]), cols[2], cols[3],
                     cols.size() == 5 ? cols[4] : std::string("analyze")});
    EXPECT_TRUE(lines.back().command == "analyze" || lines.back().command == "optimize")
        << "MANIFEST line " << number << ": unknown command " << lines.back().command;
  }
  return lines;
}

TEST_F(CliTest, BadInputCorpusGivesOneLineNamingFileAndField) {
  const auto manifest = ReadManifest();
  EXPECT_GE(manifest.size(), 100u);
  // Every file of the corpus is listed, every listed file exists.
  std::set<std::string> listed;
  for (const auto& m : manifest) EXPECT_TRUE(listed.insert(m.file).second) << m.file << " twice";
  for (const auto& entry : std::filesystem::directory_iterator(kBadInputDir)) {
    const std::string name = entry.path().filename().string();
    if (name != "MANIFEST") {
      EXPECT_TRUE(listed.count(name)) << name << " is not in MANIFEST";
    }
  }
  const auto out = std::filesystem::temp_directory_path() /
                   ("holdfast_corpus_out_" + std::to_string(::getpid()));
  for (const auto& m : manifest) {
    SCOPED_TRACE(m.file);
    const std::string path = (kBadInputDir / m.file).string();
    ASSERT_TRUE(std::filesystem::exists(path));
    std::filesystem::remove_all(out);
    const RunResult r =
        m.command == "optimize"
            ? RunHoldfast({"optimize", path, "--out", out.string(), "--starts", "1"})
            : RunHoldfast({"analyze", path});
    EXPECT_EQ(r.exit_code, m.exit_code) << r.err;
    ExpectOneLine(r.err);
    if (m.exit_code == 0) {
      // A remark, not a failure (an implausible size): the result is still printed.
      EXPECT_EQ(r.err.rfind("holdfast: warning: ", 0), 0u) << r.err;
      EXPECT_NE(r.out, "");
    } else {
      EXPECT_EQ(r.err.rfind("holdfast: error: ", 0), 0u) << r.err;
      EXPECT_EQ(r.out, "");
      // Bad input writes nothing: not even the output folder.
      EXPECT_FALSE(std::filesystem::exists(out)) << "bad input wrote " << out;
    }
    EXPECT_NE(r.err.find(path), std::string::npos) << "does not name the file: " << r.err;
    if (m.field == "-") {
      EXPECT_EQ(r.err.find("field '"), std::string::npos) << r.err;
    } else {
      EXPECT_NE(r.err.find("field '" + m.field + "'"), std::string::npos)
          << "does not name field '" << m.field << "': " << r.err;
    }
    EXPECT_NE(r.err.find(m.substring), std::string::npos)
        << "lacks '" << m.substring << "': " << r.err;
  }
  std::filesystem::remove_all(out);
}

// `holdfast analyze PATH` on something that is not a readable file: exit 2, one line naming it.
void ExpectCannotRead(const std::string& path) {
  const RunResult r = RunHoldfast({"analyze", path});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot read file"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingFileExits2) {
  ExpectCannotRead((kBadInputDir / "no_such_file.json").string());
}

TEST_F(CliTest, DirectoryExits2) { ExpectCannotRead(kBadInputDir.string()); }

TEST_F(CliTest, HelpAndVersionExit0) {
  const RunResult help = RunHoldfast({"--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("analyze"), std::string::npos) << help.out;
  const RunResult version = RunHoldfast({"--version"});
  EXPECT_EQ(version.exit_code, 0) << version.err;
  EXPECT_NE(version.out.find(HOLDFAST_VERSION), std::string::npos) << version.out;
  const RunResult analyze_help = RunHoldfast({"analyze", "--help"});
  EXPECT_EQ(analyze_help.exit_code, 0) << analyze_help.err;
}

TEST_F(CliTest, CommandLineErrorsExit2WithOneLine) {
  const std::string file = (kSourceDir / "instances" / "paper_example.json").string();
  const std::vector<std::vector<std::string>> cases = {
      {"frobnicate"},
      {"--frobnicate"},
      {"analyze", file, "--frobnicate"},
      {},
      {"analyze"},
      // Enum options take their words only (not the enum's numbers).
      {"optimize", file, "--out", "unused", "--objective", "cheapest"},
      {"optimize", file, "--out", "unused", "--objective", "0"},
      {"optimize", file, "--out", "unused", "--solver", "simplex"},
      {"batch", "instances", "--out", "unused", "--objective", "2"}};
  for (const auto& args : cases) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    SCOPED_TRACE(joined);
    const RunResult r = RunHoldfast(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    ExpectOneLine(r.err);
    if (args.size() > 4) {
      EXPECT_NE(r.err.find("is not one of"), std::string::npos) << r.err;
    }
  }
  EXPECT_FALSE(std::filesystem::exists("unused"));
}

// The case named `name` in the document's load_cases.
const nlohmann::json* FindCase(const nlohmann::json& doc, const std::string& name) {
  for (const auto& c : doc["load_cases"])
    if (c.value("name", "") == name) return &c;
  return nullptr;
}

TEST_F(CliTest, PaperExampleJsonMatchesModelNumbers) {
  const RunResult r = RunHoldfast(
      {"analyze", (kSourceDir / "instances" / "paper_example.json").string(), "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // Exactly one document: parse() rejects anything but whitespace after it.
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    FAIL() << "stdout is not one JSON document: " << e.what() << "\n" << r.out.substr(0, 500);
  }
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc.value("instance", ""), "paper-example");
  ASSERT_TRUE(doc.contains("load_cases") && doc["load_cases"].is_array());
  ASSERT_EQ(doc["load_cases"].size(), 91u);
  for (const auto& c : doc["load_cases"])
    for (const char* key :
         {"name", "wrench", "p0", "a", "b", "p_min", "vl_min", "f_min", "K", "holds"})
      EXPECT_TRUE(c.contains(key)) << c.value("name", "?") << " lacks '" << key << "'";

  // docs/model.md "Reproducing the paper", beta = 90 deg at vl = 0.64: p0 = 3120 N/m,
  // b = -26 474 N/m^2, lower corner pressure 473 N/m; f = 0.290 and K = (-0.080, -0.072) m from
  // both the K solve and the convex check. Tolerances: the digits docs/model.md quotes.
  const nlohmann::json* c90 = FindCase(doc, "tilt@90");
  ASSERT_NE(c90, nullptr);
  const auto& t90 = *c90;
  ASSERT_TRUE(t90["wrench"].is_array() && t90["wrench"].size() == 6u);
  const double wrench90[6] = {0, -333, 0, -141.192, 0, -53.946};  // Mg (0, -1, 0, z_G, 0, -x_G)
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(t90["wrench"][k].get<double>(), wrench90[k], 1e-6);
  EXPECT_NEAR(t90["p0"].get<double>(), 3120.0, 1.0);
  EXPECT_NEAR(t90["a"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(t90["b"].get<double>(), -26474.0, 0.002 * 26474.0);
  EXPECT_NEAR(t90["p_min"].get<double>(), 473.0, 0.005 * 473.0);
  ASSERT_TRUE(t90["f_min"].is_number()) << t90["f_min"];
  EXPECT_NEAR(t90["f_min"].get<double>(), 0.290, 0.001);
  ASSERT_TRUE(t90["K"].is_array() && t90["K"].size() == 2u) << t90["K"];
  EXPECT_NEAR(t90["K"][0].get<double>(), -0.080, 0.001);
  EXPECT_NEAR(t90["K"][1].get<double>(), -0.072, 0.001);
  EXPECT_NEAR(t90["vl_min"].get<double>(), 0.543, 0.001);  // docs/outputs.md's example
  EXPECT_EQ(t90["holds"], true);

  // beta = 0: the weight only pulls off, no tangential load: f = 0 and no K (docs/model.md).
  const nlohmann::json* c0 = FindCase(doc, "tilt@0");
  ASSERT_NE(c0, nullptr);
  ASSERT_TRUE((*c0)["f_min"].is_number()) << (*c0)["f_min"];
  EXPECT_EQ((*c0)["f_min"].get<double>(), 0.0);
  EXPECT_TRUE((*c0)["K"].is_null()) << (*c0)["K"];
  EXPECT_NEAR((*c0)["p0"].get<double>(), 2704.0, 1.0);  // docs/model.md: 2704 N/m (paper: 2710)

  // vl_min (eq. 33) peaks at 61.6 % near beta = 61.7 deg: tilt@62 on the 1 deg grid.
  ASSERT_TRUE(doc.contains("worst") && doc["worst"].is_object());
  const auto& worst = doc["worst"];
  EXPECT_NEAR(worst["vl_min"].get<double>(), 0.616, 0.001);
  EXPECT_EQ(worst.value("vl_min_case", ""), "tilt@62");
  EXPECT_TRUE(worst.contains("f_min"));
  EXPECT_TRUE(worst.contains("f_min_case"));
}

}  // namespace

namespace {

std::string SourcePath(const std::string& rel) { return (kSourceDir / rel).string(); }

nlohmann::json ParseOne(const RunResult& r) {
  try {
    return nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "stdout is not one JSON document: " << e.what();
    return {};
  }
}

TEST_F(CliTest, CatalogCommandListsEveryCupOfTheFile) {
  // Reference: instances/catalog/cups.json read here with nlohmann.
  std::ifstream in(kSourceDir / "instances/catalog/cups.json");
  const nlohmann::json file = nlohmann::json::parse(in);
  const RunResult table = RunHoldfast({"catalog"});
  EXPECT_EQ(table.exit_code, 0) << table.err;
  for (const auto& c : file["cups"])
    EXPECT_NE(table.out.find(c["id"].get<std::string>() + " "), std::string::npos) << c["id"];
  const RunResult json = RunHoldfast({"catalog", "--json"});
  EXPECT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json doc = ParseOne(json);
  ASSERT_EQ(doc["cups"].size(), file["cups"].size());
  for (std::size_t i = 0; i < doc["cups"].size(); ++i)
    EXPECT_EQ(doc["cups"][i]["id"], file["cups"][i]["id"]);
  const RunResult bad =
      RunHoldfast({"catalog", "--file", SourcePath("tests/bad_input/malformed.json")});
  EXPECT_EQ(bad.exit_code, 2);
  ExpectOneLine(bad.err);
}

TEST_F(CliTest, FourCupsJsonBalancesAndDoesNotDependOnThreads) {
  const std::string file = SourcePath("instances/four_cups.json");
  const RunResult one = RunHoldfast({"analyze", file, "--json", "--threads", "1"});
  const RunResult two = RunHoldfast({"analyze", file, "--json", "--threads", "2"});
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);  // identical results for any thread count
  const nlohmann::json doc = ParseOne(one);
  ASSERT_EQ(doc["cups"].size(), 4u);
  EXPECT_EQ(doc["cups"][0]["catalog"], "flat-50");
  EXPECT_DOUBLE_EQ(doc["cups"][3]["vacuum_level"].get<double>(), 0.5);
  for (const auto& c : doc["load_cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    // Eq. 17 from the printed numbers: Fz + sum F_V,i - sum line loads = 0.
    double sum = c["wrench"][2].get<double>();
    for (const auto& u : c["cups"])
      sum += u["vacuum_force"].get<double>() - u["line_load"].get<double>();
    EXPECT_NEAR(sum, 0.0, 1e-9);
    const double required = c["vacuum_needed"]["required"].get<double>();
    EXPECT_GE(required, 1.5 * c["vl_min"].get<double>() - 1e-12);
  }
  EXPECT_TRUE(doc["sizing_rules"].is_object());
  EXPECT_NEAR(doc["margins"]["vacuum_level"].get<double>(),
              0.6 - doc["worst"]["vl_required"].get<double>(), 1e-12);
}

TEST_F(CliTest, ADesignThatDoesNotHoldExits1WithTheReport) {
  // The paper's part at vl = 0.5, below its vl_min of 61.7 % near 62 deg.
  std::ifstream in(kSourceDir / "instances/paper_example.json");
  nlohmann::json inst = nlohmann::json::parse(in);
  inst["vacuum"]["level"] = 0.5;
  const auto path = std::filesystem::temp_directory_path() /
                    ("holdfast_cli_weak_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << inst.dump();
  const RunResult r = RunHoldfast({"analyze", path.string(), "--json"});
  std::filesystem::remove(path);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const nlohmann::json doc = ParseOne(r);
  EXPECT_FALSE(doc["holds"].get<bool>());
  EXPECT_LT(doc["margins"]["vacuum_level"].get<double>(), 0.0);
}

TEST_F(CliTest, PictureIsWrittenAndABadPictureExits2) {
  const auto pic = std::filesystem::temp_directory_path() /
                   ("holdfast_cli_pic_" + std::to_string(::getpid()) + ".svg");
  const RunResult r =
      RunHoldfast({"analyze", SourcePath("instances/four_cups.json"), "--picture", pic.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::file_size(pic) > 1000);
  std::filesystem::remove(pic);
  const RunResult bad =
      RunHoldfast({"analyze", SourcePath("instances/four_cups.json"), "--picture", "/tmp/x.jpg"});
  EXPECT_EQ(bad.exit_code, 2);
  ExpectOneLine(bad.err);
}

}  // namespace

namespace {

TEST_F(CliTest, OptimizeWritesALayoutThatAnalyzeReads) {
  const auto out =
      std::filesystem::temp_directory_path() / ("holdfast_cli_opt_" + std::to_string(::getpid()));
  const RunResult r = RunHoldfast({"optimize", SourcePath("instances/plate_with_holes.json"),
                                   "--out", out.string(), "--threads", "2", "--starts", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* f :
       {"layout.json", "layout.dxf", "layout.step", "layout.svg", "layout.png", "report.md"})
    EXPECT_TRUE(std::filesystem::is_regular_file(out / f)) << f;
  const RunResult again = RunHoldfast({"analyze", (out / "layout.json").string(), "--json"});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json doc = ParseOne(again);
  ASSERT_EQ(doc["cups"].size(), 4u);
  for (const auto& c : doc["cups"]) EXPECT_EQ(c["catalog"], "flat-40");
  const RunResult bad =
      RunHoldfast({"optimize", SourcePath("instances/paper_example.json"), "--out", out.string()});
  EXPECT_EQ(bad.exit_code, 2);  // no part.face to place cups on
  ExpectOneLine(bad.err);
  std::filesystem::remove_all(out);
}

TEST_F(CliTest, OptimizeCupRangeAndTypesChooseTheFewestThatHold) {
  // sheet_cup_choice.json: three catalogue types, 2..6 cups, an envelope. The chosen layout is
  // re-read by analyze, whose own vacuum-needed figure must be within vacuum.max (80 %), and
  // the report lists every candidate tried.
  const auto out =
      std::filesystem::temp_directory_path() / ("holdfast_cli_range_" + std::to_string(::getpid()));
  const RunResult r = RunHoldfast({"optimize", SourcePath("instances/sheet_cup_choice.json"),
                                   "--out", out.string(), "--threads", "2", "--starts", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find(" holds at 80.0 % vacuum"), std::string::npos) << r.out;
  const RunResult again = RunHoldfast({"analyze", (out / "layout.json").string(), "--json"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json doc = ParseOne(again);
  ASSERT_GE(doc["cups"].size(), 2u);
  ASSERT_LE(doc["cups"].size(), 6u);
  double needed = 0.0;
  for (const auto& c : doc["load_cases"])
    needed = std::max(needed, c["vacuum_needed"]["required"].get<double>());
  EXPECT_LE(needed, 0.8);
  std::ifstream report(out / "report.md");
  const std::string text((std::istreambuf_iterator<char>(report)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("## Cup types and counts tried"), std::string::npos);
  EXPECT_NE(text.find("(chosen)"), std::string::npos);
  for (const char* bad : {"5..2", "0..3", "2..x"}) {
    const RunResult b = RunHoldfast({"optimize", SourcePath("instances/sheet_cup_choice.json"),
                                     "--out", out.string(), "--cups", bad});
    EXPECT_EQ(b.exit_code, 2) << bad;
    ExpectOneLine(b.err);
    EXPECT_NE(b.err.find("--cups"), std::string::npos) << b.err;
  }
  std::filesystem::remove_all(out);
}

TEST_F(CliTest, SolverFailureOnEveryAttemptExits3WithTheReportWritten) {
  // NaN rows injected into both solvers' callbacks (the test hook HOLDFAST_INJECT_FAULT): exit 3,
  // one line naming the failure, report.md still written; NaN in SLSQP alone: Ipopt takes
  // over and the run succeeds.
  const auto out =
      std::filesystem::temp_directory_path() / ("holdfast_cli_fault_" + std::to_string(::getpid()));
  const RunResult r = RunHoldfast({"optimize", SourcePath("instances/plate_with_holes.json"),
                                   "--out", out.string(), "--starts", "2"},
                                  {.env = {{"HOLDFAST_INJECT_FAULT", "nan"}}});
  EXPECT_EQ(r.exit_code, 3) << r.err << r.out;
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("solver failure"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not finite"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "report.md"));
  const RunResult one = RunHoldfast({"optimize", SourcePath("instances/plate_with_holes.json"),
                                     "--out", out.string(), "--starts", "2"},
                                    {.env = {{"HOLDFAST_INJECT_FAULT", "nan-nlopt"}}});
  EXPECT_EQ(one.exit_code, 0) << one.err << one.out;
  std::filesystem::remove_all(out);
}

}  // namespace

namespace {

// An instance whose face is a circle of radius 0.3 m with `n` vertices (and, with `holes`,
// that many small 25-gons on a grid inside it), one square cup on it and one wrench, written
// into the working directory (the build tree) at test time: 30 MB is too much to commit.
std::filesystem::path WriteHugeFace(const std::string& stem, int n, int holes, bool cross) {
  const auto path =
      std::filesystem::current_path() / (stem + "_" + std::to_string(::getpid()) + ".json");
  std::ofstream out(path);
  out.precision(17);
  // The cup lies on the face, above the grid of holes.
  out << R"({"cups": [{"shape": "square", "side": 0.05, "center": [0, 0.22]}],)"
      << R"( "vacuum": {"level": 0.64},)"
      << R"( "loads": [{"name": "w", "wrench": [0, 0, -10, 0, 0, 0]}],)"
      << R"( "part": {"mass": 1, "com": [0, 0, -0.01], "face": {"outer": [)";
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    double x = 0.3 * std::cos(a), y = 0.3 * std::sin(a);
    // The last vertex pulled across the circle: its edges cross the ring near (-0.3, 0).
    if (cross && i == n - 1) x = -0.35, y = 0.0;
    out << (i ? ", [" : "[") << x << ", " << y << "]";
  }
  out << "]";
  if (holes > 0) {
    out << R"(, "holes": [)";
    const int side = static_cast<int>(std::ceil(std::sqrt(holes)));
    for (int h = 0; h < holes; ++h) {
      const double x = -0.15 + 0.3 * (h % side) / side, y = -0.15 + 0.3 * (h / side) / side;
      const double r = 0.05 / side;
      out << (h ? ", [" : "[");
      for (int k = 0; k < 25; ++k) {
        const double a = 2.0 * M_PI * k / 25;
        out << (k ? ", [" : "[") << x + r * std::cos(a) << ", " << y + r * std::sin(a) << "]";
      }
      out << "]";
    }
    out << "]";
  }
  out << "}}}\n";
  return path;
}

// Issue 6: a face of a million vertices must finish in seconds. The bound is on the process's
// CPU time (a machine busy with other builds stretches the wall clock, not that): 20 s, about
// six times the Release build's 3 s (room for the sanitizer build).
constexpr double kHugeFaceSeconds = 20.0 * holdfast_test::kSanitizerSlowdown;

// `holdfast analyze` on the generated face: within kHugeFaceSeconds, with `exit_code`.
RunResult AnalyzeHugeFace(const std::string& stem, int n, int holes, bool cross, int exit_code) {
  const auto path = WriteHugeFace(stem, n, holes, cross);
  const RunResult r = RunHoldfast({"analyze", path.string()});
  EXPECT_LT(r.cpu_seconds, kHugeFaceSeconds);
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  std::filesystem::remove(path);
  return r;
}

TEST_F(CliTest, AFaceOfAMillionVerticesIsReadInSeconds) {
  AnalyzeHugeFace("million_vertices", 1000000, 0, false, 0);
}

TEST_F(CliTest, AMillionVerticesWithOneCrossingGiveOneLineInSeconds) {
  const RunResult r = AnalyzeHugeFace("million_vertices_crossing", 1000000, 0, true, 2);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("field 'part.face.outer': is self-intersecting: edges "), std::string::npos)
      << r.err;
}

TEST_F(CliTest, AMillionVerticesInTwentyThousandHolesAreReadInSeconds) {
  // 500000 on the outline and 20000 holes of 25: each hole must be located in the outline
  // without a pass over all of the outline's vertices (that took 40 s: 10^10 vertex visits).
  AnalyzeHugeFace("million_vertices_holes", 500000, 20000, false, 0);
}

}  // namespace

namespace {

// A folder of this test's own, removed at the end.
struct ScratchDir {
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() /
             ("holdfast_cli_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
  std::filesystem::path path;
};

// A 500 x 300 mm plate of 1.15 kg with four 50 mm cups and a 5 m/s^2 lift, every length in mm;
// `units` is spliced in at the top (empty: none, so the lengths are read as metres).
std::string PlateMm(const std::string& units) {
  return "{" + units + R"("part": {"mass": 1.15, "com": [250, 150, -1], "friction": 0.5,
      "face": {"outer": [[0, 0], [500, 0], [500, 300], [0, 300]]}},
    "cups": [{"shape": "circle", "diameter": 50, "center": [100, 75]},
             {"shape": "circle", "diameter": 50, "center": [400, 75]},
             {"shape": "circle", "diameter": 50, "center": [400, 225]},
             {"shape": "circle", "diameter": 50, "center": [100, 225]}],
    "vacuum": {"level": 0.64},
    "loads": [{"name": "lift", "pose": {"axis": "x", "angle_deg": 0}, "acceleration": [0, 0, 5]}],
    "optimize": {"cup": {"shape": "circle", "diameter": 50}, "count": 4, "objective": "detach"}})";
}

}  // namespace

TEST_F(CliTest, APlateInMmWithoutUnitsWarnsAndFailsWithStrict) {
  const ScratchDir dir("plate_units");
  const std::string file = dir.Write("plate.json", PlateMm(""));
  // Read as metres it is 500 m across with cups of 50 m: it "holds" (exit 0) but each size says
  // which unit would make it a plate.
  const RunResult r = RunHoldfast({"analyze", file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out, "");
  const std::string face_warning =
      "holdfast: warning: " + file +
      ": field 'part.face': 500 m across: implausible for a gripped part's face (more than 20 m); "
      "units.length is not given, so lengths are metres: did you mean \"units\": {\"length\": "
      "\"mm\"}?\n";
  EXPECT_EQ(r.err.rfind(face_warning, 0), 0u) << r.err;
  EXPECT_NE(r.err.find(": field 'cups[0] (and 3 more cups)': 50 m across: implausible for a "
                       "suction cup (more than 1 m)"),
            std::string::npos)
      << r.err;
  // --strict: the first warning is the one-line error, exit 2, nothing on stdout or written.
  const std::filesystem::path out = dir.path / "out";
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"analyze", file, "--strict"},
           {"analyze", file, "--json", "--strict"},
           {"sweep", file, "--out", out.string(), "--strict"},
           {"optimize", file, "--out", out.string(), "--strict"}}) {
    SCOPED_TRACE(args[0]);
    const RunResult s = RunHoldfast(args);
    EXPECT_EQ(s.exit_code, 2) << s.err;
    EXPECT_EQ(s.out, "");
    ExpectOneLine(s.err);
    EXPECT_EQ(s.err, "holdfast: error: --strict: " + file +
                         ": field 'part.face': 500 m across: implausible for a gripped part's "
                         "face (more than 20 m); units.length is not given, so lengths are "
                         "metres: did you mean \"units\": {\"length\": \"mm\"}? (and 2 more "
                         "warnings: run without --strict to see them)\n");
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // With its units it is a plate, and --strict has nothing to say.
  const std::string mm = dir.Write("plate_mm.json", PlateMm(R"("units": {"length": "mm"}, )"));
  const RunResult ok = RunHoldfast({"analyze", mm, "--strict"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.err, "");
}

TEST_F(CliTest, AMisspeltLoadFieldIsAnErrorNotADroppedLoad) {
  const ScratchDir dir("misspelt");
  std::string text = PlateMm(R"("units": {"length": "mm"}, )");
  const std::string right = R"("acceleration": [0, 0, 5])";
  text.replace(text.find(right), right.size(), R"("acceleraton": [0, 0, 5])");
  const std::string file = dir.Write("plate.json", text);
  const RunResult r = RunHoldfast({"analyze", file});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "holdfast: error: " + file +
                       ": field 'loads[0].acceleraton': unknown field (did you mean "
                       "'acceleration'?)\n");
}

TEST_F(CliTest, StrictBatchMakesAPartWithAWarningABadInputRow) {
  const ScratchDir dir("strict_batch");
  std::filesystem::create_directories(dir.path / "parts");
  // A 100 x 100 mm plate with one 40 mm cup: lightly loaded, it holds; and the same without
  // units, a plate of 100 m that only warns.
  const std::string part = R"("part": {"mass": 0.1, "com": [50, 50, -1], "friction": 0.5,
      "face": {"outer": [[0, 0], [100, 0], [100, 100], [0, 100]]}},
    "vacuum": {"level": 0.6},
    "loads": [{"name": "lift", "pose": {"axis": "x", "angle_deg": 0}}],
    "optimize": {"cup": {"shape": "circle", "diameter": 40}, "count": 1, "objective": "detach"}})";
  dir.Write("parts/good.json", R"({"units": {"length": "mm"}, )" + part);
  dir.Write("parts/metres.json", "{" + part);
  const std::filesystem::path out = dir.path / "out";
  const RunResult r = RunHoldfast({"batch", (dir.path / "parts").string(), "--out", out.string(),
                                   "--strict", "--starts", "1", "--progress", "none"});
  // The bad part is a bad-input row, the good one still runs: exit 2 (docs: the worst applies).
  EXPECT_EQ(r.exit_code, 2) << r.err << r.out;
  EXPECT_NE(r.err.find("holdfast: error: --strict: metres.json: field 'part.face': 100 m across"),
            std::string::npos)
      << r.err;
  std::ifstream csv(out / "summary.csv");
  std::stringstream rows;
  rows << csv.rdbuf();
  EXPECT_NE(rows.str().find("good,holds,1,"), std::string::npos) << rows.str();
  EXPECT_NE(rows.str().find("metres,bad_input,0,"), std::string::npos) << rows.str();
  // A defaults file with a warning (a cup of 40 m: no units) stops a strict batch before any
  // part runs: the batch's own input is bad, one line, nothing written.
  const std::string defaults =
      dir.Write("defaults.json", R"({"part": {"mass": 1, "com": [0, 0, 0], "friction": 0.5},
        "vacuum": {"level": 0.6}, "loads": [{"name": "lift", "pose": {"axis": "x", "angle_deg": 0}}],
        "optimize": {"cup": {"shape": "circle", "diameter": 40}, "objective": "detach"}})");
  const std::filesystem::path out_d = dir.path / "out_defaults";
  const RunResult d = RunHoldfast({"batch", (dir.path / "parts").string(), "--out", out_d.string(),
                                   "--defaults", defaults, "--strict", "--progress", "none"});
  EXPECT_EQ(d.exit_code, 2) << d.err;
  ExpectOneLine(d.err);
  EXPECT_EQ(d.err.rfind("holdfast: error: --strict: " + defaults +
                            ": field 'optimize.cup': 40 m across: implausible for a suction cup",
                        0),
            0u)
      << d.err;
  EXPECT_FALSE(std::filesystem::exists(out_d / "summary.csv"));
  // Without --strict the same part runs, its warning in its record.
  const RunResult lax =
      RunHoldfast({"batch", (dir.path / "parts").string(), "--out", (dir.path / "lax").string(),
                   "--starts", "1", "--progress", "none"});
  EXPECT_NE(lax.exit_code, 2) << lax.err;
  std::ifstream record(dir.path / "lax" / "metres" / "record.json");
  const nlohmann::json rec = nlohmann::json::parse(record);
  ASSERT_EQ(rec["warnings"].size(), 2u) << rec.dump();  // the face, then optimize.cup
  EXPECT_NE(rec["warnings"][0].get<std::string>().find("100 m across"), std::string::npos);
}

TEST_F(CliTest, CatalogueWarningsReachStderr) {
  const ScratchDir dir("catalogue");
  // 44 mm cups in a catalogue that forgot "units": 44 m, over kPlausibleCupMax (1 m).
  const std::string file =
      dir.Write("cups.json",
                R"({"cups": [{"id": "a", "shape": "circle", "diameter": 44, "outer_diameter": 50,
                                "part_number": "A-1", "height": 0.03},
                               {"id": "b", "shape": "circle", "diameter": 30,
                                "part_number": "B-1", "height": 0.03}]})");
  const RunResult r = RunHoldfast({"catalog", "--file", file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out, "");
  EXPECT_EQ(r.err, "holdfast: warning: " + file +
                       ": field 'cups[0] (and 1 more cup)': 50 m across: implausible for a suction "
                       "cup (more than 1 m); units.length is not given, so lengths are metres: "
                       "did you mean \"units\": {\"length\": \"mm\"}?\n");
}
