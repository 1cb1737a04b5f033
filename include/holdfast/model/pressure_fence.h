#pragma once
/// @file
/// The lip pressure drawn as a fence around each lip (the paper's Fig. 16 for many cups): the
/// offset curve P + s p(P) n(P) of the normal line pressure p = k (p0 + a x + b y) along the
/// outward normal n(P). Geometry of the model's pressure, for pictures and for checks.

#include <Eigen/Core>
#include <vector>

#include "holdfast/geometry/lip.h"
#include "holdfast/model/pressure_field.h"

namespace holdfast {

/// Points by which a fence turns round a lip corner (where the normal jumps).
inline constexpr int kFenceCornerSteps = 8;

/// One point of a pressure fence.
struct FencePoint {
  Eigen::Vector2d base = Eigen::Vector2d::Zero();    ///< the lip point P, m
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  ///< outward unit normal n(P)
  double p = 0.0;                                    ///< k (p0 + a x + b y) at P, N/m
  Eigen::Vector2d tip = Eigen::Vector2d::Zero();     ///< P + scale p n, m
};

/// The fence of one lip in model coordinates: tip = P + scale k (p0 + a x + b y) n(P) at lip
/// points P taken counter-clockwise, piece by piece (`samples_per_piece` points on each piece,
/// ends included, as in GripperPictureOptions). At a corner, where n jumps, the corner point is
/// repeated with n turning through the normal cone in kFenceCornerSteps steps, so that the fence is
/// the round offset curve of the polygon. The polyline is closed: the last point joins the first.
/// `scale` is in m per N/m; a negative p puts the tip inside the lip.
std::vector<FencePoint> FencePolyline(const Lip& lip, const PressureField& field, double k,
                                      double scale, int samples_per_piece = 48);

}  // namespace holdfast
