#include "holdfast/io/gripper_picture.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/cairo_util.h"
#include "text/number_text.h"

namespace holdfast {
namespace {

using detail::Axis;
using detail::DrawText;
using detail::FormatTick;
using detail::NiceStep;
using detail::Rgb;
using detail::TextWidth;
using Vec = Eigen::Vector2d;

constexpr double kPi = std::numbers::pi;
// Points that turn the normal through a corner of the lip (the round join of the fence).

constexpr Rgb kInk{0.13, 0.13, 0.13};
constexpr Rgb kWarn{0.84, 0.15, 0.16};      // negative pressure: the lip lifts
constexpr Rgb kLoad{0.12, 0.47, 0.71};      // the tangential load and Tz
constexpr Rgb kKColour{0.58, 0.40, 0.74};   // the rotation point K
constexpr Rgb kMinColour{1.0, 0.50, 0.05};  // the lowest-pressure point
constexpr Rgb kRegion{0.17, 0.63, 0.17};    // the allowed region of the cups' centres
constexpr double kRegionAlpha = 0.22;       // its fill, over the face

void SetColour(cairo_t* cr, const Rgb& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

// Viridis (matplotlib), sampled at 0, 0.1, ..., 1: perceptually uniform, readable in grey and
// for the common colour deficiencies; dark is low pressure, near lift-off.
constexpr std::array<Rgb, 11> kViridis{{{0.267, 0.005, 0.329},
                                        {0.282, 0.141, 0.459},
                                        {0.255, 0.267, 0.529},
                                        {0.208, 0.373, 0.553},
                                        {0.165, 0.471, 0.557},
                                        {0.129, 0.569, 0.549},
                                        {0.133, 0.659, 0.518},
                                        {0.267, 0.749, 0.439},
                                        {0.478, 0.820, 0.318},
                                        {0.741, 0.875, 0.149},
                                        {0.993, 0.906, 0.144}}};

Rgb Viridis(double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 10.0;
  const int i = std::min(static_cast<int>(t), 9);
  const double u = t - i;
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  return {a.r + u * (b.r - a.r), a.g + u * (b.g - a.g), a.b + u * (b.b - a.b)};
}

// The colour of pressure p on the scale [c_lo, c_hi] (0 <= c_lo < c_hi): viridis for p >= 0,
// the warning colour below zero.
Rgb PressureColour(double p, double c_lo, double c_hi) {
  return p < 0.0 ? kWarn : Viridis((p - c_lo) / (c_hi - c_lo));
}

// A vacuum level, fraction of p_atm, with three decimals.
std::string Level(double v) {
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  return text::Fixed(v, 3);
}

std::string CupLabel(const Cup& cup, int i) {
  return cup.name.empty() ? "cup " + std::to_string(i) : std::to_string(i) + ": " + cup.name;
}

/// Everything the picture places, in model metres, and the mapping to pixels.
struct View {
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // m
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;          // plot box, px
  double px_per_m = 1;
  [[nodiscard]] std::array<double, 2> Px(const Vec& p) const {
    return {x0 + (p.x() - x_lo) * px_per_m, y1 - (p.y() - y_lo) * px_per_m};
  }
  [[nodiscard]] bool Inside(const Vec& p) const {
    return p.x() >= x_lo && p.x() <= x_hi && p.y() >= y_lo && p.y() <= y_hi;
  }
};

void MoveTo(cairo_t* cr, const View& v, const Vec& p) {
  const auto q = v.Px(p);
  cairo_move_to(cr, q[0], q[1]);
}
void LineTo(cairo_t* cr, const View& v, const Vec& p) {
  const auto q = v.Px(p);
  cairo_line_to(cr, q[0], q[1]);
}

// A filled arrowhead with its tip at (x, y) pointing along (dx, dy) (px, any length).
void ArrowHead(cairo_t* cr, double x, double y, double dx, double dy, double len) {
  const double n = std::hypot(dx, dy);
  if (!(n > 0)) {
    return;
  }
  dx /= n;
  dy /= n;
  const double w = 0.38 * len;
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x - len * dx - w * dy, y - len * dy + w * dx);
  cairo_line_to(cr, x - len * dx + w * dy, y - len * dy - w * dx);
  cairo_close_path(cr);
  cairo_fill(cr);
}

// Marker shapes, centred at (x, y) with size r (px); shared by the plot and the legend.
enum class Marker { kCentroid, kMinimum, kLiftsFirst, kK, kG };

void DrawMarker(cairo_t* cr, Marker m, double x, double y, double r, double lw) {
  cairo_save(cr);
  cairo_new_path(cr);  // no line from the end of a label to the first arc
  cairo_set_line_width(cr, lw);
  cairo_set_dash(cr, nullptr, 0, 0);
  switch (m) {
    case Marker::kCentroid:  // a cross-hair, as on a drawing's centre mark
      SetColour(cr, kInk);
      cairo_move_to(cr, x - r, y);
      cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x, y + r);
      cairo_stroke(cr);
      cairo_arc(cr, x, y, 0.45 * r, 0, 2 * kPi);
      cairo_stroke(cr);
      break;
    case Marker::kMinimum:  // a downward triangle: where the lip lifts first
      cairo_move_to(cr, x, y + r);
      cairo_line_to(cr, x - 0.95 * r, y - 0.65 * r);
      cairo_line_to(cr, x + 0.95 * r, y - 0.65 * r);
      cairo_close_path(cr);
      SetColour(cr, kMinColour);
      cairo_fill_preserve(cr);
      SetColour(cr, kInk);
      cairo_stroke(cr);
      break;
    case Marker::kLiftsFirst:  // a hollow diamond
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + r);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      SetColour(cr, kMinColour);
      cairo_set_line_width(cr, 1.6 * lw);
      cairo_stroke(cr);
      break;
    case Marker::kK:  // a circled cross
      cairo_arc(cr, x, y, r, 0, 2 * kPi);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill_preserve(cr);
      SetColour(cr, kKColour);
      cairo_set_line_width(cr, 1.5 * lw);
      cairo_stroke(cr);
      cairo_move_to(cr, x - 0.7 * r, y - 0.7 * r);
      cairo_line_to(cr, x + 0.7 * r, y + 0.7 * r);
      cairo_move_to(cr, x - 0.7 * r, y + 0.7 * r);
      cairo_line_to(cr, x + 0.7 * r, y - 0.7 * r);
      cairo_stroke(cr);
      break;
    case Marker::kG:  // the centre-of-mass symbol: a circle with two filled quadrants
      cairo_arc(cr, x, y, r, 0, 2 * kPi);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill(cr);
      SetColour(cr, kInk);
      for (int q : {0, 2}) {
        cairo_move_to(cr, x, y);
        cairo_arc(cr, x, y, r, q * kPi / 2, (q + 1) * kPi / 2);
        cairo_close_path(cr);
        cairo_fill(cr);
      }
      cairo_arc(cr, x, y, r, 0, 2 * kPi);
      cairo_stroke(cr);
      break;
  }
  cairo_restore(cr);
}

// Text with a white halo, so that a label stays readable over the fence and the grid; moved
// inside the plot box where it would stick out of it.
void HaloText(cairo_t* cr, const View& v, const std::string& s, double x, double y, double h_align,
              const Rgb& colour, double halo) {
  const double w = TextWidth(cr, s);
  cairo_matrix_t font;
  cairo_get_font_matrix(cr, &font);
  const double m = 0.5 * halo + 1.0;
  const double left = std::clamp(x - h_align * w, v.x0 + m, std::max(v.x0 + m, v.x1 - m - w));
  const double baseline =
      std::clamp(y + 0.36 * font.yy, v.y0 + m + 0.75 * font.yy, std::max(v.y0, v.y1 - m));
  cairo_move_to(cr, left, baseline);
  cairo_text_path(cr, s.c_str());
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_set_line_width(cr, halo);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke_preserve(cr);
  cairo_restore(cr);
  SetColour(cr, colour);
  cairo_fill(cr);
}

/// A grid of ticks at `step` (m) over [lo, hi] (m), labelled in mm.
Axis MmAxis(double lo, double hi, double step) {
  Axis axis;
  axis.lo = lo * 1e3;
  axis.hi = hi * 1e3;
  axis.step = step * 1e3;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && axis.ticks.size() < 200; k += 1.0) {
    axis.ticks.push_back(k * axis.step);
  }
  return axis;
}

/// The numbers the picture shows, gathered once.
struct Scene {
  std::vector<std::vector<FencePoint>> fences;  // per cup
  double size = 1.0;                            // larger side of the lips' bounding box, m
  Vec lips_lo, lips_hi;                         // the lips' bounding box, m
  double scale = 0.0;                           // fence scale, m per N/m
  double p_lo = 0.0, p_hi = 1.0;                // colour bar range, N/m
  // Where viridis starts, N/m: the lowest positive pressure, so that the colours spread over
  // the pressures there are (0 when some pressure is negative).
  double c_lo = 0.0;
  double p_abs_max = 0.0;  // largest |p|, N/m
  FencePoint p_max_point;  // where p is largest
  bool any_negative = false;
};

Scene MakeScene(const Gripper& gripper, const CaseResult& result,
                const GripperPictureOptions& options) {
  Scene s;
  const auto& cups = gripper.cups();
  // First at unit scale for the pressures and the size, then the tips at the chosen scale.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  s.lips_lo = Vec(kInf, kInf);
  s.lips_hi = Vec(-kInf, -kInf);
  double p_min = kInf, p_max = -kInf;
  for (const Cup& cup : cups) {
    auto fence =
        FencePolyline(cup.lip, result.field, cup.stiffness, 0.0, options.samples_per_piece);
    for (const auto& f : fence) {
      s.lips_lo = s.lips_lo.cwiseMin(f.base);
      s.lips_hi = s.lips_hi.cwiseMax(f.base);
      p_min = std::min(p_min, f.p);
      if (f.p > p_max) {
        p_max = f.p;
        s.p_max_point = f;
      }
    }
    s.fences.push_back(std::move(fence));
  }
  s.size = std::max((s.lips_hi - s.lips_lo).maxCoeff(), 1e-9);
  s.p_abs_max = std::max(std::abs(p_min), std::abs(p_max));
  if (!std::isfinite(s.p_abs_max)) {
    s.p_abs_max = 0.0;
  }
  s.any_negative = p_min < 0.0;
  double smallest_cup = kInf;
  for (const Cup& cup : cups) {
    smallest_cup = std::min(smallest_cup, cup.lip.Radius());
  }
  const double reach =
      std::min(options.fence_fraction * s.size, options.fence_cup_fraction * smallest_cup);
  s.scale = s.p_abs_max > 0.0 ? reach / s.p_abs_max : 0.0;
  for (auto& fence : s.fences) {
    for (auto& f : fence) {
      f.tip = f.base + s.scale * f.p * f.normal;
    }
  }
  s.p_max_point.tip = s.p_max_point.base + s.scale * s.p_max_point.p * s.p_max_point.normal;
  s.p_hi = p_max > 0.0 && std::isfinite(p_max) ? p_max : 1.0;
  // The bar spans the pressures there are, down to zero for one of about constant pressure.
  const bool spread = std::isfinite(p_min) && p_min > 0.0 && p_min < 0.98 * s.p_hi;
  s.c_lo = spread ? p_min : 0.0;
  s.p_lo = std::isfinite(p_min) ? std::min(p_min, s.c_lo) : 0.0;
  return s;
}

// Where segments a0-a1 and b0-b1 cross, if they do.
std::optional<Vec> Crossing(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
  const Vec r = a1 - a0, q = b1 - b0;
  const double d = r.x() * q.y() - r.y() * q.x();
  if (d == 0.0) {
    return std::nullopt;
  }
  const Vec w = b0 - a0;
  const double t = (w.x() * q.y() - w.y() * q.x()) / d;
  const double u = (w.x() * r.y() - w.y() * r.x()) / d;
  if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) {
    return std::nullopt;
  }
  return a0 + t * r;
}

// The fence's outline as drawn: the tips in order, except that where the fences of two edges
// cross at a corner without a round join (FencePolyline adds none on the inside of a turn),
// the two tails beyond the crossing are cut off. Closed: the last point joins the first. Each
// point comes with the pressure it stands for, N/m.
std::vector<std::pair<Vec, double>> FenceOutline(const std::vector<FencePoint>& fence) {
  const int n = static_cast<int>(fence.size());
  std::vector<bool> cut(n, false);
  std::vector<std::optional<Vec>> crossing_after(n);
  const int window = std::max(1, n / 3);
  auto seg = [&](int i) { return std::array<Vec, 2>{fence[i % n].tip, fence[(i + 1) % n].tip}; };
  for (int c = 0; c < n; ++c) {
    const FencePoint& a = fence[c];
    const FencePoint& b = fence[(c + 1) % n];
    if (a.base != b.base || a.normal.dot(b.normal) > std::cos(kPi / kFenceCornerSteps) + 1e-9) {
      continue;  // not a corner, or one with a round join
    }
    bool found = false;
    for (int di = 1; di <= window && !found; ++di) {
      for (int dj = 1; dj <= window && !found; ++dj) {
        const int i = c - di + n, j = c + dj;  // segments i and j, on either side of c
        const auto si = seg(i), sj = seg(j);
        if (const auto x = Crossing(si[0], si[1], sj[0], sj[1])) {
          for (int k = i + 1; k <= j; ++k) {
            cut[k % n] = true;
          }
          crossing_after[i % n] = *x;
          found = true;
        }
      }
    }
  }
  std::vector<std::pair<Vec, double>> out;
  for (int k = 0; k < n; ++k) {
    if (!cut[k]) {
      out.emplace_back(fence[k].tip, fence[k].p);
    }
    if (crossing_after[k]) {
      out.emplace_back(*crossing_after[k], fence[k].p);
    }
  }
  return out;
}

// The fence of one cup: the band between lip and tips filled by the colour of p (split where p
// changes sign, so each part takes its own colour), normal ticks like the paper's elementary
// forces, the outline of the tips, then the lip on top.
void DrawFence(cairo_t* cr, const View& v, const Scene& s, const std::vector<FencePoint>& fence,
               double lw) {
  const std::size_t n = fence.size();
  if (n < 2) {
    return;
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  auto quad = [&](const Vec& b0, const Vec& t0, const Vec& t1, const Vec& b1, double p) {
    MoveTo(cr, v, b0);
    LineTo(cr, v, t0);
    LineTo(cr, v, t1);
    LineTo(cr, v, b1);
    cairo_close_path(cr);
    const Rgb c = PressureColour(p, s.c_lo, s.p_hi);
    SetColour(cr, c, p < 0 ? 0.55 : 0.9);
    // Filled and stroked with the same colour: neighbouring quads then meet without the
    // anti-aliasing seams of fill alone.
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const FencePoint& a = fence[i];
    const FencePoint& b = fence[(i + 1) % n];
    if ((a.p < 0) != (b.p < 0) && a.p != b.p) {
      const double t = a.p / (a.p - b.p);  // p is affine along the chord
      const Vec z = a.base + t * (b.base - a.base);
      quad(a.base, a.tip, z, z, a.p);
      quad(z, z, b.tip, b.base, b.p);
    } else {
      quad(a.base, a.tip, b.tip, b.base, 0.5 * (a.p + b.p));
    }
  }
  // Normal ticks about every 11 px of lip.
  cairo_set_line_width(cr, 0.7 * lw);
  double run = 1e9;
  for (std::size_t i = 0; i < n; ++i) {
    const FencePoint& f = fence[i];
    if (i > 0) {
      run += (f.base - fence[i - 1].base).norm() * v.px_per_m;
    }
    if (run < 11.0) {
      continue;
    }
    run = 0.0;
    MoveTo(cr, v, f.base);
    LineTo(cr, v, f.tip);
    SetColour(cr, f.p < 0 ? kWarn : kInk, 0.45);
    cairo_stroke(cr);
  }
  // The tips' outline: dark where p > 0, the warning colour where the lip lifts.
  cairo_set_line_width(cr, lw);
  const auto outline = FenceOutline(fence);
  for (std::size_t i = 0; i < outline.size(); ++i) {
    const auto& [a, pa] = outline[i];
    const auto& [b, pb] = outline[(i + 1) % outline.size()];
    MoveTo(cr, v, a);
    LineTo(cr, v, b);
    SetColour(cr, std::min(pa, pb) < 0 ? kWarn : kInk, 0.9);
    cairo_stroke(cr);
  }
  // The lip.
  MoveTo(cr, v, fence[0].base);
  for (std::size_t i = 1; i < n; ++i) {
    LineTo(cr, v, fence[i].base);
  }
  cairo_close_path(cr);
  SetColour(cr, {0, 0, 0});
  cairo_set_line_width(cr, 2.0 * lw);
  cairo_stroke(cr);
}

// Legend rows: a symbol drawer and its text.
struct LegendRow {
  std::function<void(cairo_t*, double x, double y, double w)> symbol;
  std::string text;
};

void RingPath(cairo_t* cr, const View& v, const Ring& ring) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    i == 0 ? MoveTo(cr, v, ring[i]) : LineTo(cr, v, ring[i]);
  }
  cairo_close_path(cr);
}

// The face under the lips: material light grey, holes left white, keep-outs hatched red.
void DrawFace(cairo_t* cr, const View& v, const Face& face, double lw) {
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  RingPath(cr, v, face.outer);
  for (const auto& h : face.holes) {
    RingPath(cr, v, h);
  }
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.95);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.45, 0.45, 0.5);
  cairo_set_line_width(cr, lw);
  cairo_stroke(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  for (const auto& k : face.keep_outs) {
    RingPath(cr, v, k);
    cairo_set_source_rgba(cr, 0.85, 0.2, 0.2, 0.12);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.8, 0.25, 0.25);
    const double dash[] = {4.0 * lw, 3.0 * lw};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  if (face.envelope.size() >= 3) {  // the gripper envelope: a blue dash-dot outline
    RingPath(cr, v, face.envelope);
    cairo_set_source_rgb(cr, 0.15, 0.35, 0.8);
    const double dash[] = {8.0 * lw, 3.0 * lw, 1.5 * lw, 3.0 * lw};
    cairo_set_dash(cr, dash, 4, 0);
    cairo_set_line_width(cr, 1.2 * lw);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

// The allowed region of the centres: a translucent fill (holes left out) with a thin outline.
void DrawRegion(cairo_t* cr, const View& v, const PlacementRegion& region, double lw) {
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const auto& c : region.components) {
    cairo_new_path(cr);
    RingPath(cr, v, c.outer);
    for (const auto& h : c.holes) {
      RingPath(cr, v, h);
    }
    SetColour(cr, kRegion, kRegionAlpha);
    cairo_fill_preserve(cr);
    SetColour(cr, kRegion, 0.85);
    cairo_set_line_width(cr, 0.6 * lw);
    cairo_stroke(cr);
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
}

// A cup's centre (the point the region constrains): a small dot of the region's colour.
void DrawCentre(cairo_t* cr, double x, double y, double r, double lw) {
  cairo_new_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * kPi);
  SetColour(cr, kRegion);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 0.5 * lw);
  cairo_stroke(cr);
}

void Render(cairo_t* cr, double width, double height, const Gripper& gripper,
            const CaseResult& result, double vacuum_level,
            const std::optional<Eigen::Vector3d>& com, const GripperPictureOptions& options) {
  // Sizes follow the picture; 1000 x 760 is the design size.
  const double sc = std::clamp(std::min(width / 1000.0, height / 760.0), 0.4, 4.0);
  const double tick_font = 11.5 * sc, label_font = 13.0 * sc, title_font = 16.0 * sc;
  const double sub_font = 12.5 * sc, legend_font = 11.5 * sc, mark_font = 11.5 * sc;
  const double pad = 10.0 * sc, tick_len = 5.0 * sc, lw = 1.1 * sc;
  const double marker_r = 6.0 * sc;

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  const Scene s = MakeScene(gripper, result, options);
  const auto& cups = gripper.cups();
  const FrictionSolution& fr = result.friction;
  const Wrench& w = result.wrench;

  // What goes in the view: the lips with their fences, and the points of interest that lie
  // near them. A point far away (K of an almost pure translation, a tall part's G) would
  // shrink the gripper to a dot; it is shown by an arrow at the frame's edge instead.
  Vec lo = s.lips_lo, hi = s.lips_hi;
  for (const auto& fence : s.fences) {
    for (const auto& f : fence) {
      lo = lo.cwiseMin(f.tip);
      hi = hi.cwiseMax(f.tip);
    }
  }
  const Vec mid = 0.5 * (s.lips_lo + s.lips_hi);
  auto near = [&](const Vec& p) { return (p - mid).cwiseAbs().maxCoeff() <= 1.25 * s.size; };
  const Vec origin = Vec::Zero();
  const bool origin_near = near(origin);
  // The load is drawn at O when O is in view, else at the lips' centroid.
  const Vec load_at = origin_near ? origin : gripper.LipCentroid();
  std::vector<Vec> far_points;
  auto include = [&](const Vec& p) {
    if (near(p)) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  };
  include(load_at);
  if (options.face) {
    for (const auto& p : options.face->outer) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (options.region) {
    for (const auto& c : options.region->components) {
      for (const auto& p : c.outer) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
  }
  const bool has_k = fr.has_k() && fr.k.allFinite();
  if (has_k) {
    include(fr.k);
  }
  const bool has_g = com.has_value() && com->allFinite();
  const Vec g = has_g ? Vec(com->x(), com->y()) : Vec::Zero();
  if (has_g) {
    include(g);
  }
  // Room for the load arrow and the Tz arc around their anchor.
  const Vec ft(w.force.x(), w.force.y());
  const double ft_norm = ft.norm();
  const double arrow_len = 0.32 * s.size;
  const double tz_scale = std::max(ft_norm * s.size, std::abs(w.force.z()) * s.size);
  const bool has_ft = ft_norm > 1e-12 * std::max(w.force.norm(), 1e-300);
  const bool has_tz =
      std::abs(w.torque.z()) > 1e-12 * std::max(tz_scale, 1e-300) && std::abs(w.torque.z()) > 0.0;
  if (has_ft) {
    include(load_at + arrow_len * ft / ft_norm);
  }
  const double tz_r = 0.1 * s.size;
  if (has_tz) {
    include(load_at + Vec(tz_r, tz_r) * 1.3);
    include(load_at - Vec(tz_r, tz_r) * 1.3);
  }
  const Vec span = (hi - lo).cwiseMax(Vec(1e-9, 1e-9));
  lo -= 0.06 * span;
  hi += 0.06 * span;

  // Title and subtitle.
  const std::string title = "Lip pressure, load case '" + result.name + "'";
  std::string sub =
      "vl = " + Level(vacuum_level) + "   vl_min = " + Level(result.detachment.vl_min);
  if (fr.ok()) {
    sub += "   f_min = " + text::Fixed(fr.f_min, 3);
  } else {
    sub += fr.status == FrictionStatus::kLipsUnloaded
               ? std::string("   f_min undefined: the lip lifts")
               : "   f_min not found (" + std::string(ToString(fr.status)) + ")";
  }
  if (has_k) {
    sub += "   K = (" + text::Fixed(fr.k.x() * 1e3, 1) + ", " + text::Fixed(fr.k.y() * 1e3, 1) +
           ") mm";
  } else if (fr.ok() && fr.translation) {
    sub += "   K at infinity (translation)";
  }
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  double title_size = title_font;
  cairo_set_font_size(cr, title_size);
  if (const double tw = TextWidth(cr, title); tw > width - 2 * pad && tw > 0) {
    title_size *= std::max(0.3, (width - 2 * pad) / tw);
  }
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  double sub_size = sub_font;
  cairo_set_font_size(cr, sub_size);
  if (const double tw = TextWidth(cr, sub); tw > width - 2 * pad && tw > 0) {
    sub_size *= std::max(0.3, (width - 2 * pad) / tw);
  }
  const double top = pad + title_size * 1.35 + sub_size * 1.5 + pad;

  // The right-hand panel: colour bar, fence scale and legend.
  const double panel_w = 250.0 * sc;
  const double bottom = pad + tick_len + tick_font * 1.4 + label_font * 1.6;
  // The left margin holds the y tick labels, whose width depends on the ticks: estimate with
  // the widest label of the data range, then lay out.
  cairo_set_font_size(cr, tick_font);
  const double y_tick_w = std::max(TextWidth(cr, text::Fixed(lo.y() * 1e3 - 100, 0)),
                                   TextWidth(cr, text::Fixed(hi.y() * 1e3 + 100, 0))) +
                          TextWidth(cr, "0");
  const double left = pad + label_font * 1.6 + y_tick_w + tick_len + 0.5 * pad;
  const double avail_w = std::max(1.0, width - left - panel_w - 2 * pad);
  const double avail_h = std::max(1.0, height - top - bottom);

  // Equal axes: one px-per-metre, the range widened on the axis that has room to spare.
  View v;
  v.px_per_m = std::min(avail_w / (hi.x() - lo.x()), avail_h / (hi.y() - lo.y()));
  const double half_w = 0.5 * avail_w / v.px_per_m, half_h = 0.5 * avail_h / v.px_per_m;
  const Vec c = 0.5 * (lo + hi);
  v.x_lo = c.x() - half_w;
  v.x_hi = c.x() + half_w;
  v.y_lo = c.y() - half_h;
  v.y_hi = c.y() + half_h;
  v.x0 = left;
  v.x1 = left + avail_w;
  v.y0 = top;
  v.y1 = top + avail_h;
  const double step =
      NiceStep(std::max(v.x_hi - v.x_lo, v.y_hi - v.y_lo),
               std::clamp(static_cast<int>(std::max(avail_w, avail_h) / (85.0 * sc)), 2, 14));
  const Axis ax = MmAxis(v.x_lo, v.x_hi, step), ay = MmAxis(v.y_lo, v.y_hi, step);
  auto crisp = [](double z) { return std::floor(z) + 0.5; };

  // Grid, and the gripper axes through O a little darker.
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
  for (double t : ax.ticks) {
    const double x = crisp(v.Px(Vec(t * 1e-3, 0))[0]);
    cairo_move_to(cr, x, v.y0);
    cairo_line_to(cr, x, v.y1);
  }
  for (double t : ay.ticks) {
    const double y = crisp(v.Px(Vec(0, t * 1e-3))[1]);
    cairo_move_to(cr, v.x0, y);
    cairo_line_to(cr, v.x1, y);
  }
  cairo_stroke(cr);
  if (v.Inside(origin)) {
    const auto o = v.Px(origin);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    const double dash[] = {6.0 * sc, 3.0 * sc};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, crisp(o[0]), v.y0);
    cairo_line_to(cr, crisp(o[0]), v.y1);
    cairo_move_to(cr, v.x0, crisp(o[1]));
    cairo_line_to(cr, v.x1, crisp(o[1]));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }

  cairo_save(cr);
  if (options.face) {
    DrawFace(cr, v, *options.face, lw);
  }
  cairo_rectangle(cr, v.x0, v.y0, v.x1 - v.x0, v.y1 - v.y0);
  cairo_clip(cr);
  const bool has_region = options.region && !options.region->components.empty();
  if (has_region) {
    DrawRegion(cr, v, *options.region, lw);
  }

  for (const auto& fence : s.fences) {
    DrawFence(cr, v, s, fence, lw);
  }

  // Friction on the part at slip, f p t(P), every ~24 px of lip, a few px inside it.
  const bool draw_friction = options.show_friction && fr.status == FrictionStatus::kSolved &&
                             fr.f_min > 0.0 && s.scale > 0.0;
  bool friction_drawn = false;  // some arrow was long enough to draw: it goes in the legend
  if (draw_friction) {
    SetColour(cr, {0.35, 0.35, 0.35});
    cairo_set_line_width(cr, 1.1 * lw);
    for (const auto& fence : s.fences) {
      double run = 1e9;
      for (std::size_t i = 0; i < fence.size(); ++i) {
        const FencePoint& f = fence[i];
        if (i > 0) {
          run += (f.base - fence[i - 1].base).norm() * v.px_per_m;
        }
        if (run < 24.0 * sc || f.p <= 0.0) {
          continue;
        }
        run = 0.0;
        const Vec t = FrictionDirection(fr, f.base);
        const double len_px = s.scale * fr.f_min * f.p * v.px_per_m;
        if (len_px < 4.0 * sc || t.isZero()) {
          continue;  // too short to read
        }
        friction_drawn = true;
        const auto a = v.Px(f.base - 5.0 * sc / v.px_per_m * f.normal);
        const double ex = a[0] + len_px * t.x(), ey = a[1] - len_px * t.y();
        const double head = std::min(7.0 * sc, 0.6 * len_px);
        cairo_move_to(cr, a[0], a[1]);
        cairo_line_to(cr, ex - 0.7 * head * t.x(), ey + 0.7 * head * t.y());
        cairo_stroke(cr);
        ArrowHead(cr, ex, ey, t.x(), -t.y(), head);
      }
    }
  }

  // The largest pressure, at its fence tip.
  cairo_set_font_size(cr, mark_font);
  if (s.p_abs_max > 0.0 && s.p_max_point.p > 0.0) {
    const auto q = v.Px(s.p_max_point.tip + 0.02 * s.size * s.p_max_point.normal);
    const double h =
        s.p_max_point.normal.x() > 0.3 ? 0.0 : (s.p_max_point.normal.x() < -0.3 ? 1.0 : 0.5);
    HaloText(cr, v, "max " + text::Fixed(s.p_max_point.p, 0) + " N/m", q[0],
             q[1] - s.p_max_point.normal.y() * 0.8 * mark_font, h, kInk, 3.0 * sc);
  }

  // Cup centroids and names.
  // A name that would sit inside the Tz arc goes just outside it, up and to the right.
  const double tz_r_px = tz_r * v.px_per_m;
  // With the region, each cup's centre (the point the region constrains) as a dot, inside the
  // cross-hair's ring where the two coincide.
  const double centre_r = 0.4 * marker_r;
  for (int i = 0; i < static_cast<int>(cups.size()); ++i) {
    const Vec centroid = cups[i].lip.AreaCentroid();
    const auto q = v.Px(centroid);
    DrawMarker(cr, Marker::kCentroid, q[0], q[1], marker_r, lw);
    if (has_region) {
      const auto c = v.Px(cups[i].lip.center());
      DrawCentre(cr, c[0], c[1], centre_r, lw);
    }
    const bool in_arc = (has_tz || has_ft) && (centroid - load_at).norm() < 1.3 * tz_r;
    const auto la_px = v.Px(load_at);
    const double lx = in_arc ? la_px[0] + 0.92 * tz_r_px : q[0] + 0.8 * marker_r;
    const double ly = in_arc ? la_px[1] - 0.92 * tz_r_px : q[1] + 1.6 * marker_r;
    HaloText(cr, v, CupLabel(cups[i], i), lx, ly, 0.0, kInk, 3.0 * sc);
  }

  // The tangential load at its anchor and the sense of Tz about it.
  const auto la = v.Px(load_at);
  if (has_tz) {
    const double sense = w.torque.z() > 0 ? 1.0 : -1.0;
    const double a0 = kPi * 0.25, a1 = a0 + sense * 1.6 * kPi;
    constexpr int kArcSteps = 48;
    SetColour(cr, kLoad);
    cairo_set_line_width(cr, 1.8 * lw);
    for (int j = 0; j <= kArcSteps; ++j) {
      const double a = a0 + (a1 - a0) * j / kArcSteps;
      const Vec p = load_at + tz_r * Vec(std::cos(a), std::sin(a));
      j == 0 ? MoveTo(cr, v, p) : LineTo(cr, v, p);
    }
    cairo_stroke(cr);
    const Vec tip = load_at + tz_r * Vec(std::cos(a1), std::sin(a1));
    const Vec dir = sense * Vec(-std::sin(a1), std::cos(a1));
    const auto tq = v.Px(tip);
    ArrowHead(cr, tq[0], tq[1], dir.x(), -dir.y(), 11.0 * sc);
  }
  if (has_ft) {
    const Vec end = load_at + arrow_len * ft / ft_norm;
    const auto e = v.Px(end);
    const double head = 14.0 * sc;
    const double len_px = std::hypot(e[0] - la[0], e[1] - la[1]);
    SetColour(cr, kLoad);
    cairo_set_line_width(cr, 2.6 * lw);
    cairo_move_to(cr, la[0], la[1]);
    const double f = len_px > head ? (len_px - 0.8 * head) / len_px : 0.0;
    cairo_line_to(cr, la[0] + f * (e[0] - la[0]), la[1] + f * (e[1] - la[1]));
    cairo_stroke(cr);
    ArrowHead(cr, e[0], e[1], e[0] - la[0], e[1] - la[1], head);
    HaloText(cr, v, "Ft = " + text::Fixed(ft_norm, 1) + " N",
             e[0] + 0.6 * (e[0] - la[0]) / std::max(len_px, 1.0) * head,
             e[1] + 0.9 * (e[1] - la[1]) / std::max(len_px, 1.0) * head,
             (e[0] >= la[0]) ? 0.0 : 1.0, kLoad, 3.0 * sc);
  }
  if (origin_near) {
    cairo_arc(cr, la[0], la[1], 2.2 * sc, 0, 2 * kPi);
    SetColour(cr, kLoad);
    cairo_fill(cr);
    HaloText(cr, v, "O", la[0] - 0.8 * marker_r, la[1] + 1.4 * marker_r, 1.0, kLoad, 3.0 * sc);
  }

  // Points of interest on top.
  if (result.p_min.cup >= 0) {
    const auto q = v.Px(result.p_min.point);
    DrawMarker(cr, Marker::kMinimum, q[0], q[1], 1.2 * marker_r, lw);
  }
  const bool lifts_elsewhere =
      result.detachment.cup >= 0 &&
      (result.detachment.point - result.p_min.point).norm() > 1e-9 * s.size;
  if (lifts_elsewhere) {
    const auto q = v.Px(result.detachment.point);
    DrawMarker(cr, Marker::kLiftsFirst, q[0], q[1], marker_r, lw);
  }
  if (has_k && near(fr.k)) {
    const auto q = v.Px(fr.k);
    DrawMarker(cr, Marker::kK, q[0], q[1], marker_r, lw);
    HaloText(cr, v, "K", q[0] + 1.4 * marker_r, q[1] - 1.2 * marker_r, 0.0, kKColour, 3.0 * sc);
  }
  if (has_g && near(g)) {
    const auto q = v.Px(g);
    DrawMarker(cr, Marker::kG, q[0], q[1], marker_r, lw);
    HaloText(cr, v, "G", q[0] + 1.4 * marker_r, q[1] - 1.2 * marker_r, 0.0, kInk, 3.0 * sc);
  }
  if (result.p_min.cup >= 0) {
    const auto q = v.Px(result.p_min.point);
    HaloText(cr, v, "min " + text::Fixed(result.p_min.value, 0) + " N/m", q[0] + 1.5 * marker_r,
             q[1] + 1.6 * marker_r, 0.0, result.p_min.value < 0 ? kWarn : kInk, 3.0 * sc);
  }

  // Far points: an arrow at the frame's edge towards them.
  auto far_arrow = [&](const Vec& p, const std::string& label, const Rgb& colour) {
    const Vec cv(0.5 * (v.x_lo + v.x_hi), 0.5 * (v.y_lo + v.y_hi));
    const Vec d = p - cv;
    const double t = std::min(std::abs(0.5 * (v.x_hi - v.x_lo) / (d.x() == 0 ? 1e-300 : d.x())),
                              std::abs(0.5 * (v.y_hi - v.y_lo) / (d.y() == 0 ? 1e-300 : d.y())));
    const Vec edge = cv + 0.94 * std::min(t, 1.0) * d;
    const auto e = v.Px(edge);
    SetColour(cr, colour);
    ArrowHead(cr, e[0], e[1], d.x(), -d.y(), 14.0 * sc);
    HaloText(cr, v, label, e[0] - d.x() / d.norm() * 22.0 * sc, e[1] + d.y() / d.norm() * 22.0 * sc,
             d.x() > 0 ? 1.0 : 0.0, colour, 3.0 * sc);
  };
  cairo_set_font_size(cr, mark_font);
  if (has_k && !near(fr.k)) {
    far_arrow(fr.k, "K", kKColour);
  }
  if (has_g && !near(g)) {
    far_arrow(g, "G", kInk);
  }
  cairo_restore(cr);

  // Frame, ticks, labels.
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, crisp(v.x0), crisp(v.y0), std::round(v.x1 - v.x0), std::round(v.y1 - v.y0));
  for (double t : ax.ticks) {
    const double x = crisp(v.Px(Vec(t * 1e-3, 0))[0]);
    cairo_move_to(cr, x, crisp(v.y1));
    cairo_line_to(cr, x, crisp(v.y1) + tick_len);
  }
  for (double t : ay.ticks) {
    const double y = crisp(v.Px(Vec(0, t * 1e-3))[1]);
    cairo_move_to(cr, crisp(v.x0), y);
    cairo_line_to(cr, crisp(v.x0) - tick_len, y);
  }
  cairo_stroke(cr);
  cairo_set_font_size(cr, tick_font);
  for (double t : ax.ticks) {
    DrawText(cr, FormatTick(t, ax), v.Px(Vec(t * 1e-3, 0))[0],
             v.y1 + tick_len + 0.4 * pad + tick_font, 0.5, false);
  }
  for (double t : ay.ticks) {
    DrawText(cr, FormatTick(t, ay), v.x0 - tick_len - 0.5 * pad, v.Px(Vec(0, t * 1e-3))[1], 1.0,
             true);
  }
  cairo_set_font_size(cr, label_font);
  DrawText(cr, "x (mm)", 0.5 * (v.x0 + v.x1),
           v.y1 + tick_len + 0.4 * pad + tick_font * 1.4 + label_font * 1.1, 0.5, false);
  cairo_save(cr);
  cairo_translate(cr, pad + label_font * 0.9, 0.5 * (v.y0 + v.y1));
  cairo_rotate(cr, -kPi / 2);
  DrawText(cr, "y (mm)", 0.0, 0.0, 0.5, false);
  cairo_restore(cr);

  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, title_size);
  DrawText(cr, title, pad, pad + title_size, 0.0, false);
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, sub_size);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  DrawText(cr, sub, pad, pad + title_size * 1.35 + sub_size * 1.1, 0.0, false);

  // Colour bar: p in N/m, viridis above zero, the warning colour below.
  const double px0 = v.x1 + 2.5 * pad;
  double y = v.y0;
  SetColour(cr, kInk);
  cairo_set_font_size(cr, label_font);
  DrawText(cr, "p (N/m)", px0, y + label_font, 0.0, false);
  y += label_font * 1.8;
  const double bar_w = 16.0 * sc, bar_h = std::clamp(0.38 * (v.y1 - v.y0), 40.0 * sc, 300.0 * sc);
  const double bar_top = y, bar_bot = y + bar_h;
  auto bar_y = [&](double p) { return bar_bot - (p - s.p_lo) / (s.p_hi - s.p_lo) * bar_h; };
  const double c0 = std::max(s.c_lo, 0.0);
  cairo_pattern_t* grad = cairo_pattern_create_linear(0, bar_y(c0), 0, bar_y(s.p_hi));
  for (std::size_t i = 0; i < kViridis.size(); ++i) {
    cairo_pattern_add_color_stop_rgb(grad, i / 10.0, kViridis[i].r, kViridis[i].g, kViridis[i].b);
  }
  cairo_rectangle(cr, px0, bar_y(s.p_hi), bar_w, bar_y(c0) - bar_y(s.p_hi));
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  if (s.p_lo < 0) {
    cairo_rectangle(cr, px0, bar_y(0.0), bar_w, bar_bot - bar_y(0.0));
    SetColour(cr, kWarn, 0.55);
    cairo_fill(cr);
  }
  SetColour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, crisp(px0), crisp(bar_top), std::round(bar_w), std::round(bar_h));
  cairo_stroke(cr);
  {
    Axis pa;
    pa.lo = s.p_lo;
    pa.hi = s.p_hi;
    pa.step = NiceStep(s.p_hi - s.p_lo, std::clamp(static_cast<int>(bar_h / (38.0 * sc)), 2, 8));
    for (double k = std::ceil(pa.lo / pa.step - 1e-9); k <= std::floor(pa.hi / pa.step + 1e-9);
         k += 1.0) {
      pa.ticks.push_back(k * pa.step);
    }
    cairo_set_font_size(cr, tick_font);
    for (double t : pa.ticks) {
      const double ty = crisp(bar_y(t));
      cairo_move_to(cr, px0 + bar_w, ty);
      cairo_line_to(cr, px0 + bar_w + tick_len, ty);
      cairo_stroke(cr);
      DrawText(cr, FormatTick(t, pa), px0 + bar_w + tick_len + 0.5 * pad, ty, 0.0, true);
    }
  }
  y = bar_bot + 2.0 * pad;

  // Fence scale: a bar of a round pressure.
  if (s.scale > 0.0) {
    const double p_ref = NiceStep(s.p_abs_max, 2);
    const double len = p_ref * s.scale * v.px_per_m;
    cairo_set_font_size(cr, legend_font);
    DrawText(cr, "fence: offset = s p", px0, y + legend_font, 0.0, false);
    y += legend_font * 1.9;
    SetColour(cr, kInk);
    cairo_set_line_width(cr, 1.6 * lw);
    cairo_move_to(cr, px0, y);
    cairo_line_to(cr, px0 + len, y);
    cairo_move_to(cr, px0, y - 4 * sc);
    cairo_line_to(cr, px0, y + 4 * sc);
    cairo_move_to(cr, px0 + len, y - 4 * sc);
    cairo_line_to(cr, px0 + len, y + 4 * sc);
    cairo_stroke(cr);
    DrawText(
        cr, text::Fixed(p_ref, 0) + " N/m = " + text::Significant(p_ref * s.scale * 1e3, 3) + " mm",
        px0 + len + 0.6 * pad, y, 0.0, true);
    y += 1.6 * pad;
  }

  // Legend.
  std::vector<LegendRow> rows;
  const double sym_w = 26.0 * sc;
  rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                    cairo_move_to(c, x, yy);
                    cairo_line_to(c, x + ww, yy);
                    cairo_set_source_rgb(c, 0, 0, 0);
                    cairo_set_line_width(c, 2.0 * lw);
                    cairo_stroke(c);
                  },
                  "lip"});
  if (has_region) {
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      cairo_rectangle(c, x, yy - 5 * sc, ww, 10 * sc);
                      SetColour(c, kRegion, kRegionAlpha);
                      cairo_fill_preserve(c);
                      SetColour(c, kRegion, 0.85);
                      cairo_set_line_width(c, 0.6 * lw);
                      cairo_stroke(c);
                    },
                    "allowed centres"});
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      DrawCentre(c, x + 0.5 * ww, yy, centre_r, lw);
                    },
                    "cup centre"});
  }
  rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                    cairo_pattern_t* gr = cairo_pattern_create_linear(x, 0, x + ww, 0);
                    for (std::size_t i = 0; i < kViridis.size(); ++i) {
                      cairo_pattern_add_color_stop_rgb(gr, i / 10.0, kViridis[i].r, kViridis[i].g,
                                                       kViridis[i].b);
                    }
                    cairo_rectangle(c, x, yy - 5 * sc, ww, 10 * sc);
                    cairo_set_source(c, gr);
                    cairo_fill(c);
                    cairo_pattern_destroy(gr);
                  },
                  "p > 0, drawn outward"});
  if (s.any_negative) {
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      cairo_rectangle(c, x, yy - 5 * sc, ww, 10 * sc);
                      SetColour(c, kWarn, 0.55);
                      cairo_fill_preserve(c);
                      SetColour(c, kWarn);
                      cairo_set_line_width(c, lw);
                      cairo_stroke(c);
                    },
                    "p < 0, inward: lip lifts"});
  }
  auto marker_row = [&](Marker m, std::string text, double r) {
    rows.push_back({[&, m, r](cairo_t* c, double x, double yy, double ww) {
                      DrawMarker(c, m, x + 0.5 * ww, yy, r, lw);
                    },
                    std::move(text)});
  };
  marker_row(Marker::kCentroid, "cup centroid, name", marker_r);
  if (result.p_min.cup >= 0) {
    marker_row(Marker::kMinimum, "lowest p: lifts first", 1.2 * marker_r);
  }
  if (lifts_elsewhere) {
    marker_row(Marker::kLiftsFirst, "lifts first as vl falls", marker_r);
  }
  // A point off the plot gets its coordinates here; the arrow at the frame shows the way.
  auto off_plot = [&](const Vec& p) {
    return near(p) ? std::string()
                   : " (" + text::Fixed(p.x() * 1e3, 0) + ", " + text::Fixed(p.y() * 1e3, 0) +
                         ") mm, off the plot";
  };
  if (has_k) {
    marker_row(Marker::kK, "K: rotation point at slip" + off_plot(fr.k), marker_r);
  }
  if (has_g) {
    marker_row(Marker::kG, "G: centre of mass on face" + off_plot(g), marker_r);
  }
  if (friction_drawn) {
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      SetColour(c, {0.35, 0.35, 0.35});
                      cairo_set_line_width(c, 1.1 * lw);
                      cairo_move_to(c, x + 4 * sc, yy);
                      cairo_line_to(c, x + ww - 6 * sc, yy);
                      cairo_stroke(c);
                      ArrowHead(c, x + ww - 2 * sc, yy, 1, 0, 7 * sc);
                    },
                    "friction f p on the part at slip"});
  }
  if (has_ft) {
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      SetColour(c, kLoad);
                      cairo_set_line_width(c, 2.6 * lw);
                      cairo_move_to(c, x, yy);
                      cairo_line_to(c, x + ww - 8 * sc, yy);
                      cairo_stroke(c);
                      ArrowHead(c, x + ww, yy, 1, 0, 11 * sc);
                    },
                    "(Fx, Fy) = (" + text::Fixed(w.force.x(), 1) + ", " +
                        text::Fixed(w.force.y(), 1) + ") N"});
  }
  if (has_tz) {
    rows.push_back({[&](cairo_t* c, double x, double yy, double ww) {
                      const double r = 0.32 * ww;
                      const double sense = w.torque.z() > 0 ? 1.0 : -1.0;
                      SetColour(c, kLoad);
                      cairo_set_line_width(c, 1.8 * lw);
                      // Pixel y points down: a counter-clockwise turn is a negative angle.
                      const double a0 = -0.25 * kPi, a1 = a0 - sense * 1.5 * kPi;
                      cairo_new_path(c);
                      if (sense > 0) {
                        cairo_arc_negative(c, x + 0.5 * ww, yy, r, a0, a1);
                      } else {
                        cairo_arc(c, x + 0.5 * ww, yy, r, a0, a1);
                      }
                      cairo_stroke(c);
                      const double tx = x + 0.5 * ww + r * std::cos(a1);
                      const double ty = yy + r * std::sin(a1);
                      ArrowHead(c, tx, ty, sense * std::sin(a1), -sense * std::cos(a1), 9 * sc);
                    },
                    "Tz = " + text::Fixed(w.torque.z(), 2) + " N m (" +
                        (w.torque.z() > 0 ? "CCW" : "CW") + ")"});
  }
  cairo_set_font_size(cr, legend_font);
  const double row_h = legend_font * 1.9;
  double text_w = 0;
  for (const auto& r : rows) {
    text_w = std::max(text_w, TextWidth(cr, r.text));
  }
  // The text shrinks (to 70 % at most) rather than run past the picture's edge.
  const double text_room = width - pad - (px0 + sym_w + 0.8 * pad) - 0.5 * pad;
  if (text_w > text_room && text_w > 0) {
    const double shrink = std::max(0.7, text_room / text_w);
    cairo_set_font_size(cr, legend_font * shrink);
    text_w *= shrink;
  }
  const double frame_h = row_h * rows.size() + pad;
  const double frame_w = std::min(width - px0 - 0.5 * pad, sym_w + 1.3 * pad + text_w + pad);
  cairo_rectangle(cr, crisp(px0 - 0.5 * pad), crisp(y), std::round(frame_w), std::round(frame_h));
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  y += 0.5 * pad;
  for (const auto& r : rows) {
    const double ry = y + 0.5 * row_h;
    r.symbol(cr, px0, ry, sym_w);
    SetColour(cr, kInk);
    DrawText(cr, r.text, px0 + sym_w + 0.8 * pad, ry, 0.0, true);
    y += row_h;
  }
}

}  // namespace

bool GripperPictureOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) {
      *why = m;
    }
    return false;
  };
  const std::string side = "1 to " + std::to_string(detail::kMaxSidePx);
  if (width_px < 1 || width_px > detail::kMaxSidePx) {
    return fail("width_px must be " + side + ", got " + std::to_string(width_px));
  }
  if (height_px < 1 || height_px > detail::kMaxSidePx) {
    return fail("height_px must be " + side + ", got " + std::to_string(height_px));
  }
  if (!(fence_fraction > 0.0 && fence_fraction <= 1.0)) {
    return fail("fence_fraction must be in (0, 1], got " + text::Significant(fence_fraction, 6));
  }
  if (!(fence_cup_fraction > 0.0 && fence_cup_fraction <= 10.0)) {
    return fail("fence_cup_fraction must be in (0, 10], got " +
                text::Significant(fence_cup_fraction, 6));
  }
  if (samples_per_piece < 2 || samples_per_piece > 100000) {
    return fail("samples_per_piece must be 2 to 100000, got " + std::to_string(samples_per_piece));
  }
  return true;
}

void WriteGripperPicture(const std::filesystem::path& file, const Gripper& gripper,
                         const CaseResult& result, double vacuum_level,
                         const std::optional<Eigen::Vector3d>& com,
                         const GripperPictureOptions& options) {
  const detail::ImageFormat format = detail::ImageFormatOf(file, "gripper picture");
  if (std::string why; !options.IsValid(&why)) {
    throw std::invalid_argument("gripper picture options: " + why);
  }
  detail::WriteCairoImage(file, format, options.width_px, options.height_px, "gripper picture",
                          [&](cairo_t* cr, double w, double h) {
                            Render(cr, w, h, gripper, result, vacuum_level, com, options);
                          });
}

}  // namespace holdfast
