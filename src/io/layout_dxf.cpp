#include "holdfast/io/layout_dxf.h"

#include <dxflib/dl_dxf.h>
#include <dxflib/dl_writer_ascii.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "holdfast/geometry/footprint_outline.h"
#include "io/atomic_file.h"

namespace holdfast {
namespace {

constexpr double kMm = 1000.0;  // mm per m
const char* const kLayers[] = {"FACE", "HOLES",     "KEEP_OUT", "ENVELOPE",
                               "LIPS", "FOOTPRINT", "CENTRES",  "LABELS"};
const int kColours[] = {7, 1, 6, 4, 5, 3, 2, 2};

// A closed polyline in mm: vertex i starts an edge with bulge[i] (0 straight, tan(sweep/4) arc).
struct Polyline {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> bulges;
  void Add(const Eigen::Vector2d& p_m, double bulge) {
    points.push_back(kMm * p_m);
    bulges.push_back(bulge);
  }
};

bool IsFullCircle(const Lip& lip) {
  return lip.pieces().size() == 1 && lip.pieces()[0].kind == LipPiece::Kind::kArc;
}

Polyline ToPolyline(const CurvedRing& ring) {
  Polyline p;
  for (std::size_t i = 0; i < ring.points.size(); ++i) {
    p.Add(ring.points[i], ring.bulges[i]);
  }
  return p;
}

// Colour, width and line type from the layer (DXF colour 256 is BYLAYER, width -1 too).
DL_Attributes ByLayer(const std::string& layer) {
  return DL_Attributes(layer, 256, -1, "BYLAYER", 1.0);
}

void WriteRing(DL_Dxf& dxf, DL_WriterA& dw, const Polyline& p, const std::string& layer) {
  const DL_Attributes attributes = ByLayer(layer);
  dxf.writePolyline(dw, DL_PolylineData(static_cast<int>(p.points.size()), 0, 0, 1), attributes);
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    dxf.writeVertex(dw, DL_VertexData(p.points[i].x(), p.points[i].y(), 0.0, p.bulges[i]));
  }
  dxf.writePolylineEnd(dw);
}

void WriteRing(DL_Dxf& dxf, DL_WriterA& dw, const Ring& ring, const std::string& layer) {
  Polyline p;
  for (const Eigen::Vector2d& v : ring) {
    p.Add(v, 0.0);
  }
  WriteRing(dxf, dw, p, layer);
}

void WriteCircle(DL_Dxf& dxf, DL_WriterA& dw, const Eigen::Vector2d& c_m, double r_m,
                 const std::string& layer) {
  dxf.writeCircle(dw, DL_CircleData(kMm * c_m.x(), kMm * c_m.y(), 0.0, kMm * r_m), ByLayer(layer));
}

void WriteDrawing(DL_Dxf& dxf, DL_WriterA& dw, const Face* face, const std::vector<Cup>& cups) {
  dxf.writeHeader(dw);
  dw.dxfString(9, "$INSUNITS");
  dw.dxfInt(70, 4);  // millimetres
  dw.dxfString(9, "$MEASUREMENT");
  dw.dxfInt(70, 1);  // metric
  dw.sectionEnd();

  dw.sectionTables();
  dxf.writeVPort(dw);
  dw.tableLinetypes(3);
  dxf.writeLinetype(dw, DL_LinetypeData("BYBLOCK", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("BYLAYER", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("CONTINUOUS", "Continuous", 0, 0, 0.0));
  dw.tableEnd();
  constexpr int kLayerCount = static_cast<int>(std::size(kLayers));
  dw.tableLayers(kLayerCount + 1);
  dxf.writeLayer(dw, DL_LayerData("0", 0), DL_Attributes("", 7, -3, "CONTINUOUS", 1.0));
  for (int i = 0; i < kLayerCount; ++i) {
    dxf.writeLayer(dw, DL_LayerData(kLayers[i], 0),
                   DL_Attributes("", kColours[i], -3, "CONTINUOUS", 1.0));
  }
  dw.tableEnd();
  dw.tableStyle(1);
  dxf.writeStyle(dw, DL_StyleData("standard", 0, 0.0, 1.0, 0.0, 0, 2.5, "txt", ""));
  dw.tableEnd();
  dxf.writeView(dw);
  dxf.writeUcs(dw);
  dw.tableAppid(1);
  dxf.writeAppid(dw, "ACAD");
  dw.tableEnd();
  dxf.writeDimStyle(dw, 1, 1, 1, 1, 1);
  dxf.writeBlockRecord(dw);
  dw.tableEnd();
  dw.sectionEnd();

  dw.sectionBlocks();
  for (const char* name : {"*Model_Space", "*Paper_Space", "*Paper_Space0"}) {
    dxf.writeBlock(dw, DL_BlockData(name, 0, 0.0, 0.0, 0.0));
    dxf.writeEndBlock(dw, name);
  }
  dw.sectionEnd();

  dw.sectionEntities();
  if (face != nullptr) {
    WriteRing(dxf, dw, face->outer, "FACE");
    for (const Ring& hole : face->holes) {
      WriteRing(dxf, dw, hole, "HOLES");
    }
    for (const Ring& k : face->keep_outs) {
      WriteRing(dxf, dw, k, "KEEP_OUT");
    }
    if (face->envelope.size() >= 3) {
      WriteRing(dxf, dw, face->envelope, "ENVELOPE");
    }
  }
  for (std::size_t i = 0; i < cups.size(); ++i) {
    const Cup& cup = cups[i];
    const Lip& lip = cup.lip;
    if (IsFullCircle(lip)) {
      WriteCircle(dxf, dw, lip.pieces()[0].center, lip.pieces()[0].radius, "LIPS");
      if (cup.rim > 0) {
        WriteCircle(dxf, dw, lip.pieces()[0].center, lip.pieces()[0].radius + cup.rim, "FOOTPRINT");
      }
    } else {
      WriteRing(dxf, dw, ToPolyline(LipOutline(lip)), "LIPS");
      if (cup.rim > 0) {
        WriteRing(dxf, dw, ToPolyline(FootprintOutline(lip, cup.rim)), "FOOTPRINT");
      }
    }
    const Eigen::Vector2d c = kMm * lip.center();
    const double arm = kMm * 0.25 * lip.Radius();
    const DL_Attributes centres = ByLayer("CENTRES");
    dxf.writeLine(dw, DL_LineData(c.x() - arm, c.y(), 0.0, c.x() + arm, c.y(), 0.0), centres);
    dxf.writeLine(dw, DL_LineData(c.x(), c.y() - arm, 0.0, c.x(), c.y() + arm, 0.0), centres);
    const std::string label = cup.name.empty() ? "cup " + std::to_string(i) : cup.name;
    const double height = arm;
    dxf.writeText(dw,
                  DL_TextData(c.x() + 0.2 * arm, c.y() + 0.2 * arm, 0.0, 0.0, 0.0, 0.0, height, 1.0,
                              0, 0, 0, label, "standard", 0.0),
                  ByLayer("LABELS"));
  }
  dw.sectionEnd();

  dxf.writeObjects(dw);
  dxf.writeObjectsEnd(dw);
  dw.dxfEOF();
}

}  // namespace

void WriteLayoutDxf(const std::filesystem::path& file, const Face* face,
                    const std::vector<Cup>& cups) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  // dxflib writes to a file name: draw into a scratch file beside the target, read it back and
  // hand the bytes to WriteFileAtomically, so that the target is either complete or untouched.
  fs::path scratch = file;
  scratch += ".dxflib" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  struct Remove {
    fs::path path;
    ~Remove() {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  } remove{scratch};
  std::string bytes;
  {
    DL_Dxf dxf;
    std::unique_ptr<DL_WriterA> dw(dxf.out(scratch.string().c_str(), DL_Codes::AC1015));
    if (dw == nullptr || dw->openFailed()) {
      throw std::runtime_error("cannot write '" + file.string() + "': " + std::strerror(errno));
    }
    WriteDrawing(dxf, *dw, face, cups);
    dw->close();
  }
  {
    std::ifstream in(scratch, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) {
      throw std::runtime_error("cannot write '" + file.string() + "': scratch file lost");
    }
    bytes = text.str();
  }
  WriteFileAtomically(file, bytes);
}

}  // namespace holdfast
