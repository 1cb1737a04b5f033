// Plots (io/plot.h) and the sweep output (io/sweep_output.h): files that exist, parse as what
// their extension says, fail loudly, and carry the model's numbers without loss.
#include "io/plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "canonical_problems.h"
#include "holdfast/io/sweep_output.h"
#include "svg_geometry.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
using testing::PaperExample;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string ReadAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The eight bytes every PNG starts with (PNG spec, section 5.2).
bool IsPng(const fs::path& file) {
  const std::string s = ReadAll(file);
  return s.size() > 8 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

bool IsSvg(const fs::path& file) {
  const std::string s = ReadAll(file);
  return s.find("<svg") != std::string::npos && s.find("</svg>") != std::string::npos;
}

/// A fresh folder per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("holdfast_plot_test_" + std::to_string(::getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

PlotSpec SampleSpec() {
  PlotSpec spec;
  spec.title = "sample: three curves, one with a gap";
  spec.x_label = "angle (deg)";
  spec.y_label = "value (N/m)";
  for (int k = 0; k < 3; ++k) {
    PlotSeries s;
    s.label = "series " + std::to_string(k);
    for (int i = 0; i <= 90; ++i) {
      s.x.push_back(i);
      const double y = 1000.0 * std::sin((i + 30.0 * k) * 0.05) + 500.0 * k;
      // A non-finite stretch in the middle series must break its line, not crash or stretch
      // the axis.
      s.y.push_back(k == 1 && i > 40 && i < 50 ? (i % 2 ? kNaN : kInf) : y);
    }
    spec.series.push_back(std::move(s));
  }
  return spec;
}

using PlotTest = TempDirTest;

TEST_F(PlotTest, WritesValidSvgAndPng) {
  const PlotSpec spec = SampleSpec();
  WritePlot(spec, dir_ / "sample.svg");
  WritePlot(spec, dir_ / "sample.png");
  EXPECT_TRUE(IsSvg(dir_ / "sample.svg"));
  EXPECT_TRUE(IsPng(dir_ / "sample.png"));
  // Written through a temporary and renamed: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 2);
}

TEST_F(PlotTest, ExtensionIsCaseInsensitiveAndOverwrites) {
  const PlotSpec spec = SampleSpec();
  WritePlot(spec, dir_ / "upper.PNG");
  WritePlot(spec, dir_ / "upper.PNG");  // replacing an existing file works
  EXPECT_TRUE(IsPng(dir_ / "upper.PNG"));
}

TEST_F(PlotTest, UnwritablePathThrowsRuntimeErrorNamingTheFile) {
  // A path below a regular file cannot be created by anyone, root included.
  std::ofstream(dir_ / "plain_file") << "x";
  for (const char* ext : {".svg", ".png"}) {
    const fs::path bad = dir_ / "plain_file" / (std::string("plot") + ext);
    try {
      WritePlot(SampleSpec(), bad);
      ADD_FAILURE() << "no exception for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
  }
}

TEST_F(PlotTest, OtherExtensionThrowsInvalidArgument) {
  EXPECT_THROW(WritePlot(SampleSpec(), dir_ / "plot.jpg"), std::invalid_argument);
  EXPECT_THROW(WritePlot(SampleSpec(), dir_ / "plot"), std::invalid_argument);
  EXPECT_THROW(WritePlot(SampleSpec(), dir_ / "plot.svg.txt"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "plot.jpg"));
}

TEST_F(PlotTest, MisuseThrowsInvalidArgument) {
  PlotSpec spec = SampleSpec();
  spec.series[0].y.pop_back();  // x and y of different length
  EXPECT_THROW(WritePlot(spec, dir_ / "a.svg"), std::invalid_argument);
  spec = SampleSpec();
  spec.width_px = 0;
  EXPECT_THROW(WritePlot(spec, dir_ / "a.png"), std::invalid_argument);
}

// A histogram as the batch draws it (a step outline of counts, 5 % bins) with two marked levels
// outside the data, read back with an independent XML reader (tests/tools/svg_geometry.py).
// Checked against the test's own data: the pixel map of each axis is fitted to the outline's
// points (bin edges and counts given here); the y ticks must land on whole counts (without the
// counts flag the 1-2-5 step for counts up to 3 is 0.5) and each carry a label of one glyph (a
// single digit: no decimal point, no half); each level's dashed line is at the pixel of its
// value; every glyph is on the canvas.
TEST_F(PlotTest, CountsHaveWholeTicksAndLevelsAreMarked) {
  if (!testing::HavePython()) GTEST_SKIP() << "no /usr/bin/python3";
  const std::vector<double> edges{40, 45, 50, 55};
  const std::vector<double> counts{1, 3, 2};
  PlotSeries s{"parts", {edges.front()}, {0.0}};
  for (std::size_t b = 0; b < counts.size(); ++b) {
    s.x.insert(s.x.end(), {edges[b], edges[b + 1]});
    s.y.insert(s.y.end(), {counts[b], counts[b]});
  }
  s.x.push_back(edges.back());
  s.y.push_back(0.0);
  PlotSpec spec;
  spec.title = "histogram";
  spec.x_label = "vacuum needed, % of p_atm";
  spec.y_label = "parts";
  spec.series = {s};
  spec.y_counts = true;
  spec.x_markers = {{60.0, "vacuum.level 60 %"}, {80.0, "vacuum.max 80 %"}};
  const fs::path file = dir_ / "histogram.svg";
  WritePlot(spec, file);
  std::string why;
  const auto g = testing::ReadSvgGeometry(file, &why);
  ASSERT_TRUE(g) << why;

  // The outline: the one subpath with the series' points, in order.
  std::vector<std::array<double, 2>> outline;
  for (const auto& p : g->paths)
    for (const auto& sp : p.at("subpaths"))
      if (sp.size() == s.x.size()) outline = sp.get<std::vector<std::array<double, 2>>>();
  ASSERT_EQ(outline.size(), s.x.size());
  // px = o + k v on each axis, from the first and the highest point (checked on all below).
  const double kx = (outline.back()[0] - outline.front()[0]) / (s.x.back() - s.x.front());
  const double ox = outline.front()[0] - kx * s.x.front();
  const double ky = (outline[3][1] - outline[0][1]) / (s.y[3] - s.y[0]);
  const double oy = outline[0][1];
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    EXPECT_NEAR(outline[i][0], ox + kx * s.x[i], 0.01) << i;
    EXPECT_NEAR(outline[i][1], oy + ky * s.y[i], 0.01) << i;
  }

  // The frame: the largest closed four-corner subpath; the y ticks are the horizontal segments
  // of the same path that end on its left side.
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, area = 0;
  const nlohmann::json* frame_path = nullptr;
  for (const auto& p : g->paths) {
    const auto& sps = p.at("subpaths");
    for (std::size_t k = 0; k < sps.size(); ++k) {
      if (!p.at("closed")[k].get<bool>() || sps[k].size() < 4) continue;
      const auto pts = sps[k].get<std::vector<std::array<double, 2>>>();
      double a0 = 1e300, b0 = 1e300, a1 = -1e300, b1 = -1e300;
      for (const auto& q : pts) {
        a0 = std::min(a0, q[0]);
        b0 = std::min(b0, q[1]);
        a1 = std::max(a1, q[0]);
        b1 = std::max(b1, q[1]);
      }
      if ((a1 - a0) * (b1 - b0) > area) {
        area = (a1 - a0) * (b1 - b0);
        x0 = a0, y0 = b0, x1 = a1, y1 = b1;
        frame_path = &p;
      }
    }
  }
  ASSERT_NE(frame_path, nullptr);
  std::vector<double> tick_y;
  for (const auto& sp : frame_path->at("subpaths")) {
    const auto pts = sp.get<std::vector<std::array<double, 2>>>();
    if (pts.size() == 2 && pts[0][1] == pts[1][1] && std::max(pts[0][0], pts[1][0]) == x0)
      tick_y.push_back(pts[0][1]);
  }
  ASSERT_GE(tick_y.size(), 3u);
  for (const double y : tick_y) {
    // Ticks sit on pixel centres (floor + 1/2), so within half a pixel of their value's pixel,
    // and cairo writes the outline's points to 1/256 px: 0.51 px in all, while a half count is
    // 0.5 / |ky| counts, ~50 px here.
    const double v = (y - oy) / ky;
    EXPECT_NEAR(v, std::round(v), 0.51 / std::abs(ky)) << "tick at y = " << y << " px";
  }
  // One glyph per tick in the column right of the y axis' name: single-digit counts.
  int label_glyphs = 0;
  for (const auto& b : g->glyphs)
    if (b.x1 <= x0 && b.x1 > x0 - 15 && b.y0 > y0 - 10 && b.y1 < y1 + 10) ++label_glyphs;
  EXPECT_EQ(label_glyphs, static_cast<int>(tick_y.size()));

  // The levels: dashed vertical lines across the frame, at their values' pixels.
  for (const PlotMarker& m : spec.x_markers) {
    int found = 0;
    for (const auto& p : g->paths) {
      if (!p.at("style").contains("stroke-dasharray")) continue;
      for (const auto& sp : p.at("subpaths")) {
        const auto pts = sp.get<std::vector<std::array<double, 2>>>();
        if (pts.size() == 2 && pts[0][0] == pts[1][0] &&
            std::abs(pts[0][0] - (ox + kx * m.x)) < 0.02 &&
            std::abs(std::min(pts[0][1], pts[1][1]) - y0) < 1.0 &&
            std::abs(std::max(pts[0][1], pts[1][1]) - y1) < 1.0)
          ++found;
      }
    }
    EXPECT_EQ(found, 1) << m.label << " at px " << ox + kx * m.x;
    EXPECT_LT(ox + kx * m.x, x1) << m.label << ": inside the frame";
  }
  for (const auto& b : g->glyphs) {
    EXPECT_GE(b.x0, 0.0);
    EXPECT_GE(b.y0, 0.0);
    EXPECT_LE(b.x1, g->width);
    EXPECT_LE(b.y1, g->height);
  }
}

TEST_F(PlotTest, DegenerateDataDoesNotCrash) {
  auto one = [](std::vector<double> x, std::vector<double> y) {
    PlotSpec spec;
    spec.title = "degenerate";
    spec.x_label = "x";
    spec.y_label = "y";
    spec.series.push_back({"s", std::move(x), std::move(y)});
    return spec;
  };
  std::vector<PlotSpec> specs = {
      PlotSpec{},                                   // nothing at all
      one({}, {}),                                  // an empty series
      one({3.0}, {7.0}),                            // a single point
      one({0, 1, 2, 3}, {5, 5, 5, 5}),              // constant y
      one({2, 2, 2}, {1, 2, 3}),                    // constant x
      one({0, 0}, {0, 0}),                          // everything zero
      one({0, 1, 2}, {kNaN, kInf, -kInf}),          // no finite point
      one({0, 1, 2, 3, 4}, {1, kNaN, 2, kNaN, 3}),  // isolated points only
      one({0, 1}, {-1e308, 1e308}),                 // a span that overflows a double
      one({0, 1}, {1.0, 1.0 + 1e-15}),              // a span below label resolution
      one({0, 1, 2}, {1e-300, 2e-300, 3e-300}),     // tiny values
      one({kNaN, 1, kInf}, {1, 2, 3}),              // non-finite x
  };
  PlotSpec tiny = SampleSpec();
  tiny.width_px = 1;
  tiny.height_px = 1;
  specs.push_back(tiny);
  PlotSpec narrow = SampleSpec();
  narrow.width_px = 60;
  narrow.height_px = 900;
  specs.push_back(narrow);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const fs::path svg = dir_ / ("d" + std::to_string(i) + ".svg");
    const fs::path png = dir_ / ("d" + std::to_string(i) + ".png");
    EXPECT_NO_THROW(WritePlot(specs[i], svg)) << "case " << i;
    EXPECT_NO_THROW(WritePlot(specs[i], png)) << "case " << i;
    EXPECT_TRUE(IsSvg(svg)) << "case " << i;
    EXPECT_TRUE(IsPng(png)) << "case " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Sweep output.

/// sweep.csv as rows of cells keyed by the header (no quoted cells occur in these tests).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t Column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

Csv ReadCsv(const fs::path& file) {
  Csv csv;
  std::istringstream in(ReadAll(file));
  std::string line;
  if (std::getline(in, line)) csv.header = SplitCells(line);
  while (std::getline(in, line)) csv.rows.push_back(SplitCells(line));
  return csv;
}

double Parse(const std::string& cell) {
  if (cell == "inf") return kInf;
  double v = kNaN;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  EXPECT_TRUE(res.ec == std::errc() && res.ptr == cell.data() + cell.size()) << cell;
  return v;
}

const std::vector<std::string> kPlotFiles = {"vl_min.svg",   "vl_min.png", "pressure.svg",
                                             "pressure.png", "k.svg",      "k.png",
                                             "f_min.svg",    "f_min.png"};

using SweepOutputTest = TempDirTest;

TEST_F(SweepOutputTest, PaperExampleTiltSweep) {
  // The paper's section 3: the tilt from 0 to 90 degrees in 1 degree steps at vl = 0.64.
  const Gripper gripper = PaperExample::MakeGripper();
  Instance instance;
  instance.name = "paper-example";
  instance.p_atm = PaperExample::kPatm;
  instance.g = PaperExample::kG;
  instance.part = PaperExample::Part();
  instance.has_part = true;
  instance.cups = gripper.cups();
  instance.hold.vacuum_level = PaperExample::kVl;
  instance.loads = ExpandSweep("tilt", instance.part, PoseSpec{}, 0, 90, 1, PaperExample::kG);
  std::vector<CaseResult> results;
  for (const auto& load : instance.loads)
    results.push_back(EvaluateCase(gripper, load, instance.hold));
  ASSERT_EQ(results.size(), 91u);

  const fs::path out = dir_ / "new" / "folder";  // created by WriteSweep
  const std::vector<fs::path> written = WriteSweep(instance, results, out);
  EXPECT_EQ(written.size(), 1 + kPlotFiles.size());
  for (const auto& p : written) EXPECT_TRUE(fs::exists(p)) << p;
  for (const auto& f : kPlotFiles) {
    ASSERT_TRUE(fs::exists(out / f)) << f;
    EXPECT_TRUE(f.ends_with(".png") ? IsPng(out / f) : IsSvg(out / f)) << f;
  }

  const Csv csv = ReadCsv(out / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 91u);
  for (const auto& row : csv.rows) EXPECT_EQ(row.size(), csv.header.size());
  EXPECT_EQ(csv.header.size(), 24u + 4u);  // the documented columns and 4 square corners
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(csv.Column("p_corner" + std::to_string(i) + "_cup0"), 24u + i);

  const auto& row90 = csv.rows.back();
  EXPECT_EQ(row90[csv.Column("case")], "tilt@90");
  EXPECT_EQ(row90[csv.Column("group")], "tilt");
  EXPECT_EQ(Parse(row90[csv.Column("parameter")]), 90.0);
  EXPECT_EQ(row90[csv.Column("parameter_name")], "angle");
  EXPECT_EQ(row90[csv.Column("parameter_unit")], "deg");
  EXPECT_EQ(Parse(row90[csv.Column("vl_required")]), results.back().needed.required);
  // Shortest round-trip text: the value read back is the very double the model computed.
  EXPECT_EQ(Parse(row90[csv.Column("vl_min")]), results.back().detachment.vl_min);
  EXPECT_EQ(Parse(row90[csv.Column("f_min")]), results.back().friction.f_min);
  EXPECT_EQ(Parse(row90[csv.Column("x_K")]), results.back().friction.k.x());
  // Paper Table 1 at 90 degrees: p0 = vl p_atm L^2 / (4 L) = 3120 N/m (Fz = 0 there); 0.5 N/m
  // is the rounding of the table.
  EXPECT_NEAR(Parse(row90[csv.Column("p0")]), 3120.0, 0.5);
  EXPECT_EQ(row90[csv.Column("holds")], "true");
  for (const auto& row : csv.rows) EXPECT_EQ(Parse(row[csv.Column("Fx")]), 0.0);
}

TEST_F(SweepOutputTest, UndefinedValuesAreEmptyCellsAndInfIsWritten) {
  // Hand-made results with no load cases in the instance: the x axis is the case index.
  const Gripper gripper = PaperExample::MakeGripper();
  CaseResult ok = EvaluateCase(gripper, PaperExample::Tilt(45), HoldCriteria{});
  ok.name = "given, with \"quotes\"";
  CaseResult lost = ok;
  lost.name = "lost";
  lost.detachment.vl_min = kInf;
  lost.friction.status = FrictionStatus::kLipsUnloaded;
  lost.corners.clear();  // a short corner list gives empty cells, not a crash
  Instance instance;
  instance.name = "hand";
  WriteSweep(instance, {ok, lost}, dir_);

  const std::string text = ReadAll(dir_ / "sweep.csv");
  EXPECT_NE(text.find("\"given, with \"\"quotes\"\"\""), std::string::npos) << text;
  const Csv csv = ReadCsv(dir_ / "sweep.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  const auto& row = csv.rows[1];
  ASSERT_EQ(row.size(), csv.header.size());
  EXPECT_EQ(row[csv.Column("case")], "lost");
  EXPECT_EQ(row[csv.Column("parameter")], "");
  EXPECT_EQ(row[csv.Column("vl_min")], "inf");
  EXPECT_EQ(row[csv.Column("f_min")], "");
  EXPECT_EQ(row[csv.Column("x_K")], "");
  EXPECT_EQ(row[csv.Column("y_K")], "");
  EXPECT_EQ(row[csv.Column("sense")], "");
  EXPECT_EQ(row[csv.Column("holds")], "false");
  EXPECT_EQ(row[csv.Column("p_corner0_cup0")], "");
  for (const auto& f : kPlotFiles) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
}

TEST_F(SweepOutputTest, EmptyResultsWriteHeaderAndEmptyPlots) {
  Instance instance;
  instance.name = "empty";
  const auto written = WriteSweep(instance, {}, dir_);
  EXPECT_EQ(written.size(), 1 + kPlotFiles.size());
  EXPECT_EQ(ReadCsv(dir_ / "sweep.csv").rows.size(), 0u);
}

TEST_F(SweepOutputTest, UnwritableFolderThrowsRuntimeErrorNamingIt) {
  std::ofstream(dir_ / "plain_file") << "x";
  const fs::path bad = dir_ / "plain_file" / "out";
  try {
    WriteSweep(Instance{}, {}, bad);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
