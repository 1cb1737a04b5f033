// No lost work (issue 6 item 6): every output is written to a temporary file and renamed, so a
// full disk or an unwritable folder gives exit 2 with one line naming the path, leaves any old
// file as it was, and leaves no partial or temporary file behind. A full disk is simulated with
// a file size limit (RLIMIT_FSIZE, SIGXFSZ ignored: writes past it fail with EFBIG), which
// binds root too; an unwritable folder is /proc (no new files there, for root either) and a
// path under a regular file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "run_holdfast.h"

namespace {

using holdfast_test::ExpectOneLine;
using holdfast_test::kSourceDir;
using holdfast_test::RunHoldfast;
using holdfast_test::RunOptions;
using holdfast_test::RunResult;
namespace fs = std::filesystem;

const std::string kPlate = (kSourceDir / "instances/plate_with_holes.json").string();
const std::string kPaper = (kSourceDir / "instances/paper_example.json").string();

fs::path TempPath(const std::string& stem) {
  return fs::temp_directory_path() / ("holdfast_safety_" + stem + "_" + std::to_string(::getpid()));
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void ExpectExit2Naming(const RunResult& r, const std::string& path, const std::string& why) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ExpectOneLine(r.err);
  EXPECT_EQ(r.err.rfind("holdfast: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << "does not name " << path << ": " << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << "lacks '" << why << "': " << r.err;
}

// Nothing in `dir` but complete files: no temporary left, every JSON file parses.
void ExpectNoPartialFiles(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "temporary left behind: " << name;
    if (e.path().extension() == ".json") {
      EXPECT_NO_THROW({
        const auto doc = nlohmann::json::parse(ReadAll(e.path()));
        (void)doc;
      }) << name
         << " is partial";
    }
  }
}

TEST(OutputSafetyTest, AFullDiskGivesExit2AndKeepsTheOldReport) {
  // The first run writes every output; the second, with writes limited to 2 KiB a file, must
  // fail on the first file larger than that (layout.json, the picture or the report) and keep
  // what the first run wrote byte for byte.
  const fs::path out = TempPath("full");
  fs::remove_all(out);
  const RunResult first = RunHoldfast({"optimize", kPlate, "--out", out.string(), "--starts", "1"});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  std::map<std::string, std::string> before;
  for (const auto& e : fs::directory_iterator(out)) before[e.path().filename()] = ReadAll(e.path());
  std::size_t large = 0;
  for (const auto& [name, bytes] : before) large += bytes.size() > 2048;
  ASSERT_GT(large, 0u) << "no output is larger than the limit: the test would not test";
  RunOptions limited;
  limited.file_size_limit = 2048;
  const RunResult full =
      RunHoldfast({"optimize", kPlate, "--out", out.string(), "--starts", "1"}, limited);
  ExpectExit2Naming(full, out.string(), "File too large");
  ExpectNoPartialFiles(out);
  std::map<std::string, std::string> after;
  for (const auto& e : fs::directory_iterator(out)) after[e.path().filename()] = ReadAll(e.path());
  for (const auto& [name, bytes] : before) {
    if (bytes.size() > 2048) {
      EXPECT_EQ(after[name], bytes) << name << " was overwritten";
    }
  }
  fs::remove_all(out);
}

TEST(OutputSafetyTest, AFullDiskDuringASweepLeavesNoHalfCsv) {
  const fs::path out = TempPath("sweep_full");
  fs::remove_all(out);
  RunOptions limited;
  limited.file_size_limit = 1024;  // sweep.csv of the paper's 91 cases is far larger
  const RunResult r = RunHoldfast({"sweep", kPaper, "--out", out.string()}, limited);
  ExpectExit2Naming(r, (out / "sweep.csv").string(), "File too large");
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  ExpectNoPartialFiles(out);
  fs::remove_all(out);
}

TEST(OutputSafetyTest, AFullDiskForThePictureGivesExit2) {
  const fs::path pic = TempPath("picture") += ".png";
  RunOptions limited;
  limited.file_size_limit = 1024;
  const RunResult r = RunHoldfast({"analyze", kPaper, "--picture", pic.string()}, limited);
  ExpectExit2Naming(r, pic.string(), "File too large");
  EXPECT_FALSE(fs::exists(pic));
  ExpectNoPartialFiles(pic.parent_path());
}

TEST(OutputSafetyTest, AnUnwritableFolderGivesExit2NamingIt) {
  // /proc exists but takes no new files.
  ExpectExit2Naming(RunHoldfast({"optimize", kPlate, "--out", "/proc", "--starts", "1"}), "/proc/",
                    "cannot write");
  ExpectExit2Naming(RunHoldfast({"sweep", kPaper, "--out", "/proc"}), "/proc/sweep.csv",
                    "cannot write");
}

TEST(OutputSafetyTest, AnOutputFolderUnderAFileGivesExit2NamingIt) {
  const fs::path file = TempPath("a_file");
  std::ofstream(file) << "not a folder\n";
  const std::string out = (file / "out").string();
  ExpectExit2Naming(RunHoldfast({"optimize", kPlate, "--out", out, "--starts", "1"}), out,
                    "cannot create output folder");
  ExpectExit2Naming(RunHoldfast({"sweep", kPaper, "--out", out}), out,
                    "cannot create output folder");
  EXPECT_EQ(ReadAll(file), "not a folder\n");
  fs::remove(file);
}

}  // namespace
