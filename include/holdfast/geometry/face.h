#pragma once
/// @file
/// The part's face: the surface the cups hold, a polygon with holes in the gripper frame's XY
/// plane (MODEL.md "Layout optimisation"), with keep-out zones the lips must not touch.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace holdfast {

/// A closed polygon: vertices in order, the closing edge implied (no repeated last vertex), m.
using Ring = std::vector<Eigen::Vector2d>;

struct Face {
  Ring outer;                   ///< counter-clockwise after validation
  std::vector<Ring> holes;      ///< each clockwise after validation, inside `outer`, disjoint
  std::vector<Ring> keep_outs;  ///< regions the lips must not touch (counter-clockwise)
  std::string source;           ///< where it came from ("part.face", a DXF path), for messages
};

}  // namespace holdfast
