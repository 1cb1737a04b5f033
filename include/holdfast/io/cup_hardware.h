#pragma once
/// @file
/// The hardware of a placed cup: what to order (vendor, part number) and how tall it stands,
/// for the report's bill of materials and the drawings (DXF block attributes, STEP bodies).

#include <string>

#include "holdfast/io/instance.h"
#include "holdfast/model/cup.h"

namespace holdfast {

/// The hardware of `cup`, a cup of `instance` as placed anywhere (an optimised cup is a copy of
/// an `optimize.cup` type, moved and turned). A catalogue cup (Cup::catalog_id) takes its
/// entry's (vendor, part number, height: the catalogue requires the last two). A cup given by
/// its geometry takes the record of the first instance cup, then `optimize.cup` type, given by
/// its geometry of which it is a moved and turned copy (same lip, rim, stiffness and vacuum
/// ratio: MatchLayout), with that cup's optional `vendor`, `part_number` and `height`; a cup
/// matching none has no record (empty strings, height 0).
CupHardware CupHardwareOf(const Instance& instance, const Cup& cup);

/// The height of a cup whose height is not given, m: the flat-cup rule of the bundled
/// catalogue, half the footprint's smaller outer size plus a 10 mm fitting.
double EstimatedCupHeight(const Cup& cup);

/// The cup's height above the part's face, m (> 0): CupHardwareOf's height, or
/// EstimatedCupHeight when none is given.
double CupHeight(const Instance& instance, const Cup& cup);

/// The cup's type in words, the same however it is placed or turned: its catalogue id, else its
/// lip: "circle 44 mm" (diameter), "square 50 mm", "rectangle 60 x 30 mm", or for the other
/// shapes "rounded_rectangle lip of 9.5 cm^2" (its area).
std::string CupTypeName(const Cup& cup);

}  // namespace holdfast
