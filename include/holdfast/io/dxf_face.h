#pragma once
/// @file
/// The part's face from a DXF drawing (docs/input.md `part.face.dxf`, `batch` DXF faces), read
/// with dxflib: closed LWPOLYLINE / POLYLINE (bulges are arcs), CIRCLE, full ELLIPSE and closed
/// SPLINE, and chains of LINE, ARC, elliptical arcs, open splines and open polylines joined end
/// to end into closed loops; INSERTs of blocks are expanded (moved, turned, scaled and mirrored
/// as inserted, arrays included, nested up to 16 deep; a block's entities on layer 0 take the
/// INSERT's layer). Ellipses and splines (NURBS: knots, control points, weights) become arcs
/// within a quarter of the chord tolerance. The largest closed loop (by area) is the outline,
/// the loops inside it are holes; a loop outside the outline is an error (one part per file: a
/// second outline is ambiguous). Annotation and other entities (TEXT, DIMENSION, POINT, HATCH,
/// ...) are ignored with a warning, and are an error when nothing else is drawn.
///
/// A drawing with a layer named FACE (any case) is read as a holdfast layout (layout.dxf): the
/// loops on FACE and HOLES are the face as above, those on KEEP_OUT the keep-outs, the one on
/// ENVELOPE the gripper envelope, and every other layer (the cups, labels and marks) is not
/// read, without a warning: `layout.dxf` read back gives the face it was drawn from.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "holdfast/geometry/face.h"

namespace holdfast {

struct DxfFaceOptions {
  /// m per drawing unit. Unset: from the header's $INSUNITS when it names a unit, else 0.001
  /// (millimetres). When given it wins over $INSUNITS (a warning says so if they differ).
  std::optional<double> scale;
  /// m: the largest distance between an arc and its polygon. Arcs are polygonised
  /// conservatively: the polygon of the outline lies inside the true outline and that of a hole
  /// contains the true hole (vertices on the arc where the material is on the arc's concave
  /// side, on tangents outside it otherwise), so a lip inside the polygon face is on the part.
  /// Ellipses and splines are first fitted with arcs within a quarter of this tolerance, so
  /// their polygon may lie that far on the other side of the true curve.
  double chord_tolerance = 1e-5;
  /// m: ends of LINE, ARC and open polylines closer than this are joined; a larger gap leaves
  /// an open loop, which is an error.
  double join_tolerance = 1e-5;
  /// Entities on a layer whose name starts with one of these are not read (e.g. "zone_" for the
  /// quality zones of a leather hide, which are material, not holes). Empty: every layer.
  std::vector<std::string> ignored_layer_prefixes;
  /// When the drawing's holes cross or touch the outline or each other, nest, or lie outside
  /// it (which is an error otherwise), cut them all out of the outline (SubtractHoles) and keep
  /// the largest piece of material, with a warning saying what was cut. Faces that validate as
  /// drawn are not touched.
  bool subtract_holes = false;
};

/// A face read from a DXF file.
struct DxfFace {
  Face face;               ///< validated (ValidateFace), in metres, `source` = the file
  double scale = 0.001;    ///< m per drawing unit, as used
  std::string scale_from;  ///< "given", "$INSUNITS = 4 (mm)" or "default (mm)"
  std::size_t loops = 0;   ///< closed loops found (outline + holes)
  /// m^2: the material of the pieces left out when holes were cut out of the outline and the
  /// largest piece kept (DxfFaceOptions::subtract_holes); 0 otherwise.
  double discarded_area = 0.0;
  /// The drawing was read as a holdfast layout (a FACE layer): face from FACE and HOLES,
  /// keep-outs from KEEP_OUT, envelope from ENVELOPE.
  bool layout_layers = false;
  std::vector<std::string> warnings;  ///< each "FILE: remark"
};

/// Reads the face of a DXF file. Throws InputError(file, "", problem) with a one-line problem
/// for an unreadable file, a file that is not an ASCII DXF (binary data, a binary DXF, a line
/// where a group code must be), no entities, no supported entities, 3D polylines and meshes, a
/// SPLINE given by fit points only or with inconsistent knots, an INSERT of an undefined block
/// or one that scales a block with arcs unevenly, an open
/// loop ("loop of 3 entities starting at (x, y) is not closed: gap 0.4 mm"), loops outside the
/// outline, and every fault of ValidateFace (quoting the loop by its first point, in drawing
/// units). Coordinates beyond 1e6 m after scaling are rejected.
DxfFace ReadDxfFace(const std::filesystem::path& path, const DxfFaceOptions& options = {});

/// The same from the file's text; `source` names it in errors and in Face::source.
DxfFace ParseDxfFace(const std::string& text, const std::string& source,
                     const DxfFaceOptions& options = {});

}  // namespace holdfast
