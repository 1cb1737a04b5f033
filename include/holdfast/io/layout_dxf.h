#pragma once
/// @file
/// The gripper layout for CAD (`layout.dxf`): the face and the cups as a DXF
/// drawing in millimetres, one layer per kind of curve.

#include <filesystem>
#include <vector>

#include "holdfast/geometry/face.h"
#include "holdfast/model/cup.h"

namespace holdfast {

/// Writes `file`: an AutoCAD 2000 (AC1015) ASCII DXF written with dxflib's DL_Dxf writer,
/// $INSUNITS = 4, every coordinate in mm (1000 x the model's metres), z = 0. Layers:
/// - FACE: the outline, a closed LWPOLYLINE (`face` may be null: no FACE, HOLES or KEEP_OUT);
/// - HOLES, KEEP_OUT: one closed LWPOLYLINE per ring;
/// - ENVELOPE: the gripper envelope's closed LWPOLYLINE, when the face has one;
/// - LIPS: per cup a CIRCLE for a circle lip (one full arc), else a closed LWPOLYLINE with one
///   vertex per piece start and bulge tan(sweep/4) on arc pieces (0 on segments);
/// - FOOTPRINT: per cup with rim > 0 the lip grown by the rim (Minkowski sum with the disc of
///   radius rim, placement_region.h): a CIRCLE for a circle lip, else a closed LWPOLYLINE whose
///   segments are shifted outward by rim, arcs have radius +- rim and convex corners get an arc
///   of radius rim (a concave corner between two segments is their offset lines' intersection,
///   any other concave corner is joined by a straight edge);
/// - CENTRES: a cross of two LINEs at each cup's reference point Lip::center(), arms a quarter
///   of Lip::Radius() long;
/// - LABELS: a TEXT per cup at its reference point: the name, or "cup i" (i from 0) if unnamed.
/// Written to a temporary file and renamed (WriteFileAtomically): a reader never sees half a
/// file. Throws std::runtime_error("cannot write 'FILE': why") when it cannot write.
void WriteLayoutDxf(const std::filesystem::path& file, const Face* face,
                    const std::vector<Cup>& cups);

}  // namespace holdfast
