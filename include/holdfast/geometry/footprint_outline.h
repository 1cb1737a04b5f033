#pragma once
/// @file
/// The outlines of a lip and of a footprint (the lip grown by the rim) as loops of straight
/// and circular edges (CurvedRing), for the CAD outputs: DXF polylines with bulges, STEP
/// solids.

#include "holdfast/geometry/face.h"
#include "holdfast/geometry/lip.h"

namespace holdfast {

/// The lip as a curved ring, m: one point per piece start, bulge tan(sweep / 4) on an arc
/// piece (0 on a segment); an arc of more than half a turn (a circle lip's one piece) is split
/// into two equal arcs, so that every bulge is at most 1 in size. Counter-clockwise.
CurvedRing LipOutline(const Lip& lip);

/// The footprint's outline, m: the boundary of the lip grown by `rim` >= 0 (the Minkowski sum
/// with the disc of radius rim, placement_region.h). Segments are shifted outward by rim, arcs
/// keep their centre with radius + rim, a convex corner gets an arc of radius rim about the
/// vertex; a concave corner between two segments is their offset lines' intersection, any other
/// concave corner is joined by a straight edge. rim = 0: LipOutline(lip). Counter-clockwise.
CurvedRing FootprintOutline(const Lip& lip, double rim);

}  // namespace holdfast
