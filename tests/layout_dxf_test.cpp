// layout.dxf against an independent reader: ezdxf (tests/tools/audit_dxf.py), which audits the
// file as CAD programs do, expands each cup's block into world coordinates and reads the
// attributes; the geometry is checked against the inputs in mm and against closed forms. The
// project's ReadDxfFace reads the file back as a face (the round trip).
#include "holdfast/io/layout_dxf.h"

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
#include <utility>
#include <vector>

#include "holdfast/io/dxf_face.h"
#include "python_reader.h"
#include "run_holdfast.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kPi = std::numbers::pi;
constexpr double kMm = 1000.0;
// mm: the writer prints the shortest decimal that reads back as the same double; the m -> mm
// product and back carries a few ulps of 1e3 mm, far below 1e-9 mm.
constexpr double kExact = 1e-9;

// Area of a closed bulge polyline [[x, y, bulge], ...] (mm^2): the shoelace of its chords plus,
// per arc edge of bulge b = tan(theta/4) on a chord c, the circular segment r^2/2 (theta - sin
// theta) with r = c / (2 sin(theta/2)), signed like theta.
double BulgeArea(const json& points) {
  double a = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const json& p = points[i];
    const json& q = points[(i + 1) % points.size()];
    const double px = p[0], py = p[1], qx = q[0], qy = q[1], bulge = p[2];
    a += 0.5 * (px * qy - qx * py);
    if (bulge != 0) {
      const double theta = 4 * std::atan(bulge);
      const double c = std::hypot(qx - px, qy - py);
      const double r = c / (2 * std::sin(theta / 2));
      a += 0.5 * r * r * (theta - std::sin(theta));
    }
  }
  return a;
}

// The entities of `list` on `layer` of type `type`.
std::vector<json> On(const json& list, const std::string& layer, const std::string& type) {
  std::vector<json> out;
  for (const json& e : list) {
    if (e["layer"] == layer && e["type"] == type) {
      out.push_back(e);
    }
  }
  return out;
}

Eigen::Vector2d At(const json& xy) { return {xy[0].get<double>(), xy[1].get<double>()}; }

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

LayoutDrawing TestDrawing(const Face* face) {
  LayoutDrawing d;
  d.face = face;
  d.cups = TestCups();
  d.tags = {{"flat-30", "GEN-FLAT-30"}, {"oval-60x20", "GEN-OVAL-60X20"}, {}};
  d.com = Eigen::Vector2d(0.14, 0.09);
  d.tcp = Eigen::Vector2d(0.15, 0.1);
  return d;
}

class LayoutDxfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("holdfast_layout_dxf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // ezdxf's view of the file (null after a failure).
  static json Audit(const fs::path& file) {
    const auto doc = holdfast_test::RunPythonReader(
        holdfast_test::kSourceDir / "tests/tools/audit_dxf.py", {file.string()});
    return doc ? *doc : json();
  }
  fs::path dir_;
};

#define SKIP_WITHOUT_EZDXF()                                                               \
  if (const std::string why = holdfast_test::MissingPythonModule("ezdxf"); !why.empty()) { \
    GTEST_SKIP() << why;                                                                   \
  }

TEST_F(LayoutDxfTest, CleanInAnAuditAndTheEntitiesMatchTheInputsInMillimetres) {
  SKIP_WITHOUT_EZDXF();
  const Face face = TestFace();
  const LayoutDrawing drawing = TestDrawing(&face);
  const std::vector<Cup>& cups = drawing.cups;
  const fs::path file = dir_ / "layout.dxf";
  WriteLayoutDxf(file, drawing);
  // Nothing but the file itself is left in the folder (no scratch or temporary files).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  const json a = Audit(file);
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(a["version"], "AC1015");
  EXPECT_TRUE(a["errors"].empty()) << a["errors"].dump();
  EXPECT_TRUE(a["fixes"].empty()) << a["fixes"].dump();
  EXPECT_EQ(a["insunits"], 4);

  // The layers, none yellow (2) or cyan (4): unreadable on a white background.
  for (const char* layer : {"FACE", "HOLES", "KEEP_OUT", "ENVELOPE", "LIPS", "FOOTPRINT", "CENTRES",
                            "LABELS", "MARKS"}) {
    ASSERT_TRUE(a["layers"].contains(layer)) << layer;
    const int colour = a["layers"][layer];
    EXPECT_NE(colour, 2) << layer;
    EXPECT_NE(colour, 4) << layer;
  }

  // The face rings, vertex by vertex, straight (bulge 0) and closed.
  const json& entities = a["entities"];
  auto expect_ring = [](const json& p, const Ring& ring) {
    EXPECT_TRUE(p["closed"].get<bool>());
    ASSERT_EQ(p["points"].size(), ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) {
      EXPECT_NEAR(p["points"][i][0].get<double>(), kMm * ring[i].x(), kExact);
      EXPECT_NEAR(p["points"][i][1].get<double>(), kMm * ring[i].y(), kExact);
      EXPECT_EQ(p["points"][i][2].get<double>(), 0.0);
    }
  };
  ASSERT_EQ(On(entities, "FACE", "LWPOLYLINE").size(), 1u);
  expect_ring(On(entities, "FACE", "LWPOLYLINE")[0], face.outer);
  ASSERT_EQ(On(entities, "HOLES", "LWPOLYLINE").size(), 1u);
  expect_ring(On(entities, "HOLES", "LWPOLYLINE")[0], face.holes[0]);
  ASSERT_EQ(On(entities, "KEEP_OUT", "LWPOLYLINE").size(), 1u);
  expect_ring(On(entities, "KEEP_OUT", "LWPOLYLINE")[0], face.keep_outs[0]);
  ASSERT_EQ(On(entities, "ENVELOPE", "LWPOLYLINE").size(), 1u);
  expect_ring(On(entities, "ENVELOPE", "LWPOLYLINE")[0], face.envelope);

  // One block per cup, inserted at its reference point; ezdxf's virtual entities are the
  // block's entities in world coordinates.
  const json& inserts = a["inserts"];
  ASSERT_EQ(inserts.size(), 3u);
  std::set<std::string> blocks;
  for (std::size_t i = 0; i < 3; ++i) {
    blocks.insert(inserts[i]["block"].get<std::string>());
    EXPECT_LT((At(inserts[i]["insert"]) - kMm * cups[i].lip.center()).norm(), kExact);
  }
  EXPECT_EQ(blocks.size(), 3u);

  // The circle lip and its footprint: CIRCLEs with the lip's centre and radius (+ rim).
  const json& round = inserts[0]["entities"];
  ASSERT_EQ(On(round, "LIPS", "CIRCLE").size(), 1u);
  ASSERT_EQ(On(round, "FOOTPRINT", "CIRCLE").size(), 1u);
  const json lip_circle = On(round, "LIPS", "CIRCLE")[0];
  const json footprint_circle = On(round, "FOOTPRINT", "CIRCLE")[0];
  EXPECT_LT((At(lip_circle["center"]) - Eigen::Vector2d(50, 50)).norm(), kExact);
  EXPECT_NEAR(lip_circle["radius"].get<double>(), 15.0, kExact);
  EXPECT_LT((At(footprint_circle["center"]) - Eigen::Vector2d(50, 50)).norm(), kExact);
  EXPECT_NEAR(footprint_circle["radius"].get<double>(), 19.0, kExact);

  // The oval and the polygon: one vertex per piece at its start, bulge tan(sweep/4) on arcs.
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    const Lip& lip = cups[1 + k].lip;
    const auto lips = On(inserts[1 + k]["entities"], "LIPS", "LWPOLYLINE");
    ASSERT_EQ(lips.size(), 1u);
    const json& p = lips[0];
    EXPECT_TRUE(p["closed"].get<bool>());
    ASSERT_EQ(p["points"].size(), lip.pieces().size());
    for (std::size_t i = 0; i < lip.pieces().size(); ++i) {
      const LipPiece& piece = lip.pieces()[i];
      EXPECT_LT((At(p["points"][i]) - kMm * piece.start).norm(), kExact);
      EXPECT_NEAR(p["points"][i][2].get<double>(),
                  piece.kind == LipPiece::Kind::kArc ? std::tan(piece.sweep / 4) : 0.0, 1e-15);
    }
    // The bulge polyline encloses the lip's area (Lip::Area, Green's theorem on the pieces).
    EXPECT_NEAR(BulgeArea(p["points"]), kMm * kMm * lip.Area(), 1e-9 * kMm * kMm * lip.Area());
  }

  // The oval's footprint: the lip grown by the rim, tangent-continuous like the lip (same vertex
  // count), its area by Steiner's formula for a convex region: A + P rim + pi rim^2.
  const auto footprints = On(inserts[1]["entities"], "FOOTPRINT", "LWPOLYLINE");
  ASSERT_EQ(footprints.size(), 1u);
  EXPECT_TRUE(On(inserts[2]["entities"], "FOOTPRINT", "LWPOLYLINE").empty());  // no rim
  const Lip& oval = cups[1].lip;
  const double rim = cups[1].rim;
  EXPECT_EQ(footprints[0]["points"].size(), oval.pieces().size());
  const double steiner = oval.Area() + oval.Length() * rim + kPi * rim * rim;
  EXPECT_NEAR(BulgeArea(footprints[0]["points"]), kMm * kMm * steiner, 1e-9 * kMm * kMm * steiner);
  // Every footprint vertex is at distance rim from the lip's polyline vertex it comes from.
  for (std::size_t i = 0; i < oval.pieces().size(); ++i) {
    EXPECT_NEAR((At(footprints[0]["points"][i]) - kMm * oval.pieces()[i].start).norm(), kMm * rim,
                kExact);
  }

  // A cross of two LINEs at each cup centre.
  for (std::size_t i = 0; i < 3; ++i) {
    const auto lines = On(inserts[i]["entities"], "CENTRES", "LINE");
    ASSERT_EQ(lines.size(), 2u) << i;
    for (const json& l : lines) {
      const Eigen::Vector2d mid = 0.5 * (At(l["start"]) + At(l["end"]));
      EXPECT_LT((mid - kMm * cups[i].lip.center()).norm(), kExact) << i;
    }
  }

  // The attributes: the name shown beside the footprint (its insertion point beyond the
  // footprint's reach Lip::Radius() + rim from the centre), type, part number and position
  // hidden. Text height: the ISO height not above 1.5 % of the face's 300 mm (4.5 mm): 3.5 mm.
  const char* names[] = {"round", "oval", "cup 2"};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const json& at = inserts[i]["attribs"];
    ASSERT_TRUE(at.contains("NAME"));
    EXPECT_EQ(at["NAME"]["text"], names[i]);
    EXPECT_FALSE(at["NAME"]["invisible"].get<bool>());
    EXPECT_DOUBLE_EQ(at["NAME"]["height"].get<double>(), 3.5);
    EXPECT_GT((At(at["NAME"]["insert"]) - kMm * cups[i].lip.center()).norm(),
              kMm * (cups[i].lip.Radius() + cups[i].rim));
    EXPECT_EQ(at["TYPE"]["text"], drawing.tags[i].type);
    EXPECT_EQ(at["PART_NO"]["text"], drawing.tags[i].part_number);
    EXPECT_TRUE(at["PART_NO"]["invisible"].get<bool>());
    EXPECT_EQ(at["X_MM"]["text"], text::Fixed(kMm * cups[i].lip.center().x(), 2));
    EXPECT_EQ(at["Y_MM"]["text"], text::Fixed(kMm * cups[i].lip.center().y(), 2));
  }

  // The marks: the datum at the origin, the COM and the TCP where given, each named.
  std::set<std::string> marks;
  for (const json& t : On(entities, "MARKS", "TEXT")) {
    marks.insert(t["text"].get<std::string>());
  }
  EXPECT_EQ(marks, (std::set<std::string>{"DATUM", "COM", "TCP"}));
  const auto circles = On(entities, "MARKS", "CIRCLE");
  ASSERT_EQ(circles.size(), 3u);
  EXPECT_LT(At(circles[0]["center"]).norm(), kExact);
  EXPECT_LT((At(circles[1]["center"]) - kMm * *drawing.com).norm(), kExact);
  EXPECT_LT((At(circles[2]["center"]) - kMm * *drawing.tcp).norm(), kExact);

  // The header's extents hold every curve (the envelope's corner at (-10, -10) mm, the
  // keep-out's at (320, 220) mm) and are ezdxf's own extents of the drawing to within the
  // width of a label (20 characters of 3.5 mm).
  const Eigen::Vector2d lo = At(a["extmin"]), hi = At(a["extmax"]);
  EXPECT_LE(lo.x(), -10.0 + kExact);
  EXPECT_LE(lo.y(), -10.0 + kExact);
  EXPECT_GE(hi.x(), 320.0 - kExact);
  EXPECT_GE(hi.y(), 220.0 - kExact);
  const json& ext = a["computed_extents"];
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_NEAR(lo[axis], ext[0][axis].get<double>(), 20 * 3.5);
    EXPECT_NEAR(hi[axis], ext[1][axis].get<double>(), 20 * 3.5);
  }
}

TEST_F(LayoutDxfTest, TheFaceReadsBackAsTheSameFaceWithNoOptions) {
  // ReadDxfFace on layout.dxf as it is: the FACE, HOLES, KEEP_OUT and ENVELOPE layers are
  // recognised, the cups, labels and marks are not read, and nothing is warned about. The rings
  // are straight polylines, so the face comes back exactly (no chord tolerance is spent), in
  // metres from $INSUNITS = 4.
  const Face face = TestFace();
  const fs::path file = dir_ / "layout.dxf";
  WriteLayoutDxf(file, TestDrawing(&face));
  const DxfFace read = ReadDxfFace(file);
  EXPECT_TRUE(read.layout_layers);
  EXPECT_TRUE(read.warnings.empty()) << read.warnings.front();
  EXPECT_DOUBLE_EQ(read.scale, 0.001);
  EXPECT_EQ(read.scale_from, "$INSUNITS = 4 (mm)");
  // The same ring: the same vertices in the same order, perhaps from another first vertex.
  auto expect_same = [](const Ring& got, const Ring& want) {
    ASSERT_EQ(got.size(), want.size());
    std::size_t shift = 0;
    while (shift < got.size() && (got[shift] - want[0]).norm() > 1e-15) {
      ++shift;
    }
    ASSERT_LT(shift, got.size()) << "the first vertex is not in the ring read back";
    for (std::size_t i = 0; i < want.size(); ++i) {
      EXPECT_LT((got[(i + shift) % got.size()] - want[i]).norm(), 1e-15) << i;
    }
  };
  expect_same(read.face.outer, face.outer);
  ASSERT_EQ(read.face.holes.size(), 1u);
  expect_same(read.face.holes[0], face.holes[0]);
  ASSERT_EQ(read.face.keep_outs.size(), 1u);
  expect_same(read.face.keep_outs[0], face.keep_outs[0]);
  expect_same(read.face.envelope, face.envelope);
}

TEST_F(LayoutDxfTest, RoundHolesAndArcsAreCirclesAndBulgesAndReadBackTheSame) {
  SKIP_WITHOUT_EZDXF();
  // A 200 x 100 mm plate with corners rounded to 10 mm (LWPOLYLINE bulges) and a round hole of
  // radius 15 mm at (60, 50) mm (CIRCLE). ReadDxfFace keeps the curves beside its polygons; the
  // writer draws the curves: a CIRCLE for the hole, bulges for the corners. Read back, the face
  // is the same polygons. Areas against the closed form 200 x 100 - (4 - pi) 10^2 - pi 15^2.
  const DxfFace drawn =
      ReadDxfFace(holdfast_test::kSourceDir / "tests/dxf/rounded_plate_round_hole.dxf");
  ASSERT_TRUE(drawn.face.outer_curve.has_value());
  ASSERT_EQ(drawn.face.hole_curves.size(), 1u);
  ASSERT_TRUE(drawn.face.hole_curves[0].has_value());
  const double exact = 200.0 * 100.0 - (4.0 - kPi) * 100.0 - kPi * 225.0;  // mm^2
  // Polygons within the chord tolerance (0.01 mm) of the arcs, on the material side: the area
  // is below the exact one by at most 0.01 mm times the arcs' length.
  const double arcs = 2 * kPi * 10.0 + 2 * kPi * 15.0;
  EXPECT_LE(Area(drawn.face) * 1e6, exact);
  EXPECT_GE(Area(drawn.face) * 1e6, exact - 0.01 * arcs);

  const fs::path file = dir_ / "layout.dxf";
  LayoutDrawing d;
  d.face = &drawn.face;
  WriteLayoutDxf(file, d);
  const json a = Audit(file);
  ASSERT_FALSE(a.is_null());
  EXPECT_TRUE(a["fixes"].empty()) << a["fixes"].dump();
  const auto holes = On(a["entities"], "HOLES", "CIRCLE");
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_LT((At(holes[0]["center"]) - Eigen::Vector2d(60, 50)).norm(), kExact);
  EXPECT_NEAR(holes[0]["radius"].get<double>(), 15.0, kExact);
  const auto outline = On(a["entities"], "FACE", "LWPOLYLINE");
  ASSERT_EQ(outline.size(), 1u);
  EXPECT_NEAR(std::abs(BulgeArea(outline[0]["points"])), 200.0 * 100.0 - (4.0 - kPi) * 100.0, 1e-9);

  const DxfFace back = ReadDxfFace(file);
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  ASSERT_EQ(back.face.holes.size(), 1u);
  EXPECT_EQ(back.face.outer.size(), drawn.face.outer.size());
  EXPECT_EQ(back.face.holes[0].size(), drawn.face.holes[0].size());
  EXPECT_NEAR(Area(back.face), Area(drawn.face), 1e-12 * Area(drawn.face));
}

TEST_F(LayoutDxfTest, AConcaveCornerOfTheFootprintIsTheOffsetEdgesIntersection) {
  SKIP_WITHOUT_EZDXF();
  // An L-shaped polygon (40 x 30 mm, arms 10 mm) with a 3 mm rim: five convex corners get a
  // quarter arc of radius rim, the reflex corner the meeting point of the two offset edges. The
  // area of the Minkowski sum in closed form: A + P rim + (5 pi/4) rim^2 (the corner arcs) -
  // rim^2 tan(45 deg) (the square where the two strips of the reflex corner overlap).
  const double rim = 0.003;
  LayoutDrawing d;
  d.cups.emplace_back(
      Lip::Polygon({{0, 0}, {0.04, 0}, {0.04, 0.01}, {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}},
                   {0.1, 0.1}, 0.7),
      1.0, "L");
  d.cups.back().rim = rim;
  const fs::path file = dir_ / "l.dxf";
  WriteLayoutDxf(file, d);
  const json a = Audit(file);
  ASSERT_FALSE(a.is_null());
  ASSERT_EQ(a["inserts"].size(), 1u);
  const auto footprints = On(a["inserts"][0]["entities"], "FOOTPRINT", "LWPOLYLINE");
  ASSERT_EQ(footprints.size(), 1u);
  const json& v = footprints[0]["points"];
  ASSERT_EQ(v.size(), 11u);  // 6 offset edges + 5 corner arcs, sharing the reflex point
  int arcs = 0;
  for (const json& p : v) {
    if (p[2].get<double>() != 0) {
      ++arcs;
      EXPECT_NEAR(p[2].get<double>(), std::tan(kPi / 8), 1e-15);
    }
  }
  EXPECT_EQ(arcs, 5);
  const Lip& lip = d.cups[0].lip;
  const double area = lip.Area() + lip.Length() * rim + (1.25 * kPi - 1) * rim * rim;
  EXPECT_NEAR(BulgeArea(v), kMm * kMm * area, 1e-9 * kMm * kMm * area);
  // Every vertex lies at distance rim from the lip, the reflex point too (rim from both of its
  // edges, rim sqrt 2 from the reflex vertex).
  for (const json& p : v) {
    const Eigen::Vector2d x = At(p) / kMm;
    double dist = 1e300;
    for (const LipPiece& piece : lip.pieces()) {
      const Eigen::Vector2d e = piece.end - piece.start;
      const double t = std::clamp((x - piece.start).dot(e) / e.squaredNorm(), 0.0, 1.0);
      dist = std::min(dist, (x - piece.start - t * e).norm());
    }
    EXPECT_NEAR(dist, rim, 1e-12);
  }
}

TEST_F(LayoutDxfTest, TextHeightFollowsThePartSize) {
  // The ISO 3098 height not above 1.5 % of the larger side: 3.5 mm at 300 mm (4.5 mm), 14 mm at
  // 1150 mm (17.25 mm), 1.8 mm (the smallest) at 50 mm (0.75 mm).
  for (const auto& [side, height] : {std::pair{0.3, 3.5}, {1.15, 14.0}, {0.05, 1.8}}) {
    Face face;
    face.outer = Rect(0, 0, side, side / 2);
    LayoutDrawing d;
    d.face = &face;
    d.cups.emplace_back(Lip::Circle(side / 20, {side / 2, side / 4}), 1.0, "c");
    const std::string text = LayoutDxfText(d);
    // The datum mark's TEXT: its height (group 40) comes just before its string (group 1).
    const auto datum = text.find("\n1\nDATUM\n");
    ASSERT_NE(datum, std::string::npos);
    const auto h = text.rfind("\n40\n", datum);
    ASSERT_NE(h, std::string::npos);
    EXPECT_DOUBLE_EQ(std::stod(text.substr(h + 4, datum - h - 4)), height) << side;
  }
}

TEST_F(LayoutDxfTest, NoFaceAndOverwrite) {
  const fs::path file = dir_ / "layout.dxf";
  { std::ofstream(file) << "old"; }
  LayoutDrawing d;
  d.cups = TestCups();
  WriteLayoutDxf(file, d);
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str().rfind("0\nSECTION\n2\nHEADER\n", 0), 0u);
  EXPECT_EQ(text.str().find("\n8\nFACE\n"), std::string::npos);  // no entity on FACE
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(LayoutDxfTest, AnUnwritablePathThrowsNamingTheFile) {
  const fs::path file = dir_ / "no such folder" / "layout.dxf";
  LayoutDrawing d;
  d.cups = TestCups();
  try {
    WriteLayoutDxf(file, d);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string quoted = std::string(1, '\'') + file.string() + '\'';
    EXPECT_NE(std::string(e.what()).find(quoted), std::string::npos) << e.what();
  }
}

TEST_F(LayoutDxfTest, TheOptimizedLayoutOfABundledInstanceIsCleanAndReadsBack) {
  SKIP_WITHOUT_EZDXF();
  // The real command on the plate with round holes: its layout.dxf passes the audit with no
  // fixes, and read back as a face gives the instance's face (area within rounding).
  const fs::path out = dir_ / "out";
  const auto r = holdfast_test::RunHoldfast(
      {"optimize", (holdfast_test::kSourceDir / "instances/plate_with_holes.json").string(),
       "--out", out.string(), "--seed", "1"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const json a = Audit(out / "layout.dxf");
  ASSERT_FALSE(a.is_null());
  EXPECT_TRUE(a["errors"].empty()) << a["errors"].dump();
  EXPECT_TRUE(a["fixes"].empty()) << a["fixes"].dump();
  // Each cup's block names its catalogue type and that entry's part number (cups.json, read
  // here with nlohmann), and its position from the datum is layout.json's centre.
  std::ifstream catalogue(holdfast_test::kSourceDir / "instances/catalog/cups.json");
  std::map<std::string, std::string> part_numbers;
  const json catalogue_doc = json::parse(catalogue);
  for (const json& e : catalogue_doc["cups"]) {
    part_numbers[e["id"].get<std::string>()] = e["part_number"].get<std::string>();
  }
  std::ifstream layout_file(out / "layout.json");
  const json layout = json::parse(layout_file);
  ASSERT_EQ(a["inserts"].size(), layout["cups"].size());
  for (std::size_t i = 0; i < layout["cups"].size(); ++i) {
    const json& cup = layout["cups"][i];
    const json& at = a["inserts"][i]["attribs"];
    ASSERT_TRUE(cup.contains("catalog"));
    EXPECT_EQ(at["TYPE"]["text"], cup["catalog"]);
    EXPECT_EQ(at["PART_NO"]["text"], part_numbers.at(cup["catalog"].get<std::string>()));
    EXPECT_EQ(at["NAME"]["text"], cup["name"]);
    // layout.json is in the instance's mm.
    EXPECT_LT((At(a["inserts"][i]["insert"]) - At(cup["center"])).norm(), 1e-9);
  }
  const DxfFace back = ReadDxfFace(out / "layout.dxf");
  EXPECT_TRUE(back.warnings.empty()) << back.warnings.front();
  EXPECT_TRUE(back.layout_layers);
  EXPECT_EQ(back.face.holes.size(), 2u);
  EXPECT_EQ(back.face.keep_outs.size(), 1u);
}

TEST_F(LayoutDxfTest, LibreCadOpensAndPrintsTheLayout) {
  if (!fs::exists("/usr/bin/librecad")) {
    GTEST_SKIP() << "librecad is not installed (scripts/setup.sh installs it)";
  }
  // A second CAD reader, LibreCAD (libdxfrw): its console printer opens layout.dxf and prints
  // it to PDF. It hangs on a file it cannot read (the script's timeout then says so). What it
  // drew: the face, two holes, the keep-out, four cups with footprint and centre cross and
  // the marks, each at least one path operator: at least 4 + 4 x 4 + 2 x 3 of them.
  const fs::path out = dir_ / "out";
  const auto r = holdfast_test::RunHoldfast(
      {"optimize", (holdfast_test::kSourceDir / "instances/plate_with_holes.json").string(),
       "--out", out.string(), "--seed", "1"});
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  const auto printed =
      holdfast_test::RunPythonReader(holdfast_test::kSourceDir / "tests/tools/librecad_print.py",
                                     {(out / "layout.dxf").string(), dir_.string()});
  ASSERT_TRUE(printed.has_value());
  EXPECT_TRUE((*printed)["finished"].get<bool>()) << printed->dump();
  EXPECT_GT((*printed)["pdf_bytes"].get<int>(), 0);
  EXPECT_GE((*printed)["path_operators"].get<int>(), 4 + 4 * 4 + 2 * 3);
}

TEST_F(LayoutDxfTest, TheBundledDrawingsAreCleanInAnAudit) {
  SKIP_WITHOUT_EZDXF();
  // Every DXF under instances/ (the part library's faces, written by its generate.py): ezdxf
  // reads it strictly, finds no error and fixes nothing, and its units are mm.
  int files = 0;
  for (const auto& entry :
       fs::recursive_directory_iterator(holdfast_test::kSourceDir / "instances")) {
    if (entry.path().extension() != ".dxf") {
      continue;
    }
    SCOPED_TRACE(entry.path().string());
    ++files;
    const json a = Audit(entry.path());
    ASSERT_FALSE(a.is_null());
    EXPECT_TRUE(a["errors"].empty()) << a["errors"].dump();
    EXPECT_TRUE(a["fixes"].empty()) << a["fixes"].dump();
    EXPECT_EQ(a["insunits"], 4);
  }
  EXPECT_GE(files, 14);
}

}  // namespace
}  // namespace holdfast
