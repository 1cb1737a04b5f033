#pragma once
/// @file
/// Line plots for studies like the paper's Figs. 12-15, drawn with cairo as SVG or PNG.

#include <filesystem>
#include <string>
#include <vector>

namespace holdfast {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite y values break the line
};

/// A vertical line across the plot, labelled at its top: a level to read the curves against.
struct PlotMarker {
  double x = 0.0;     ///< where, in the x axis' units; the x axis takes it in
  std::string label;  ///< written beside the line, inside the plot
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  int width_px = 720;
  int height_px = 480;
  std::vector<PlotMarker> x_markers;  ///< drawn dashed, each in its own colour, in this order
  /// The y values are counts: y ticks only at whole numbers (a tick step of at least 1).
  bool y_counts = false;
};

/// Writes the plot to `file`: SVG for ".svg", PNG for ".png". Throws std::runtime_error naming
/// the file when it cannot be written, std::invalid_argument for any other extension.
void WritePlot(const PlotSpec& spec, const std::filesystem::path& file);

}  // namespace holdfast
