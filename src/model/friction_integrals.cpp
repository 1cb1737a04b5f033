#include "holdfast/model/friction_integrals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace holdfast {

TwistIntegrals& TwistIntegrals::operator+=(const TwistIntegrals& o) {
  d += o.d;
  g += o.g;
  h += o.h;
  return *this;
}

PointIntegrals SegmentIntegralsAboutPoint(const LipPiece& seg, const AffineLinePressure& pr,
                                          const Eigen::Vector2d& k, bool with_s) {
  PointIntegrals out;
  const Eigen::Vector2d ab = seg.end - seg.start;
  const double len = ab.norm();
  if (!(len > 0.0)) return out;
  const Eigen::Vector2d u = ab / len, n(-u.y(), u.x());
  const Eigen::Vector2d d = seg.start - k;
  const double e = d.dot(u), h = d.dot(n);
  const double s1 = e, s2 = e + len;
  // p = pa + pb s along the piece.
  const double pb = pr.g.dot(u);
  const double pa = pr.At(seg.start) - pb * e;
  const double r1 = std::hypot(s1, h), r2 = std::hypot(s2, h);
  // h [asinh(s/|h|)] and h^2 [asinh(s/|h|)]: both vanish as h -> 0 even when the piece passes
  // through K, so h = 0 contributes nothing.
  const double ah = std::abs(h);
  const double h_f0 = ah > 0.0 ? h * (std::asinh(s2 / ah) - std::asinh(s1 / ah)) : 0.0;
  const double h2_f0 = h * h_f0;
  const double d_r = r2 - r1, d_sr = s2 * r2 - s1 * r1, d_r3 = r2 * r2 * r2 - r1 * r1 * r1;
  out.r = pa * 0.5 * (d_sr + h2_f0) + pb * d_r3 / 3.0;
  const double wu = pa * d_r + pb * 0.5 * (d_sr - h2_f0);
  const double wn = pa * h_f0 + pb * h * d_r;
  out.w = wu * u + wn * n;
  if (!with_s) return out;
  // S is log-infinite only when the piece passes through K (s1 < 0 < s2, h = 0): there |h| is
  // held at 1e-9 of the length. K on the line beyond the piece (h = 0, s1 s2 > 0) is finite.
  const double floor = 1e-9 * len;
  const bool straddles = s1 < 0.0 && s2 > 0.0;
  const double he = (straddles && std::abs(h) < floor) ? std::copysign(floor, h == 0.0 ? 1.0 : h) : h;
  const double ahe = std::abs(he);
  const double q1 = std::hypot(s1, he), q2 = std::hypot(s2, he);
  const double f0 = ahe > 0.0 ? std::asinh(s2 / ahe) - std::asinh(s1 / ahe)
                              : std::copysign(1.0, s1) * std::log(std::abs(s2) / std::abs(s1));
  const double d_s_r = s2 / q2 - s1 / q1, d_inv = 1.0 / q2 - 1.0 / q1;
  const double suu = pa * (f0 - d_s_r) + pb * ((q2 - q1) + he * he * d_inv);
  const double sun = -pa * he * d_inv + pb * he * (f0 - d_s_r);
  const double snn = pa * d_s_r - pb * he * he * d_inv;
  out.s = suu * u * u.transpose() + sun * (u * n.transpose() + n * u.transpose()) +
          snn * n * n.transpose();
  return out;
}

PointIntegrals QuadratureIntegralsAboutPoint(const LipPiece& piece, const AffineLinePressure& pr,
                                             const Eigen::Vector2d& k, int panels, int order) {
  std::vector<double> x, w;
  GaussLegendre01(order, &x, &w);
  PointIntegrals out;
  const double len = piece.Length();
  for (int j = 0; j < panels; ++j)
    for (int i = 0; i < order; ++i) {
      const Eigen::Vector2d p = piece.PointAt((j + x[i]) / panels);
      const double dl = w[i] * len / panels, pp = pr.At(p);
      const Eigen::Vector2d dk = p - k;
      const double r = dk.norm();
      out.r += dl * pp * r;
      if (r > 0) {
        out.w += dl * pp * dk / r;
        out.s += dl * pp * dk * dk.transpose() / (r * r * r);
      }
    }
  return out;
}

TwistIntegrals TwistFromPoint(const PointIntegrals& pi, const Eigen::Vector2d& k, double omega) {
  TwistIntegrals t;
  const double s = omega > 0 ? 1.0 : -1.0, aw = std::abs(omega);
  t.d = aw * pi.r;
  t.g = s * Eigen::Vector3d(-pi.w.y(), pi.w.x(), pi.r + k.dot(pi.w));
  Eigen::Matrix<double, 3, 2> b;
  b << 1, 0, 0, 1, -k.y(), k.x();
  t.h = b * pi.s * b.transpose() / aw;
  return t;
}

namespace {

// Gauss-Kronrod 7-15 on [-1, 1] (QUADPACK qk15): Kronrod nodes, Kronrod weights, and the
// Gauss weights of the odd-indexed nodes.
constexpr std::array<double, 8> kXgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr std::array<double, 8> kWgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

// The integrand of D, G, H at point P (per unit length), plus the magnitudes used to scale the
// error test: |p| |v| and |p|.
struct Sample {
  TwistIntegrals t;
  double abs_pv = 0.0, abs_p = 0.0;
};

void Accumulate(const Eigen::Vector2d& p, double dl, const AffineLinePressure& pr,
                const Eigen::Vector3d& xi, bool with_h, double eps2, Sample* acc) {
  const double pp = pr.At(p) * dl;
  const Eigen::Vector2d v(xi.x() - xi.z() * p.y(), xi.y() + xi.z() * p.x());
  const double nv = v.norm();
  acc->t.d += pp * nv;
  acc->abs_pv += std::abs(pp) * nv;
  acc->abs_p += std::abs(pp);
  if (nv > 0.0) {
    const Eigen::Vector2d vh = v / nv;
    acc->t.g += pp * Eigen::Vector3d(vh.x(), vh.y(), p.x() * vh.y() - p.y() * vh.x());
  }
  if (with_h) {
    const Eigen::Vector2d up(v.y(), -v.x());
    const Eigen::Vector3d ju(up.x(), up.y(), p.x() * up.y() - p.y() * up.x());
    const double q = nv * nv + eps2;
    acc->t.h += (pp / (q * std::sqrt(q))) * ju * ju.transpose();
  }
}

// Gauss-Legendre of fixed order over a whole piece (the far case: v varies little along it).
TwistIntegrals FixedGauss(const LipPiece& piece, const AffineLinePressure& pr,
                          const Eigen::Vector3d& xi, bool with_h, int panels) {
  static thread_local std::vector<double> x, w;
  if (x.size() != 8) GaussLegendre01(8, &x, &w);
  Sample acc;
  const double len = piece.Length();
  for (int j = 0; j < panels; ++j)
    for (size_t i = 0; i < x.size(); ++i)
      Accumulate(piece.PointAt((j + x[i]) / panels), w[i] * len / panels, pr, xi, with_h, 0.0,
                 &acc);
  return acc.t;
}

// One Gauss-Kronrod panel on an arc, theta in [a, b]: the K15 result and its error estimate.
struct Panel {
  double a, b;
  Sample k15;
  double err_d, err_g[3];
};

Panel ArcPanel(const LipPiece& arc, double a, double b, const AffineLinePressure& pr,
               const Eigen::Vector3d& xi, bool with_h, double eps2) {
  Panel pn{a, b, {}, 0, {0, 0, 0}};
  Sample g7;
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  const double dl_scale = arc.radius * half;
  for (int i = 0; i < 15; ++i) {
    const int j = i < 8 ? i : 14 - i;
    const double x = i < 8 ? -kXgk[j] : kXgk[j];
    const double th = mid + half * x;
    const Eigen::Vector2d p = arc.center + arc.radius * Eigen::Vector2d(std::cos(th), std::sin(th));
    Accumulate(p, kWgk[j] * dl_scale, pr, xi, with_h, eps2, &pn.k15);
    if (j % 2 == 1) Accumulate(p, kWg[j / 2] * dl_scale, pr, xi, false, eps2, &g7);
  }
  pn.err_d = std::abs(pn.k15.t.d - g7.t.d);
  for (int c = 0; c < 3; ++c) pn.err_g[c] = std::abs(pn.k15.t.g(c) - g7.t.g(c));
  return pn;
}

TwistIntegrals AdaptiveArc(const LipPiece& arc, const AffineLinePressure& pr,
                           const Eigen::Vector3d& xi, bool with_h, double rel_tol) {
  double lo = arc.sweep >= 0 ? arc.theta0 : arc.theta0 + arc.sweep;
  const double span = std::abs(arc.sweep);
  // Initial cuts: quarter turns, and the arc point nearest K (where |v| is smallest and the
  // integrand has its kink or its steepest part).
  std::vector<double> cuts = {lo, lo + span};
  const int quarters = std::max(1, static_cast<int>(std::ceil(span / (0.5 * std::numbers::pi) - 1e-9)));
  for (int q = 1; q < quarters; ++q) cuts.push_back(lo + span * q / quarters);
  const double omega = xi.z();
  const double vscale = std::hypot(xi.x(), xi.y()) + std::abs(omega) * (arc.center.norm() + arc.radius);
  if (omega != 0.0) {
    const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
    const Eigen::Vector2d dk = k - arc.center;
    if (dk.norm() > 0.0) {
      double th = std::atan2(dk.y(), dk.x());
      while (th < lo) th += 2 * std::numbers::pi;
      while (th > lo + span) th -= 2 * std::numbers::pi;
      if (th > lo && th < lo + span) cuts.push_back(th);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  const double eps2 = std::pow(1e-9 * std::abs(omega) * arc.radius + 1e-300, 2);
  const double lever = arc.center.norm() + arc.radius;
  TwistIntegrals total;
  std::vector<Panel> stack;
  for (size_t i = 0; i + 1 < cuts.size(); ++i)
    if (cuts[i + 1] > cuts[i]) stack.push_back(ArcPanel(arc, cuts[i], cuts[i + 1], pr, xi, with_h, eps2));
  const double min_width = 1e-13 * span;
  while (!stack.empty()) {
    Panel pn = stack.back();
    stack.pop_back();
    // Below ~100 ulp the error estimate is rounding noise: never ask for more than that.
    const double rel = std::max(rel_tol, 100.0 * std::numeric_limits<double>::epsilon());
    const double tol_d = rel * pn.k15.abs_pv + 1e-300;
    const double tol_f = rel * pn.k15.abs_p + 1e-300;
    const bool good = pn.err_d <= tol_d && pn.err_g[0] <= tol_f && pn.err_g[1] <= tol_f &&
                      pn.err_g[2] <= tol_f * lever;
    // A panel whose integrand is negligible next to the velocity scale is good as well.
    const bool tiny = pn.k15.abs_pv <= 1e-300 * vscale;
    if (good || tiny || (pn.b - pn.a) < min_width) {
      total += pn.k15.t;
      continue;
    }
    const double m = 0.5 * (pn.a + pn.b);
    stack.push_back(ArcPanel(arc, pn.a, m, pr, xi, with_h, eps2));
    stack.push_back(ArcPanel(arc, m, pn.b, pr, xi, with_h, eps2));
  }
  return total;
}

}  // namespace

TwistIntegrals IntegrateTwist(const LipPiece& piece, const AffineLinePressure& pr,
                              const Eigen::Vector3d& xi, bool with_hessian, double rel_tol) {
  if (piece.kind == LipPiece::Kind::kArc) return AdaptiveArc(piece, pr, xi, with_hessian, rel_tol);
  const double omega = xi.z();
  const double len = piece.Length();
  if (omega != 0.0) {
    const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
    const Eigen::Vector2d mid = 0.5 * (piece.start + piece.end);
    // Near K: the closed form, exact. Far from K (more than 20 lengths), v varies by a few
    // percent along the piece and 8-point Gauss is exact to rounding, while the closed form
    // would lose digits to cancellation.
    if ((k - mid).norm() < 20.0 * len)
      return TwistFromPoint(SegmentIntegralsAboutPoint(piece, pr, k, with_hessian), k, omega);
  }
  return FixedGauss(piece, pr, xi, with_hessian, 1);
}

}  // namespace holdfast
