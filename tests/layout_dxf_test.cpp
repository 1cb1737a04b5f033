// layout.dxf against an independent reader: dxflib's own parser (DL_Dxf::in) with a recorder
// written here, checked against the inputs in mm; and the project's ReadDxfFace on the
// FACE and HOLES layers, checked against Area(face).
#include "holdfast/io/layout_dxf.h"

#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "holdfast/io/dxf_face.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1000.0;
// mm: the writer prints 16 decimals (dxflib's DL_WriterA), coordinates are below 1e3 mm, so
// the printed numbers carry about 1e-13 mm of rounding; 1e-9 mm leaves room for the m -> mm
// product.
constexpr double kExact = 1e-9;

struct PolylineRecord {
  std::string layer;
  int flags = 0;
  std::vector<DL_VertexData> vertices;
};

// Records every entity with its layer.
class Recorder : public DL_CreationAdapter {
 public:
  void addLayer(const DL_LayerData& d) override { layers.insert(d.name); }
  void addCircle(const DL_CircleData& d) override { circles.emplace_back(Layer(), d); }
  void addLine(const DL_LineData& d) override { lines.emplace_back(Layer(), d); }
  void addText(const DL_TextData& d) override { texts.emplace_back(Layer(), d); }
  void addPolyline(const DL_PolylineData& d) override {
    polylines.push_back({Layer(), d.flags, {}});
  }
  void addVertex(const DL_VertexData& d) override {
    ASSERT_FALSE(polylines.empty());
    polylines.back().vertices.push_back(d);
  }
  void addComment(const std::string&) override {}

  std::vector<const PolylineRecord*> PolylinesOn(const std::string& layer) const {
    std::vector<const PolylineRecord*> out;
    for (const auto& p : polylines)
      if (p.layer == layer) out.push_back(&p);
    return out;
  }

  std::set<std::string> layers;
  std::vector<std::pair<std::string, DL_CircleData>> circles;
  std::vector<std::pair<std::string, DL_LineData>> lines;
  std::vector<std::pair<std::string, DL_TextData>> texts;
  std::vector<PolylineRecord> polylines;

 private:
  std::string Layer() { return getAttributes().getLayer(); }
};

// Area of a closed bulge polyline (mm^2): the shoelace of its chords plus, per arc edge of
// bulge b = tan(theta/4) on a chord c, the circular segment r^2/2 (theta - sin theta) with
// r = c / (2 sin(theta/2)), signed like theta (positive bulges bow to the right of the chord,
// outside a counter-clockwise ring).
double BulgeArea(const std::vector<DL_VertexData>& v) {
  double a = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const DL_VertexData& p = v[i];
    const DL_VertexData& q = v[(i + 1) % v.size()];
    a += 0.5 * (p.x * q.y - q.x * p.y);
    if (p.bulge != 0) {
      const double theta = 4 * std::atan(p.bulge);
      const double c = std::hypot(q.x - p.x, q.y - p.y);
      const double r = c / (2 * std::sin(theta / 2));
      a += 0.5 * r * r * (theta - std::sin(theta));
    }
  }
  return a;
}

Ring Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Face TestFace() {
  Face face;
  face.outer = Rect(0, 0, 0.3, 0.2);  // 300 x 200 mm
  Ring hole;                          // a 48-gon of radius 20 mm about (150, 100) mm, clockwise
  for (int k = 0; k < 48; ++k) {
    const double t = -2 * kPi * k / 48;
    hole.emplace_back(0.15 + 0.02 * std::cos(t), 0.1 + 0.02 * std::sin(t));
  }
  face.holes.push_back(hole);
  face.keep_outs.push_back(Rect(0.25, 0.15, 0.32, 0.22));  // crosses the outline's corner
  face.envelope = Rect(-0.01, -0.01, 0.28, 0.21);          // the gripper's tool plate
  return face;
}

std::vector<Cup> TestCups() {
  std::vector<Cup> cups;
  cups.emplace_back(Lip::Circle(0.015, {0.05, 0.05}), 1.0, "round");
  cups.back().rim = 0.004;
  cups.emplace_back(Lip::RoundedRectangle({0.06, 0.02}, 0.01, {0.07, 0.15}, 0.3), 1.0, "oval");
  cups.back().rim = 0.003;
  cups.emplace_back(
      Lip::Polygon({{-0.02, -0.01}, {0.02, -0.012}, {0.025, 0.01}, {0.0, 0.02}, {-0.02, 0.01}},
                   {0.23, 0.06}, -0.4),
      1.0, "");  // unnamed: labelled by its index
  return cups;
}

class LayoutDxfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("holdfast_layout_dxf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Recorder Read(const fs::path& file) {
    Recorder r;
    DL_Dxf dxf;
    EXPECT_TRUE(dxf.in(file.string(), &r)) << file;
    return r;
  }
  fs::path dir_;
};

TEST_F(LayoutDxfTest, EntitiesMatchTheInputsInMillimetres) {
  const Face face = TestFace();
  const std::vector<Cup> cups = TestCups();
  const fs::path file = dir_ / "layout.dxf";
  WriteLayoutDxf(file, &face, cups);
  // Nothing but the file itself is left in the folder (no scratch or temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("$INSUNITS\n 70\n4\n"), std::string::npos);
  }
  const Recorder r = Read(file);

  for (const char* layer :
       {"FACE", "HOLES", "KEEP_OUT", "ENVELOPE", "LIPS", "FOOTPRINT", "CENTRES", "LABELS"})
    EXPECT_TRUE(r.layers.count(layer)) << layer;

  // The face rings, vertex by vertex, straight (bulge 0) and closed (flag 1).
  auto expect_ring = [](const PolylineRecord& p, const Ring& ring) {
    EXPECT_EQ(p.flags & 1, 1);
    ASSERT_EQ(p.vertices.size(), ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_NEAR(p.vertices[i].x, kMm * ring[i].x(), kExact);
      EXPECT_NEAR(p.vertices[i].y, kMm * ring[i].y(), kExact);
      EXPECT_EQ(p.vertices[i].bulge, 0.0);
    }
  };
  ASSERT_EQ(r.PolylinesOn("FACE").size(), 1u);
  expect_ring(*r.PolylinesOn("FACE")[0], face.outer);
  ASSERT_EQ(r.PolylinesOn("HOLES").size(), 1u);
  expect_ring(*r.PolylinesOn("HOLES")[0], face.holes[0]);
  ASSERT_EQ(r.PolylinesOn("KEEP_OUT").size(), 1u);
  expect_ring(*r.PolylinesOn("KEEP_OUT")[0], face.keep_outs[0]);
  ASSERT_EQ(r.PolylinesOn("ENVELOPE").size(), 1u);
  expect_ring(*r.PolylinesOn("ENVELOPE")[0], face.envelope);

  // The circle lip and its footprint: CIRCLEs with the lip's centre and radius (+ rim).
  std::vector<DL_CircleData> lip_circles, footprint_circles;
  for (const auto& [layer, c] : r.circles) {
    if (layer == "LIPS") lip_circles.push_back(c);
    if (layer == "FOOTPRINT") footprint_circles.push_back(c);
  }
  ASSERT_EQ(lip_circles.size(), 1u);
  ASSERT_EQ(footprint_circles.size(), 1u);
  EXPECT_NEAR(lip_circles[0].cx, 50.0, kExact);
  EXPECT_NEAR(lip_circles[0].cy, 50.0, kExact);
  EXPECT_NEAR(lip_circles[0].radius, 15.0, kExact);
  EXPECT_NEAR(footprint_circles[0].cx, 50.0, kExact);
  EXPECT_NEAR(footprint_circles[0].cy, 50.0, kExact);
  EXPECT_NEAR(footprint_circles[0].radius, 19.0, kExact);

  // The oval and the polygon: one vertex per piece at its start, bulge tan(sweep/4) on arcs.
  const auto lips = r.PolylinesOn("LIPS");
  ASSERT_EQ(lips.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    const Lip& lip = cups[1 + k].lip;
    const PolylineRecord& p = *lips[k];
    EXPECT_EQ(p.flags & 1, 1);
    ASSERT_EQ(p.vertices.size(), lip.pieces().size());
    for (std::size_t i = 0; i < lip.pieces().size(); ++i) {
      const LipPiece& piece = lip.pieces()[i];
      EXPECT_NEAR(p.vertices[i].x, kMm * piece.start.x(), kExact);
      EXPECT_NEAR(p.vertices[i].y, kMm * piece.start.y(), kExact);
      EXPECT_NEAR(p.vertices[i].bulge,
                  piece.kind == LipPiece::Kind::kArc ? std::tan(piece.sweep / 4) : 0.0, 1e-15);
    }
    // The bulge polyline encloses the lip's area (Lip::Area, Green's theorem on the pieces).
    EXPECT_NEAR(BulgeArea(p.vertices), kMm * kMm * lip.Area(), 1e-9 * kMm * kMm * lip.Area());
  }
  // The oval (2 segments, 4 quarter arcs) has 4 bulges of tan(pi/8).
  int arcs = 0;
  for (const auto& v : lips[0]->vertices)
    if (v.bulge != 0) {
      ++arcs;
      EXPECT_NEAR(v.bulge, std::tan(kPi / 8), 1e-15);
    }
  EXPECT_EQ(arcs, 4);

  // The oval's footprint: the lip grown by the rim, tangent-continuous like the lip (same vertex
  // count), its area by Steiner's formula for a convex region: A + P rim + pi rim^2.
  const auto footprints = r.PolylinesOn("FOOTPRINT");
  ASSERT_EQ(footprints.size(), 1u);  // the polygon has no rim
  const Lip& oval = cups[1].lip;
  const double rim = cups[1].rim;
  EXPECT_EQ(footprints[0]->vertices.size(), oval.pieces().size());
  const double steiner = oval.Area() + oval.Length() * rim + kPi * rim * rim;
  EXPECT_NEAR(BulgeArea(footprints[0]->vertices), kMm * kMm * steiner, 1e-9 * kMm * kMm * steiner);
  // Every footprint vertex is at distance rim from the lip's polyline vertex it comes from.
  for (std::size_t i = 0; i < oval.pieces().size(); ++i) {
    const Eigen::Vector2d v(footprints[0]->vertices[i].x, footprints[0]->vertices[i].y);
    EXPECT_NEAR((v - kMm * oval.pieces()[i].start).norm(), kMm * rim, kExact);
  }

  // A cross of two LINEs per cup centre, and one label per cup at its centre.
  std::map<int, int> lines_per_cup;
  for (const auto& [layer, l] : r.lines) {
    ASSERT_EQ(layer, "CENTRES");
    const Eigen::Vector2d mid(0.5 * (l.x1 + l.x2), 0.5 * (l.y1 + l.y2));
    for (int i = 0; i < 3; ++i)
      if ((mid - kMm * cups[i].lip.center()).norm() < kExact) ++lines_per_cup[i];
  }
  EXPECT_EQ(r.lines.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(lines_per_cup[i], 2) << i;
  ASSERT_EQ(r.texts.size(), 3u);
  const char* labels[] = {"round", "oval", "cup 2"};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.texts[i].first, "LABELS");
    EXPECT_EQ(r.texts[i].second.text, labels[i]);
    EXPECT_GT(r.texts[i].second.height, 0);
    const Eigen::Vector2d at(r.texts[i].second.ipx, r.texts[i].second.ipy);
    EXPECT_LT((at - kMm * cups[i].lip.center()).norm(), kMm * cups[i].lip.Radius());
  }
}

TEST_F(LayoutDxfTest, TheFaceReadsBackWithReadDxfFace) {
  // The project's reader on FACE and HOLES only: the rings are straight polylines, so the face
  // comes back exactly (no chord tolerance is spent), in metres from $INSUNITS = 4.
  const Face face = TestFace();
  const fs::path file = dir_ / "layout.dxf";
  WriteLayoutDxf(file, &face, TestCups());
  DxfFaceOptions options;
  options.ignored_layer_prefixes = {"KEEP_OUT",  "ENVELOPE", "LIPS",
                                    "FOOTPRINT", "CENTRES",  "LABELS"};
  const DxfFace read = ReadDxfFace(file, options);
  EXPECT_DOUBLE_EQ(read.scale, 0.001);
  EXPECT_EQ(read.scale_from, "$INSUNITS = 4 (mm)");
  EXPECT_EQ(read.loops, 2u);
  ASSERT_EQ(read.face.holes.size(), 1u);
  EXPECT_EQ(read.face.outer.size(), 4u);
  EXPECT_EQ(read.face.holes[0].size(), 48u);
  EXPECT_NEAR(Area(read.face), Area(face), 1e-12 * Area(face));
}

TEST_F(LayoutDxfTest, AConcaveCornerOfTheFootprintIsTheOffsetEdgesIntersection) {
  // An L-shaped polygon (40 x 30 mm, arms 10 mm) with a 3 mm rim: five convex corners get a
  // quarter arc of radius rim, the reflex corner the meeting point of the two offset edges. The
  // area of the Minkowski sum in closed form: A + P rim + (5 pi/4) rim^2 (the corner arcs) -
  // rim^2 tan(45 deg) (the square where the two strips of the reflex corner overlap).
  const double rim = 0.003;
  std::vector<Cup> cups;
  cups.emplace_back(
      Lip::Polygon({{0, 0}, {0.04, 0}, {0.04, 0.01}, {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}},
                   {0.1, 0.1}, 0.7),
      1.0, "L");
  cups.back().rim = rim;
  const fs::path file = dir_ / "l.dxf";
  WriteLayoutDxf(file, nullptr, cups);
  const Recorder r = Read(file);
  const auto footprints = r.PolylinesOn("FOOTPRINT");
  ASSERT_EQ(footprints.size(), 1u);
  const auto& v = footprints[0]->vertices;
  ASSERT_EQ(v.size(), 11u);  // 6 offset edges + 5 corner arcs, sharing the reflex point
  int arcs = 0;
  for (const auto& p : v)
    if (p.bulge != 0) {
      ++arcs;
      EXPECT_NEAR(p.bulge, std::tan(kPi / 8), 1e-15);
    }
  EXPECT_EQ(arcs, 5);
  const Lip& lip = cups[0].lip;
  const double area = lip.Area() + lip.Length() * rim + (1.25 * kPi - 1) * rim * rim;
  EXPECT_NEAR(BulgeArea(v), kMm * kMm * area, 1e-9 * kMm * kMm * area);
  // Every vertex lies at distance rim from the lip, the reflex point too (rim from both of its
  // edges, rim sqrt 2 from the reflex vertex).
  for (const auto& p : v) {
    const Eigen::Vector2d x(p.x / kMm, p.y / kMm);
    double d = 1e300;
    for (const LipPiece& piece : lip.pieces()) {
      const Eigen::Vector2d e = piece.end - piece.start;
      const double t = std::clamp((x - piece.start).dot(e) / e.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (x - piece.start - t * e).norm());
    }
    EXPECT_NEAR(d, rim, 1e-12);
  }
}

TEST_F(LayoutDxfTest, NoFaceAndOverwrite) {
  const fs::path file = dir_ / "layout.dxf";
  { std::ofstream(file) << "old"; }
  WriteLayoutDxf(file, nullptr, TestCups());
  const Recorder r = Read(file);
  EXPECT_TRUE(r.PolylinesOn("FACE").empty());
  EXPECT_EQ(r.texts.size(), 3u);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(LayoutDxfTest, AnUnwritablePathThrowsNamingTheFile) {
  const fs::path file = dir_ / "no such folder" / "layout.dxf";
  try {
    WriteLayoutDxf(file, nullptr, TestCups());
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'" + file.string() + "'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace holdfast
