#pragma once
// Cairo machinery shared by the line plots (plot.cpp) and the gripper picture
// (gripper_picture.cpp): owning pointers, tick steps and labels, text placement, and one
// render-to-file path for SVG and PNG. Defined in plot.cpp.

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace holdfast::detail {

// cairo's image surfaces are limited to 32767 pixels a side; the same bound keeps SVGs sane.
inline constexpr int kMaxSidePx = 32767;

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using CairoPtr = std::unique_ptr<cairo_t, CairoDeleter>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;

/// A colour, components in [0, 1].
struct Rgb {
  double r, g, b;
};

/// An axis range [lo, hi] with its tick values.
struct Axis {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<double> ticks;
  double step = 0.0;  ///< tick spacing; 0 when the ticks are not on a uniform grid
};

/// 1, 2 or 5 times a power of ten: the step that gives about `target` intervals over `span`.
double NiceStep(double span, int target);
/// Tick label with just the decimals the axis step needs.
std::string FormatTick(double v, const Axis& axis);

/// Advance width of `s` in the current font, device units.
double TextWidth(cairo_t* cr, const std::string& s);
/// Draws `s` with its anchor at (x, y): h_align 0 left, 0.5 centre, 1 right; the cap height is
/// centred on y when v_centre is set, else y is the baseline.
void DrawText(cairo_t* cr, const std::string& s, double x, double y, double h_align, bool v_centre);

/// Turns metric hinting off on `cr`: text then measures the same on every surface (the SVG
/// surface never hints metrics), so a layout measured on a scratch surface holds on the file's.
void UnhintedMetrics(cairo_t* cr);

enum class ImageFormat { kSvg, kPng };
/// The format named by the extension of `file` (".svg" or ".png", any case). Throws
/// std::invalid_argument("<what> file 'FILE' must end in .svg or .png ...") otherwise.
ImageFormat ImageFormatOf(const std::filesystem::path& file, std::string_view what);

/// Draws with `render(cr, width, height)` on a width x height px surface of `format` and writes
/// the result to `file` atomically. Throws std::runtime_error("cannot write <what> 'FILE': why")
/// when cairo fails or the file cannot be written.
void WriteCairoImage(const std::filesystem::path& file, ImageFormat format, int width_px,
                     int height_px, std::string_view what,
                     const std::function<void(cairo_t*, double, double)>& render);

}  // namespace holdfast::detail
