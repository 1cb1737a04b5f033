#pragma once
/// @file
/// A suction cup: its lip and its relative lip stiffness.

#include <string>

#include "holdfast/geometry/lip.h"

namespace holdfast {

struct Cup {
  Lip lip;                 ///< placed in the gripper frame
  double stiffness = 1.0;  ///< relative lip stiffness k_i (> 0); all equal is the paper's case
  std::string name;        ///< for reports; may be empty
};

}  // namespace holdfast
