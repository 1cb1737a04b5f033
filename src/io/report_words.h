#pragma once
// How the table and the reports read values that are degenerate or need more than one unit
// (internal): K at infinity, and vacuum levels as pressures.

#include <string>
#include <vector>

#include "holdfast/model/cup.h"
#include "holdfast/model/friction_solve.h"

namespace holdfast::detail {

/// |K - c| beyond this many times the gripper's size (c the centre of the lips' box, the size
/// half its diagonal) reads as a pure translation: the slip directions over the lips then
/// differ from one direction by less than size / |K - c| = 1 mrad (0.06 deg), which no friction
/// test tells apart from a translation, and a K printed at 1e5 m tells a designer nothing.
inline constexpr double kTranslationRatio = 1e3;

/// How the reports name a K at infinity.
inline constexpr const char* kPureTranslation = "pure translation";

/// A slip solution whose incipient motion is a translation: exactly (K at infinity), or with K
/// beyond kTranslationRatio times the size of `cups` from them. False when not solved.
bool PureTranslation(const FrictionSolution& friction, const std::vector<Cup>& cups);

/// Gauge pressure inside the cups at vacuum level `vl` (fraction of p_atm), Pa: -vl p_atm.
inline double GaugePressure(double vl, double p_atm) { return -vl * p_atm; }
/// Absolute pressure inside the cups at vacuum level `vl`, Pa: p_atm (1 - vl).
inline double AbsolutePressure(double vl, double p_atm) { return p_atm * (1.0 - vl); }

}  // namespace holdfast::detail
