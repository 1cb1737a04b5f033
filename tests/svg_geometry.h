#pragma once
// What a cairo SVG draws, read by an independent reader: tests/tools/svg_geometry.py parses the
// file with Python's xml.etree and prints the glyph boxes, the haloed labels' boxes and every
// path (see its docstring); this runs it and reads its JSON. Tests GTEST_SKIP when
// /usr/bin/python3 is missing.
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "python_reader.h"

namespace holdfast::testing {

/// An axis-aligned box, px.
struct SvgBox {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  [[nodiscard]] bool Overlaps(const SvgBox& o) const {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  // Whether the disc of centre (cx, cy) and radius r reaches into the box.
  [[nodiscard]] bool Touches(double cx, double cy, double r) const {
    const double dx = cx < x0 ? x0 - cx : (cx > x1 ? cx - x1 : 0.0);
    const double dy = cy < y0 ? y0 - cy : (cy > y1 ? cy - y1 : 0.0);
    return dx * dx + dy * dy < r * r;
  }
};

struct SvgGeometry {
  double width = 0, height = 0;     // the canvas, px
  std::vector<SvgBox> glyphs;       // one per placed glyph (text drawn as glyphs)
  std::vector<SvgBox> halo_labels;  // one per haloed line of text (drawn as a path)
  nlohmann::json paths;             // as the script prints them
};

inline bool HavePython() { return ::access("/usr/bin/python3", X_OK) == 0; }

/// Runs the reader on `svg`; nullopt (and `why`) when it fails.
inline std::optional<SvgGeometry> ReadSvgGeometry(const std::filesystem::path& svg,
                                                  std::string* why) {
  const auto doc = holdfast_test::RunPythonReader(
      std::filesystem::path(HOLDFAST_SOURCE_DIR) / "tests/tools/svg_geometry.py", {svg.string()});
  if (!doc) {
    *why = "svg_geometry.py failed on " + svg.string();
    return std::nullopt;
  }
  const nlohmann::json& j = *doc;
  SvgGeometry g;
  g.width = j.at("width").get<double>();
  g.height = j.at("height").get<double>();
  auto boxes = [](const nlohmann::json& a) {
    std::vector<SvgBox> v;
    for (const auto& b : a) v.push_back({b[0], b[1], b[2], b[3]});
    return v;
  };
  g.glyphs = boxes(j.at("glyphs"));
  g.halo_labels = boxes(j.at("halo_labels"));
  g.paths = j.at("paths");
  return g;
}

}  // namespace holdfast::testing
