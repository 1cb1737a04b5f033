// layout.step through Open CASCADE (OCCT 7.6): the only translation unit that includes OCCT.

#include "holdfast/io/layout_step.h"

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_Protocol.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XSControl_WorkSession.hxx>
#include <algorithm>
#include <cmath>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "holdfast/geometry/footprint_outline.h"
#include "io/atomic_file.h"

namespace holdfast {
namespace {

constexpr double kMm = 1000.0;  // mm per m: the file's (and OCCT's default) length unit
// Edges shorter than this (mm) are dropped: OCCT's Precision::Confusion() is 1e-7 mm.
constexpr double kShortestEdge = 1e-6;

// The geometry could not be built: a message for "cannot write 'FILE': ...".
class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

gp_Pnt Point(const Eigen::Vector2d& p_m, double z_m) {
  return {kMm * p_m.x(), kMm * p_m.y(), kMm * z_m};
}

// The closed wire of a curved ring at height z (m): straight edges, and arcs through the
// point of the arc halfway along (edge p -> q with bulge b: sweep 4 atan(b), sagitta b |q-p| / 2
// on the right of p -> q for b > 0, a counter-clockwise arc).
TopoDS_Wire Wire(const CurvedRing& ring, double z_m, const std::string& what) {
  BRepBuilderAPI_MakeWire wire;
  const std::size_t n = ring.points.size();
  std::vector<std::pair<Eigen::Vector2d, double>> edges;  // start (mm) and bulge
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = kMm * ring.points[i];
    if (edges.empty() || (p - edges.back().first).norm() > kShortestEdge) {
      edges.emplace_back(p, ring.bulges[i]);
    }
  }
  while (edges.size() > 1 && (edges.back().first - edges.front().first).norm() <= kShortestEdge) {
    edges.pop_back();
  }
  const bool has_arc =
      std::any_of(edges.begin(), edges.end(), [](const auto& e) { return e.second != 0.0; });
  if (edges.size() < (has_arc ? 2U : 3U)) {
    throw BuildError(what + ": fewer edges than a closed outline needs");
  }
  const double z = kMm * z_m;
  std::vector<TopoDS_Vertex> vertices;
  vertices.reserve(edges.size());
  for (const auto& [p, bulge] : edges) {
    vertices.push_back(BRepBuilderAPI_MakeVertex(gp_Pnt(p.x(), p.y(), z)));
  }
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const std::size_t j = (i + 1) % edges.size();
    const Eigen::Vector2d& p = edges[i].first;
    const Eigen::Vector2d& q = edges[j].first;
    const double bulge = edges[i].second;
    if (bulge == 0.0) {
      wire.Add(BRepBuilderAPI_MakeEdge(vertices[i], vertices[j]).Edge());
      continue;
    }
    const Eigen::Vector2d d = q - p;
    const Eigen::Vector2d right(d.y(), -d.x());
    const Eigen::Vector2d mid = 0.5 * (p + q) + 0.5 * bulge * right;
    const GC_MakeArcOfCircle arc(gp_Pnt(p.x(), p.y(), z), gp_Pnt(mid.x(), mid.y(), z),
                                 gp_Pnt(q.x(), q.y(), z));
    if (!arc.IsDone()) {
      throw BuildError(what + ": arc " + std::to_string(i) + " cannot be built");
    }
    wire.Add(BRepBuilderAPI_MakeEdge(arc.Value(), vertices[i], vertices[j]).Edge());
  }
  if (!wire.IsDone()) {
    throw BuildError(what + ": its edges do not close");
  }
  return wire.Wire();
}

// The region inside a curved ring extruded from z0 to z1 (m).
TopoDS_Shape Extrude(const CurvedRing& ring, double z0_m, double z1_m, const std::string& what) {
  const BRepBuilderAPI_MakeFace face(Wire(ring, z0_m, what), /*OnlyPlane=*/Standard_True);
  if (!face.IsDone()) {
    throw BuildError(what + ": its outline does not bound a plane face");
  }
  BRepPrimAPI_MakePrism prism(face.Face(), gp_Vec(0.0, 0.0, kMm * (z1_m - z0_m)));
  prism.Build();
  if (!prism.IsDone()) {
    throw BuildError(what + ": cannot be extruded");
  }
  return prism.Shape();
}

// The part: the outline's slab minus a taller prism of each hole (taller so that no face of a
// tool lies in a face of the slab).
TopoDS_Shape PartSolid(const Face& face, double thickness) {
  const TopoDS_Shape slab = Extrude(OuterCurve(face), -thickness, 0.0, "part outline");
  if (face.holes.empty()) {
    return slab;
  }
  TopTools_ListOfShape arguments, tools;
  arguments.Append(slab);
  for (std::size_t i = 0; i < face.holes.size(); ++i) {
    tools.Append(
        Extrude(HoleCurve(face, i), -2.0 * thickness, thickness, "part hole " + std::to_string(i)));
  }
  BRepAlgoAPI_Cut cut;
  cut.SetArguments(arguments);
  cut.SetTools(tools);
  cut.Build();
  if (!cut.IsDone() || cut.HasErrors()) {
    throw BuildError("part: the holes cannot be cut out of the outline");
  }
  return cut.Shape();
}

TopoDS_Shape CupSolid(const Cup& cup, double height, const std::string& name) {
  const auto& pieces = cup.lip.pieces();
  if (pieces.size() == 1 && pieces[0].kind == LipPiece::Kind::kArc) {
    const gp_Ax2 axis(Point(pieces[0].center, 0.0), gp_Dir(0.0, 0.0, 1.0));
    BRepPrimAPI_MakeCylinder cylinder(axis, kMm * (pieces[0].radius + cup.rim), kMm * height);
    cylinder.Build();
    if (!cylinder.IsDone()) {
      throw BuildError(name + ": cannot build its cylinder");
    }
    return cylinder.Shape();
  }
  return Extrude(FootprintOutline(cup.lip, cup.rim), 0.0, height, name);
}

// The plate's outline: the envelope, else the footprints' box grown by the margin.
CurvedRing PlateOutline(const Face* face, const std::vector<Cup>& cups, double margin) {
  if (face != nullptr && face->envelope.size() >= 3) {
    return Straight(face->envelope);
  }
  Eigen::AlignedBox2d box;
  for (const Cup& cup : cups) {
    const Eigen::AlignedBox2d lip = cup.lip.BoundingBox();
    const Eigen::Vector2d grow = Eigen::Vector2d::Constant(cup.rim + margin);
    box.extend(lip.min() - grow);
    box.extend(lip.max() + grow);
  }
  return Straight(
      {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
       box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft)});
}

void Name(const TDF_Label& label, const std::string& name) {
  TDataStd_Name::Set(label, TCollection_ExtendedString(name.c_str(), /*isMultiByte=*/true));
}

// The solids as one XCAF assembly written as STEP text.
std::string StepText(const std::vector<std::pair<std::string, TopoDS_Shape>>& solids,
                     const std::string& file_name) {
  const Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  struct Close {
    Handle(XCAFApp_Application) app;
    Handle(TDocStd_Document) doc;
    ~Close() { app->Close(doc); }
  } close{app, doc};
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label assembly = shapes->NewShape();
  Name(assembly, "holdfast layout");
  for (const auto& [name, solid] : solids) {
    const TDF_Label product = shapes->AddShape(solid, /*makeAssembly=*/Standard_False);
    Name(product, name);
    Name(shapes->AddComponent(assembly, product, TopLoc_Location()), name);
  }
  shapes->UpdateAssemblies();

  STEPCAFControl_Writer writer;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  writer.SetNameMode(Standard_True);
  if (!writer.Transfer(doc, STEPControl_AsIs)) {
    throw BuildError("the assembly cannot be translated to STEP");
  }
  // What STEPControl_Writer::Write does, into a string instead of a file of its own naming.
  const Handle(StepData_StepModel) model = writer.ChangeWriter().Model();
  const Handle(StepData_Protocol) protocol =
      Handle(StepData_Protocol)::DownCast(writer.ChangeWriter().WS()->Protocol());
  if (model.IsNull() || protocol.IsNull()) {
    throw BuildError("no STEP model after the translation");
  }
  APIHeaderSection_MakeHeader header(model);
  header.SetName(new TCollection_HAsciiString(file_name.c_str()));
  header.SetOriginatingSystem(new TCollection_HAsciiString("holdfast " HOLDFAST_VERSION));
  StepData_StepWriter step(model);
  step.SendModel(protocol);
  std::ostringstream text;
  if (!step.Print(text)) {
    throw BuildError("the STEP text cannot be produced");
  }
  return text.str();
}

// OCCT's STEP translation keeps its settings in process-wide statics (Interface_Static) and
// its XCAF application is a singleton: one layout at a time (batch writes parts in parallel).
std::mutex& OcctMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

bool LayoutStepOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* field, const char* problem) {
    if (why != nullptr) {
      *why = std::string(field) + " " + problem;
    }
    return false;
  };
  if (!(std::isfinite(part_thickness) && part_thickness > 0.0)) {
    return fail("part_thickness", "must be a positive length");
  }
  if (!(std::isfinite(plate_thickness) && plate_thickness > 0.0)) {
    return fail("plate_thickness", "must be a positive length");
  }
  if (!(std::isfinite(plate_margin) && plate_margin >= 0.0)) {
    return fail("plate_margin", "must be a length of at least 0");
  }
  return true;
}

void WriteLayoutStep(const std::filesystem::path& file, const Face* face,
                     const std::vector<Cup>& cups, const std::vector<double>& cup_heights,
                     const LayoutStepOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw std::invalid_argument("WriteLayoutStep: LayoutStepOptions." + why);
  }
  if (cup_heights.size() != cups.size()) {
    throw std::invalid_argument("WriteLayoutStep: " + std::to_string(cup_heights.size()) +
                                " cup heights for " + std::to_string(cups.size()) + " cups");
  }
  double top = 0.0;
  for (const double h : cup_heights) {
    if (!(std::isfinite(h) && h > 0.0)) {
      throw std::invalid_argument("WriteLayoutStep: a cup height must be a positive length");
    }
    top = std::max(top, h);
  }
  std::string bytes;
  try {
    const std::lock_guard<std::mutex> lock(OcctMutex());
    // OCCT reports each translation on stdout through its default messenger; holdfast's
    // stdout is its own (tables, --json), so the messenger prints nothing.
    static const bool silenced = [] {
      Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
      return true;
    }();
    static_cast<void>(silenced);
    std::vector<std::pair<std::string, TopoDS_Shape>> solids;
    if (face != nullptr) {
      solids.emplace_back("part", PartSolid(*face, options.part_thickness));
    }
    for (std::size_t i = 0; i < cups.size(); ++i) {
      std::string name = cups[i].name.empty() ? "cup " + std::to_string(i) : cups[i].name;
      TopoDS_Shape solid = CupSolid(cups[i], cup_heights[i], name);
      solids.emplace_back(std::move(name), std::move(solid));
    }
    if (!cups.empty()) {
      solids.emplace_back("gripper plate",
                          Extrude(PlateOutline(face, cups, options.plate_margin), top,
                                  top + options.plate_thickness, "gripper plate"));
    }
    bytes = StepText(solids, file.filename().string());
  } catch (const BuildError& e) {
    throw std::runtime_error("cannot write '" + file.string() + "': " + e.what());
  } catch (const Standard_Failure& e) {
    throw std::runtime_error("cannot write '" + file.string() +
                             "': Open CASCADE: " + e.GetMessageString());
  }
  WriteFileAtomically(file, bytes);
}

}  // namespace holdfast
