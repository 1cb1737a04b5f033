#pragma once
/// @file
/// `holdfast sweep`: the paper's kind of study as CSV and plots.

#include <filesystem>
#include <vector>

#include "holdfast/io/instance.h"
#include "holdfast/model/evaluate.h"

namespace holdfast {

/// Writes into `out_dir` (created if missing):
/// - `sweep.csv`: one row per load case: case, group, parameter, parameter_name ("angle",
///   "time", "acceleration.z", ...), parameter_unit ("deg", "s", "m/s^2"), Fx..Tz, p0, a, b,
///   p_min, vl_min, f_min, x_K, y_K, sense, holds, vl_required (the vacuum the case needs with
///   the safety factors: its window's lower bound), vl_max (above it the vacuum itself lifts a
///   lip; "inf" when unbounded), vl_upper (the window's upper bound, with slip), then one
///   column per lip corner pressure;
/// - `vl_min.svg|png` (Fig. 12, with vl_max where some case has one), `pressure.svg|png` (p0 and
/// corner pressures, Fig. 13),
///   `k.svg|png` (x_K, y_K, Fig. 14), `f_min.svg|png` (Fig. 15), against the sweep parameter,
///   labelled with its name and unit (the case index where a case carries no parameter or the
///   cases carry different kinds).
/// Returns the paths written. Throws std::runtime_error naming a path that cannot be written.
std::vector<std::filesystem::path> WriteSweep(const Instance& instance,
                                              const std::vector<CaseResult>& results,
                                              const std::filesystem::path& out_dir);

}  // namespace holdfast
