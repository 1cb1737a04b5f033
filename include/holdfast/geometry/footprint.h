#pragma once
/// @file
/// What of a cup the part's face must carry: its lip and the rim of its body beyond the lip
/// (model/cup.h's Cup is a Footprint with the cup's physics added).

#include <string>
#include <utility>

#include "holdfast/geometry/lip.h"

namespace holdfast {

struct Footprint {
  explicit Footprint(Lip lip_in, double rim_in = 0.0, std::string name_in = {})
      : lip(std::move(lip_in)), rim(rim_in), name(std::move(name_in)) {}

  Lip lip;  ///< placed in the face's (gripper's) frame, m
  /// Width of the cup's body beyond its lip, m: the footprint that must lie on the part's face is
  /// the lip grown by `rim` (0: the lip itself). A catalogue cup's outer diameter minus its lip
  /// (effective) diameter, halved.
  double rim = 0.0;
  std::string name;  ///< for messages and reports; may be empty
};

}  // namespace holdfast
