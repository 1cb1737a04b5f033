#include "io/plot.h"

#include <cairo-svg.h>
#include <cairo.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/atomic_file.h"
#include "io/cairo_util.h"

namespace holdfast {

namespace fs = std::filesystem;

namespace {

using detail::Axis;
using detail::DrawText;
using detail::FormatTick;
using detail::kMaxSidePx;
using detail::NiceStep;
using detail::Rgb;
using detail::TextWidth;

// The range of the finite values, widened where it is degenerate. A loose axis (y) gets a
// little headroom and is rounded out to whole ticks, so it ends on a labelled value and no
// curve runs along the frame; a tight axis (x) spans the data exactly, as the sweep range is
// the study's own.
// `min_step` (0: none) bounds the tick step from below: 1 keeps the ticks of counts on whole
// numbers (a 1-2-5 step of at least 1 is a whole number).
Axis MakeAxis(double lo, double hi, bool any, int target, bool tight, double min_step = 0.0) {
  Axis axis;
  if (!any) {
    lo = 0.0;
    hi = 1.0;
  }
  const double mag = std::max(std::abs(lo), std::abs(hi));
  // A span below ~1e-12 of the values' size cannot be labelled with distinct numbers: treat it
  // as one value and show a band around it.
  if (!(hi - lo > 1e-12 * mag)) {
    const double half = mag > 0.0 ? 0.1 * mag : 1.0;
    const double mid = 0.5 * lo + 0.5 * hi;
    lo = mid - half;
    hi = mid + half;
  }
  if (!tight && std::isfinite(hi - lo)) {
    // Headroom, but never across zero: a quantity that starts at 0 keeps its axis at 0.
    const double pad = 0.03 * (hi - lo);
    lo = lo >= 0.0 && lo - pad < 0.0 ? 0.0 : lo - pad;
    hi = hi <= 0.0 && hi + pad > 0.0 ? 0.0 : hi + pad;
  }
  const double span = hi - lo;
  if (!std::isfinite(span)) {
    // Values near the limits of double: no grid fits, label the ends and zero.
    axis.lo = lo;
    axis.hi = hi;
    axis.ticks = {lo, 0.0, hi};
    return axis;
  }
  const double step = std::max(NiceStep(span, target), min_step);
  const double first = tight ? std::ceil(lo / step - 1e-9) : std::floor(lo / step);
  const double last = tight ? std::floor(hi / step + 1e-9) : std::ceil(hi / step);
  axis.lo = tight ? lo : first * step;
  axis.hi = tight ? hi : last * step;
  if (!std::isfinite(axis.lo) || !std::isfinite(axis.hi)) {
    axis.lo = lo;
    axis.hi = hi;
    axis.ticks = {lo, hi};
    return axis;
  }
  axis.step = step;
  // Counted in integers: the span test above keeps first/step far below 2^53, and the count
  // is about `target` by construction; the cap only guards against a rounding surprise.
  const long count = std::clamp(static_cast<long>(std::llround(last - first)), 0L, 1000L);
  for (long k = 0; k <= count; ++k) {
    axis.ticks.push_back((first + static_cast<double>(k)) * step);
  }
  return axis;
}

// Position of v in [0, 1] along the axis; halves keep hi - lo from overflowing.
double Fraction(const Axis& axis, double v) {
  return (0.5 * v - 0.5 * axis.lo) / (0.5 * axis.hi - 0.5 * axis.lo);
}

// Tableau 10: distinct hues that stay apart in print and for the common colour deficiencies.
constexpr std::array<Rgb, 10> kPalette{{{0.122, 0.467, 0.706},
                                        {1.000, 0.498, 0.055},
                                        {0.173, 0.627, 0.173},
                                        {0.839, 0.153, 0.157},
                                        {0.580, 0.404, 0.741},
                                        {0.549, 0.337, 0.294},
                                        {0.890, 0.467, 0.761},
                                        {0.498, 0.498, 0.498},
                                        {0.737, 0.741, 0.133},
                                        {0.090, 0.745, 0.812}}};

// Dash patterns in units of the line width; cycled with a period (4) prime to the palette's
// (10), so the first 20 series differ in colour or dash, and neighbours differ in both.
void SetSeriesStyle(cairo_t* cr, std::size_t i, double line_width) {
  const Rgb& c = kPalette[i % kPalette.size()];
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
  cairo_set_line_width(cr, line_width);
  const double w = line_width;
  const double dashed[] = {6 * w, 3 * w};
  const double dotted[] = {1 * w, 2.5 * w};
  const double dash_dot[] = {6 * w, 2.5 * w, 1 * w, 2.5 * w};
  switch (i % 4) {
    case 0:
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    case 1:
      cairo_set_dash(cr, dashed, 2, 0);
      break;
    case 2:
      cairo_set_dash(cr, dotted, 2, 0);
      break;
    default:
      cairo_set_dash(cr, dash_dot, 4, 0);
      break;
  }
}

/// Pixel rectangle of the plotting area.
struct Box {
  double x0, y0, x1, y1;
  [[nodiscard]] double width() const { return x1 - x0; }
  [[nodiscard]] double height() const { return y1 - y0; }
};

// The sampled pixels of every drawn curve, to find a legend place that hides none of them.
std::vector<std::array<double, 2>> CurvePixels(const PlotSpec& spec, const Axis& ax, const Axis& ay,
                                               const Box& box) {
  std::vector<std::array<double, 2>> pts;
  auto to_px = [&](double x, double y) {
    return std::array<double, 2>{box.x0 + Fraction(ax, x) * box.width(),
                                 box.y1 - Fraction(ay, y) * box.height()};
  };
  for (const auto& s : spec.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    bool have_prev = false;
    std::array<double, 2> prev{};
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(s.x[j]) || !std::isfinite(s.y[j])) {
        have_prev = false;
        continue;
      }
      const auto p = to_px(s.x[j], s.y[j]);
      if (have_prev) {
        // One sample every ~3 px along the segment, capped so a wild segment stays cheap.
        const double len = std::hypot(p[0] - prev[0], p[1] - prev[1]);
        const int steps = std::clamp(static_cast<int>(len / 3.0), 1, 2000);
        for (int k = 1; k <= steps; ++k) {
          const double t = static_cast<double>(k) / steps;
          pts.push_back({prev[0] + t * (p[0] - prev[0]), prev[1] + t * (p[1] - prev[1])});
        }
      } else {
        pts.push_back(p);
      }
      prev = p;
      have_prev = true;
    }
  }
  return pts;
}

// The markers' colours: the palette's red, purple and brown, apart from the first series' blue.
const Rgb& MarkerColour(std::size_t i) { return kPalette[3 + i % 3]; }

// Where a marker's line goes (px) and its label's box: at the top of the plot, beside the line
// (right of it, or left where it would leave the plot), a row lower where it would cover an
// earlier label. Markers outside the x axis are left out.
struct MarkerPlace {
  std::size_t index;  // in spec.x_markers
  double x;           // px
  Box label;          // px
};

std::vector<MarkerPlace> PlaceMarkers(cairo_t* cr, const PlotSpec& spec, const Axis& ax,
                                      const Box& box, double font, double pad) {
  std::vector<MarkerPlace> out;
  cairo_set_font_size(cr, font);
  const double row_h = 1.5 * font;
  for (std::size_t i = 0; i < spec.x_markers.size(); ++i) {
    const PlotMarker& m = spec.x_markers[i];
    const double f = Fraction(ax, m.x);
    if (!std::isfinite(f) || f < -1e-9 || f > 1.0 + 1e-9) {
      continue;
    }
    const double x = box.x0 + f * box.width();
    const double w = TextWidth(cr, m.label);
    const double left = x + 0.5 * pad + w <= box.x1 - 0.25 * pad
                            ? x + 0.5 * pad
                            : std::max(box.x0, x - 0.5 * pad - w);
    for (int row = 0;; ++row) {
      const double top = box.y0 + 0.5 * pad + row * row_h;
      const Box b{left - 0.25 * pad, top, left + w + 0.25 * pad, top + 1.25 * font};
      const bool clear = std::none_of(out.begin(), out.end(), [&](const MarkerPlace& o) {
        return b.x0 < o.label.x1 && o.label.x0 < b.x1 && b.y0 < o.label.y1 && o.label.y0 < b.y1;
      });
      if (clear || top + 2 * row_h > box.y1) {
        out.push_back({i, x, b});
        break;
      }
    }
  }
  return out;
}

// Draws the whole figure on `cr` at width x height device units (pixels, also in the SVG).
void Render(cairo_t* cr, const PlotSpec& spec, double width, double height) {
  // Font sizes follow the picture so a large PNG is not all whitespace and a small one still
  // fits; 720 x 480 is the design size.
  const double scale = std::clamp(std::min(width / 720.0, height / 480.0), 0.5, 4.0);
  const double tick_font = 11.0 * scale;
  const double label_font = 13.0 * scale;
  const double title_font = 15.0 * scale;
  const double legend_font = 11.0 * scale;
  const double pad = 8.0 * scale;
  const double tick_len = 5.0 * scale;

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Data ranges over the finite values only. x spans every finite x, also where y is
  // undefined, so that plots of one sweep share their x axis whatever their gaps.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  bool any_x = false, any_y = false;
  for (const auto& s : spec.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t j = 0; j < n; ++j) {
      if (!std::isfinite(s.x[j])) {
        continue;
      }
      x_lo = std::min(x_lo, s.x[j]);
      x_hi = std::max(x_hi, s.x[j]);
      any_x = true;
      if (!std::isfinite(s.y[j])) {
        continue;
      }
      y_lo = std::min(y_lo, s.y[j]);
      y_hi = std::max(y_hi, s.y[j]);
      any_y = true;
    }
  }

  // The x axis takes in the markers, with a little room beyond one at its end, so that its line
  // is not hidden under the frame.
  const double data_span = any_x ? x_hi - x_lo : 0.0;
  for (const PlotMarker& m : spec.x_markers) {
    if (std::isfinite(m.x)) {
      const double room = any_x && data_span > 0.0 ? 0.03 * data_span : 0.0;
      if (!any_x || m.x - room < x_lo) {
        x_lo = m.x - room;
      }
      if (!any_x || m.x + room > x_hi) {
        x_hi = m.x + room;
      }
      any_x = true;
    }
  }

  bool has_legend = false;
  for (const auto& s : spec.series) {
    has_legend = has_legend || !s.label.empty();
  }

  // Legend entries: a swatch of the series' line style and its label.
  cairo_set_font_size(cr, legend_font);
  const double swatch = 28.0 * scale;
  const double row_h = legend_font * 1.45;
  double text_w = 0.0;
  for (const auto& s : spec.series) {
    text_w = std::max(text_w, TextWidth(cr, s.label));
  }
  const double entry_w = swatch + 0.75 * pad + text_w;
  const std::size_t n_entries = has_legend ? spec.series.size() : 0;

  // Title, shrunk to fit the width.
  double title_size = title_font;
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, title_size);
  if (const double tw = TextWidth(cr, spec.title); tw > width - 2 * pad && tw > 0.0) {
    title_size *= std::max(0.3, (width - 2 * pad) / tw);
  }
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  const double top = spec.title.empty() ? pad * 1.5 : pad * 1.5 + title_size * 1.4;
  const double base_bottom = pad + tick_len + tick_font * 1.4 +
                             (spec.x_label.empty() ? 0.0 : label_font * 1.5) + 0.5 * pad;
  // Leave room for the last x tick label to stick out past the axis end.
  const double right = pad + 2.5 * tick_font;

  // The y tick labels' width sets the left margin and depends on the y axis, which depends on
  // the plot height; the height does not depend on the labels, so go height -> y axis -> left
  // margin -> width -> x axis. `extra_bottom` is room for a legend under the plot.
  struct Layout {
    Box box;
    Axis ax, ay;
  };
  auto make_layout = [&](double extra_bottom) {
    Layout l;
    const double plot_h = std::max(1.0, height - top - base_bottom - extra_bottom);
    // About one y tick per 50 px and one x tick per 70 px of plot (x labels are wider).
    l.ay = MakeAxis(y_lo, y_hi, any_y, std::clamp(static_cast<int>(plot_h / 50.0), 2, 10), false,
                    spec.y_counts ? 1.0 : 0.0);
    cairo_set_font_size(cr, tick_font);
    double y_tick_w = 0.0;
    for (double t : l.ay.ticks) {
      y_tick_w = std::max(y_tick_w, TextWidth(cr, FormatTick(t, l.ay)));
    }
    const double left =
        pad + (spec.y_label.empty() ? 0.0 : label_font * 1.6) + y_tick_w + tick_len + 0.5 * pad;
    l.box = Box{left, top, std::max(left + 1.0, width - right), top + plot_h};
    const int x_ticks = std::clamp(static_cast<int>(l.box.width() / 70.0), 2, 12);
    l.ax = MakeAxis(x_lo, x_hi, any_x, x_ticks, true);
    return l;
  };

  // The legend goes inside a corner of the plot that no curve passes through, with a frame;
  // when every corner is crossed, it goes under the plot in as many columns as fit, which
  // costs less of the curves' room than a column at the side.
  Layout lay = make_layout(0.0);
  std::vector<std::array<double, 2>> entry_at;  // left end of the swatch, text centre line
  bool framed = false;
  double frame_x = 0.0, frame_y = 0.0, frame_w = 0.0, frame_h = 0.0;
  if (n_entries > 0) {
    const double inset = 0.75 * pad;
    frame_w = pad + entry_w + pad;
    frame_h = 0.5 * pad + row_h * static_cast<double>(n_entries) + 0.5 * pad;
    const Box& b = lay.box;
    if (frame_w + 2 * inset <= b.width() && frame_h + 2 * inset <= b.height()) {
      auto pts = CurvePixels(spec, lay.ax, lay.ay, b);
      // The markers' lines and labels are kept clear too.
      for (const MarkerPlace& m : PlaceMarkers(cr, spec, lay.ax, b, legend_font, pad)) {
        for (double y = b.y0; y <= b.y1; y += 3.0) {
          pts.push_back({m.x, y});
        }
        for (double x = m.label.x0; x <= m.label.x1; x += 3.0) {
          pts.push_back({x, m.label.y0});
          pts.push_back({x, m.label.y1});
        }
      }
      const double m = 3.0 * scale;  // clearance, so a curve does not graze the frame
      const std::array<std::array<double, 2>, 4> corners{
          {{b.x1 - inset - frame_w, b.y0 + inset},
           {b.x0 + inset, b.y0 + inset},
           {b.x1 - inset - frame_w, b.y1 - inset - frame_h},
           {b.x0 + inset, b.y1 - inset - frame_h}}};
      for (const auto& c : corners) {
        const bool clear = std::none_of(pts.begin(), pts.end(), [&](const auto& p) {
          return p[0] >= c[0] - m && p[0] <= c[0] + frame_w + m && p[1] >= c[1] - m &&
                 p[1] <= c[1] + frame_h + m;
        });
        if (clear) {
          framed = true;
          frame_x = c[0];
          frame_y = c[1];
          break;
        }
      }
    }
    if (framed) {
      for (std::size_t i = 0; i < n_entries; ++i) {
        entry_at.push_back(
            {frame_x + pad, frame_y + 0.5 * pad + row_h * (static_cast<double>(i) + 0.5)});
      }
    } else {
      const double col_w = entry_w + 1.5 * pad;
      const std::size_t cols = std::clamp<std::size_t>(
          static_cast<std::size_t>(std::max(0.0, (width - 2 * pad) / col_w)), 1, n_entries);
      const std::size_t rows = (n_entries + cols - 1) / cols;
      const double block_h = row_h * static_cast<double>(rows) + 0.5 * pad;
      lay = make_layout(block_h);
      const double block_w = col_w * static_cast<double>(cols) - 1.5 * pad;
      const double x0 = std::max(pad, 0.5 * (width - block_w));
      const double y0 = height - block_h - 0.25 * pad;
      for (std::size_t i = 0; i < n_entries; ++i) {
        const std::size_t row = i / cols, col = i % cols;  // entries fill the rows in turn
        entry_at.push_back(
            {x0 + col_w * static_cast<double>(col), y0 + row_h * (static_cast<double>(row) + 0.5)});
      }
    }
  }
  const Box& box = lay.box;
  const Axis& ax = lay.ax;
  const Axis& ay = lay.ay;

  auto px = [&](double x) { return box.x0 + Fraction(ax, x) * box.width(); };
  auto py = [&](double y) { return box.y1 - Fraction(ay, y) * box.height(); };
  // Axis-aligned hairlines land on pixel centres so they stay one pixel sharp in the PNG.
  auto crisp = [](double v) { return std::floor(v) + 0.5; };

  // Grid.
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
  for (double t : ax.ticks) {
    cairo_move_to(cr, crisp(px(t)), box.y0);
    cairo_line_to(cr, crisp(px(t)), box.y1);
  }
  for (double t : ay.ticks) {
    cairo_move_to(cr, box.x0, crisp(py(t)));
    cairo_line_to(cr, box.x1, crisp(py(t)));
  }
  cairo_stroke(cr);

  // The markers' lines, dashed, under the curves.
  const std::vector<MarkerPlace> markers = PlaceMarkers(cr, spec, ax, box, legend_font, pad);
  for (const MarkerPlace& m : markers) {
    const Rgb& c = MarkerColour(m.index);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, 1.6 * scale);
    const double dash[] = {7.0 * scale, 4.0 * scale};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, m.x, box.y0);
    cairo_line_to(cr, m.x, box.y1);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }

  // Curves, clipped to the plot (grown by a marker's radius, so a point on the x range's end
  // shows whole) so that nothing is drawn over the tick labels.
  const double line_width = 1.8 * scale;
  const double marker_r = 2.2 * line_width;
  cairo_save(cr);
  cairo_rectangle(cr, box.x0 - marker_r, box.y0 - marker_r, box.width() + 2 * marker_r,
                  box.height() + 2 * marker_r);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    SetSeriesStyle(cr, i, line_width);
    // A finite point with no finite neighbour would draw nothing as a line: mark it.
    std::vector<std::array<double, 2>> lone;
    std::size_t run = 0;  // points in the current unbroken run
    for (std::size_t j = 0; j <= n; ++j) {
      const bool ok = j < n && std::isfinite(s.x[j]) && std::isfinite(s.y[j]);
      if (!ok) {
        if (run == 1) {
          double cx = 0, cy = 0;
          cairo_get_current_point(cr, &cx, &cy);
          lone.push_back({cx, cy});
        }
        run = 0;
        continue;
      }
      if (run == 0) {
        cairo_move_to(cr, px(s.x[j]), py(s.y[j]));
      } else {
        cairo_line_to(cr, px(s.x[j]), py(s.y[j]));
      }
      ++run;
    }
    cairo_stroke(cr);
    for (const auto& p : lone) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, p[0], p[1], marker_r, 0, 2 * std::numbers::pi);
    }
    cairo_fill(cr);
  }
  cairo_restore(cr);
  cairo_set_dash(cr, nullptr, 0, 0);

  // Frame and ticks.
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, crisp(box.x0), crisp(box.y0), std::round(box.width()),
                  std::round(box.height()));
  for (double t : ax.ticks) {
    cairo_move_to(cr, crisp(px(t)), crisp(box.y1));
    cairo_line_to(cr, crisp(px(t)), crisp(box.y1) + tick_len);
  }
  for (double t : ay.ticks) {
    cairo_move_to(cr, crisp(box.x0), crisp(py(t)));
    cairo_line_to(cr, crisp(box.x0) - tick_len, crisp(py(t)));
  }
  cairo_stroke(cr);

  cairo_set_font_size(cr, tick_font);
  for (double t : ax.ticks) {
    DrawText(cr, FormatTick(t, ax), px(t), box.y1 + tick_len + 0.4 * pad + tick_font, 0.5, false);
  }
  for (double t : ay.ticks) {
    DrawText(cr, FormatTick(t, ay), box.x0 - tick_len - 0.5 * pad, py(t), 1.0, true);
  }

  // Axis labels and title.
  cairo_set_font_size(cr, label_font);
  if (!spec.x_label.empty()) {
    DrawText(cr, spec.x_label, 0.5 * (box.x0 + box.x1),
             box.y1 + tick_len + 0.4 * pad + tick_font * 1.4 + label_font * 1.1, 0.5, false);
  }
  if (!spec.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, pad + label_font * 0.9, 0.5 * (box.y0 + box.y1));
    cairo_rotate(cr, -std::numbers::pi / 2);
    DrawText(cr, spec.y_label, 0.0, 0.0, 0.5, false);
    cairo_restore(cr);
  }
  if (!spec.title.empty()) {
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, title_size);
    DrawText(cr, spec.title, 0.5 * width, pad + title_size * 1.05, 0.5, false);
    cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }

  // The markers' labels, on a white ground.
  cairo_set_font_size(cr, legend_font);
  for (const MarkerPlace& m : markers) {
    const Box& b = m.label;
    cairo_rectangle(cr, b.x0, b.y0, b.width(), b.height());
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill(cr);
    const Rgb& c = MarkerColour(m.index);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    DrawText(cr, spec.x_markers[m.index].label, b.x0 + 0.25 * pad, 0.5 * (b.y0 + b.y1), 0.0, true);
  }

  // Legend.
  if (framed) {
    cairo_rectangle(cr, crisp(frame_x), crisp(frame_y), std::round(frame_w), std::round(frame_h));
    cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  cairo_set_font_size(cr, legend_font);
  for (std::size_t i = 0; i < entry_at.size(); ++i) {
    const auto [ex, ey] = entry_at[i];
    SetSeriesStyle(cr, i, line_width);
    cairo_move_to(cr, ex, ey);
    cairo_line_to(cr, ex + swatch, ey);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    DrawText(cr, spec.series[i].label, ex + swatch + 0.75 * pad, ey, 0.0, true);
  }
}

}  // namespace

namespace detail {
namespace {

// Rendering goes to memory first so that the file is written in one place, atomically, with
// one error path for both formats.
cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string Lowercase(std::string s) {
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

}  // namespace

// 1, 2 or 5 times a power of ten: the step that gives about `target` intervals over `span`.
double NiceStep(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / mag;
  const double nice = m < 1.5 ? 1.0 : (m < 3.5 ? 2.0 : (m < 7.5 ? 5.0 : 10.0));
  return nice * mag;
}

// Tick label with just the decimals the step needs (0.25 steps never occur: steps are 1, 2, 5
// times a power of ten, so -log10(step) decimals suffice).
std::string FormatTick(double v, const Axis& axis) {
  char buf[64];
  const double mag = std::max(std::abs(axis.lo), std::abs(axis.hi));
  if (axis.step > 0.0) {
    if (std::abs(v) < 1e-9 * axis.step) {
      v = 0.0;  // no "-0" or "1e-17" at the origin
    }
    const int k = static_cast<int>(std::floor(std::log10(axis.step) + 1e-9));
    if (mag < 1e6 && k >= -6) {
      std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -k), v);
      return buf;
    }
    const int digits = std::clamp(static_cast<int>(std::floor(std::log10(mag))) - k + 1, 1, 17);
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double TextWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Draws `s` with its anchor at (x, y): h_align 0 left, 0.5 centre, 1 right; the baseline is
// placed so that the text's cap height is centred on y when v_centre is set.
void DrawText(cairo_t* cr, const std::string& s, double x, double y, double h_align,
              bool v_centre) {
  const double w = TextWidth(cr, s);
  // Cap height ~ 0.72 em of the sans faces; the font ascent includes accents and is too tall.
  cairo_matrix_t font;
  cairo_get_font_matrix(cr, &font);
  const double baseline = v_centre ? y + 0.36 * font.yy : y;
  cairo_move_to(cr, x - h_align * w, baseline);
  cairo_show_text(cr, s.c_str());
}

void UnhintedMetrics(cairo_t* cr) {
  cairo_font_options_t* opts = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(opts, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, opts);
  cairo_font_options_destroy(opts);
}

ImageFormat ImageFormatOf(const fs::path& file, std::string_view what) {
  const std::string ext = Lowercase(file.extension().string());
  if (ext == ".svg") {
    return ImageFormat::kSvg;
  }
  if (ext == ".png") {
    return ImageFormat::kPng;
  }
  throw std::invalid_argument(std::string(what) + " file '" + file.string() +
                              "' must end in .svg or .png (got '" + file.extension().string() +
                              "')");
}

void WriteCairoImage(const fs::path& file, ImageFormat format, int width_px, int height_px,
                     std::string_view what,
                     const std::function<void(cairo_t*, double, double)>& render) {
  auto fail = [&](const std::string& why) {
    throw std::runtime_error("cannot write " + std::string(what) + " '" + file.string() +
                             "': " + why);
  };
  const double w = width_px, h = height_px;
  std::string bytes;
  if (format == ImageFormat::kSvg) {
    SurfacePtr surface(cairo_svg_surface_create_for_stream(AppendToString, &bytes, w, h));
    // cairo 1.16 labels the size in pt by default, which a browser shows 4/3 larger than the
    // PNG; px matches width_px x height_px.
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    {
      CairoPtr cr(cairo_create(surface.get()));
      UnhintedMetrics(cr.get());
      render(cr.get(), w, h);
      if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
        fail(cairo_status_to_string(cairo_status(cr.get())));
      }
    }
    // The SVG is only complete once the surface is finished; errors surface here.
    cairo_surface_finish(surface.get());
    if (const cairo_status_t st = cairo_surface_status(surface.get()); st != CAIRO_STATUS_SUCCESS) {
      fail(cairo_status_to_string(st));
    }
  } else {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
    if (const cairo_status_t st = cairo_surface_status(surface.get()); st != CAIRO_STATUS_SUCCESS) {
      fail(cairo_status_to_string(st));
    }
    {
      CairoPtr cr(cairo_create(surface.get()));
      UnhintedMetrics(cr.get());
      render(cr.get(), w, h);
      if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
        fail(cairo_status_to_string(cairo_status(cr.get())));
      }
    }
    cairo_surface_flush(surface.get());
    if (const cairo_status_t st =
            cairo_surface_write_to_png_stream(surface.get(), AppendToString, &bytes);
        st != CAIRO_STATUS_SUCCESS) {
      fail(cairo_status_to_string(st));
    }
    cairo_surface_finish(surface.get());
    if (const cairo_status_t st = cairo_surface_status(surface.get()); st != CAIRO_STATUS_SUCCESS) {
      fail(cairo_status_to_string(st));
    }
  }
  WriteFileAtomically(file, bytes);
}

}  // namespace detail

void WritePlot(const PlotSpec& spec, const std::filesystem::path& file) {
  const detail::ImageFormat format = detail::ImageFormatOf(file, "plot");
  if (spec.width_px < 1 || spec.width_px > kMaxSidePx || spec.height_px < 1 ||
      spec.height_px > kMaxSidePx) {
    throw std::invalid_argument("plot size must be 1 to " + std::to_string(kMaxSidePx) +
                                " pixels a side, got " + std::to_string(spec.width_px) + " x " +
                                std::to_string(spec.height_px));
  }
  for (const auto& s : spec.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("plot series '" + s.label + "' has " +
                                  std::to_string(s.x.size()) + " x values but " +
                                  std::to_string(s.y.size()) + " y values");
    }
  }
  detail::WriteCairoImage(file, format, spec.width_px, spec.height_px, "plot",
                          [&](cairo_t* cr, double w, double h) { Render(cr, spec, w, h); });
}

}  // namespace holdfast
