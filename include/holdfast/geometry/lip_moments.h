#pragma once
/// @file
/// Line moments of a lip: the integrals the normal model needs (docs/model.md "Normal pressure").

#include "holdfast/geometry/lip.h"

namespace holdfast {

/// Integrals along the lip curve, exact (closed form for segments and arcs).
struct LipMoments {
  double m0 = 0;   ///< \int dl, m
  double mx = 0;   ///< \int x dl, m^2
  double my = 0;   ///< \int y dl, m^2
  double mxx = 0;  ///< \int x^2 dl, m^3
  double mxy = 0;  ///< \int x y dl, m^3
  double myy = 0;  ///< \int y^2 dl, m^3

  LipMoments& operator+=(const LipMoments& o);
  /// Every moment multiplied by k (a lip stiffness).
  [[nodiscard]] LipMoments Scaled(double k) const;
};

/// Moments of one piece. For a square of side L centred at O: m0 = 4L and
/// mxx = myy = 2L^3/3 (paper eqs. 21-23).
LipMoments ComputeMoments(const LipPiece& piece);
/// Moments of a whole lip.
LipMoments ComputeMoments(const Lip& lip);

}  // namespace holdfast
