#include "model/friction_integrals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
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
  if (!(len > 0.0)) {
    return out;
  }
  const Eigen::Vector2d u = ab / len, n(-u.y(), u.x());
  const Eigen::Vector2d d = seg.start - k;
  const double e = d.dot(u), h = d.dot(n);
  const double s1 = e, s2 = e + len;
  // p = pa + pb s along the piece.
  const double pb = pr.g.dot(u);
  const double pa = pr.At(seg.start) - pb * e;
  // sqrt rather than hypot: no overflow at lip scales, and hypot is several times slower.
  const double r1 = std::sqrt(s1 * s1 + h * h), r2 = std::sqrt(s2 * s2 + h * h);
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
  if (!with_s) {
    return out;
  }
  // S is log-infinite only when the piece passes through K (s1 < 0 < s2, h = 0): there |h| is
  // held at 1e-9 of the length. K on the line beyond the piece (h = 0, s1 s2 > 0) is finite.
  const double floor = 1e-9 * len;
  const bool straddles = s1 < 0.0 && s2 > 0.0;
  const double he =
      (straddles && std::abs(h) < floor) ? std::copysign(floor, h == 0.0 ? 1.0 : h) : h;
  const double ahe = std::abs(he);
  const double q1 = std::sqrt(s1 * s1 + he * he), q2 = std::sqrt(s2 * s2 + he * he);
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

namespace {

// Complete elliptic integrals of the first and second kind, K(k) and E(k).
struct CompleteElliptic {
  double k = 0.0, e = 0.0;
};

// From the complementary modulus kc = sqrt(1 - k^2) by the arithmetic-geometric mean:
// K = pi / (2 M(1, kc)) and E = K (1 - sum_n 2^(n-1) c_n^2) with c_0 = k (Abramowitz and Stegun
// 17.6.3-4), c_(n+1) = c_n^2 / (4 a_(n+1)) written without the cancelling difference
// (a_n - b_n) / 2. Quadratic convergence: 4 to 6 steps for kc >= 0.01, 8 at kc = 1e-9.
CompleteElliptic CompleteEllipticFromComplement(double kc) {
  double a = 1.0, b = kc;
  double c2 = (1.0 - kc) * (1.0 + kc);  // c_0^2 = k^2
  double weight = 0.5, sum = weight * c2;
  do {
    const double next = 0.5 * (a + b);
    b = std::sqrt(a * b);
    c2 = c2 * c2 / (16.0 * next * next);
    a = next;
    weight *= 2.0;
    sum += weight * c2;
  } while (c2 > 1e-16 * a * a);  // then c_(n+1) < 3e-17 a: a is M to rounding
  CompleteElliptic out;
  out.k = 0.5 * std::numbers::pi / a;
  out.e = out.k * (1.0 - sum);
  return out;
}

}  // namespace

PointIntegrals CircleIntegralsAboutPoint(const LipPiece& circle, const AffineLinePressure& pr,
                                         const Eigen::Vector2d& k, bool with_s) {
  const double r = circle.radius;
  const Eigen::Vector2d d = k - circle.center;
  const double rho = d.norm();
  if (!(rho > 0.0)) {
    throw std::invalid_argument("CircleIntegralsAboutPoint: K at the centre");
  }
  // Axes at the centre: e towards K, n = e turned by +90 degrees; t is measured from e, so that
  // P - K = (r cos t - rho) e + r sin t n and p = pc + pe cos t + pn sin t along the circle.
  const Eigen::Vector2d e = d / rho, n(-e.y(), e.x());
  const double pc = pr.At(circle.center), pe = r * pr.g.dot(e), pn = r * pr.g.dot(n);
  const double big_a = r * r + rho * rho, ib = 1.0 / (2.0 * r * rho);  // A, 1 / B
  const double dm = r - rho, sg = r + rho, delta = dm * sg;            // Delta = r^2 - rho^2
  const CompleteElliptic ke = CompleteEllipticFromComplement(std::max(std::abs(dm) / sg, 1e-9));
  // \int_0^{2 pi} q^m dt for m = 1, -1, 3 without their common factor 4 (header).
  const double q1 = sg * ke.e, qm1 = ke.k / sg;
  const double q3 = sg * (4.0 * big_a * ke.e - dm * dm * ke.k) / 3.0;
  // r cos t - rho = r (Delta - q^2) / B and sin^2 t = (q^2 - (r - rho)^2) ((r + rho)^2 - q^2) / B^2
  // reduce each integrand to these moments; Delta^2 \int q^-3 dt = q1 (times 4).
  PointIntegrals out;
  out.r = 4.0 * r * (pc * q1 + pe * (big_a * q1 - q3) * ib);
  const double we =
      4.0 * r * r * ib *
      (pc * (delta * qm1 - q1) + pe * (big_a * delta * qm1 - 2.0 * r * r * q1 + q3) * ib);
  const double wn = 4.0 * r * r * pn * (2.0 * big_a * q1 - q3 - delta * delta * qm1) * ib * ib;
  out.w = we * e + wn * n;
  if (!with_s) {
    return out;
  }
  const double t3 = q3 - 4.0 * r * r * q1 + delta * (3.0 * r * r + rho * rho) * qm1;
  const double c3 = 4.0 * r * r * r * ib * ib;
  const double see = c3 * (2.0 * pc * (q1 - delta * qm1) - pe * t3 * ib);
  const double sen = c3 * pn * t3 * ib;
  const double snn =
      c3 * (2.0 * pc * (big_a * qm1 - q1) +
            pe * (q3 - 4.0 * big_a * q1 + (2.0 * big_a * big_a + delta * delta) * qm1) * ib);
  out.s = see * e * e.transpose() + sen * (e * n.transpose() + n * e.transpose()) +
          snn * n * n.transpose();
  return out;
}

PointIntegrals QuadratureIntegralsAboutPoint(const LipPiece& piece, const AffineLinePressure& pr,
                                             const Eigen::Vector2d& k, int panels, int order) {
  std::vector<double> x, w;
  GaussLegendre01(order, &x, &w);
  PointIntegrals out;
  const double len = piece.Length();
  for (int j = 0; j < panels; ++j) {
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

// Gauss-Legendre nodes and weights on [0, 1] of every order up to 64, computed once per thread.
const std::vector<double>& CachedGauss(int order, const std::vector<double>** weights) {
  static thread_local std::vector<double> nodes[65], wts[65];
  if (nodes[order].empty()) {
    GaussLegendre01(order, &nodes[order], &wts[order]);
  }
  *weights = &wts[order];
  return nodes[order];
}

// The regularisation of |v|^3 in H on an arc: 1e-9 of the arc's velocity scale, squared.
double ArcEps2(const LipPiece& arc, const Eigen::Vector3d& xi) {
  return std::pow(1e-9 * std::abs(xi.z()) * arc.radius + 1e-300, 2);
}

void Accumulate(const Eigen::Vector2d& p, double dl, const AffineLinePressure& pr,
                const Eigen::Vector3d& xi, bool with_h, double eps2, TwistIntegrals* acc) {
  // Written out by components: this is the inner loop of every arc evaluation.
  const double px = p.x(), py = p.y();
  const double pp = (pr.c + pr.g.x() * px + pr.g.y() * py) * dl;
  const double vx = xi.x() - xi.z() * py, vy = xi.y() + xi.z() * px;
  const double n2 = vx * vx + vy * vy;
  const double nv = std::sqrt(n2);
  TwistIntegrals& t = *acc;
  t.d += pp * nv;
  if (nv > 0.0) {
    const double c = pp / nv;
    t.g.x() += c * vx;
    t.g.y() += c * vy;
    t.g.z() += c * (px * vy - py * vx);
  }
  if (with_h) {
    // J^T v_perp with v_perp = (vy, -vx).
    const double j0 = vy, j1 = -vx, j2 = -(px * vx + py * vy);
    const double q = n2 + eps2;
    const double c = pp / (q * std::sqrt(q));
    t.h(0, 0) += c * j0 * j0;
    t.h(0, 1) += c * j0 * j1;
    t.h(0, 2) += c * j0 * j2;
    t.h(1, 1) += c * j1 * j1;
    t.h(1, 2) += c * j1 * j2;
    t.h(2, 2) += c * j2 * j2;
  }
}

// Accumulate fills the upper triangle of H only.
TwistIntegrals Symmetrised(TwistIntegrals t) {
  t.h(1, 0) = t.h(0, 1);
  t.h(2, 0) = t.h(0, 2);
  t.h(2, 1) = t.h(1, 2);
  return t;
}

// Gauss-Legendre of fixed order over a whole piece (the far case: v varies little along it).
TwistIntegrals FixedGauss(const LipPiece& piece, const AffineLinePressure& pr,
                          const Eigen::Vector3d& xi, bool with_h) {
  const std::vector<double>* w = nullptr;
  const std::vector<double>& x = CachedGauss(8, &w);
  TwistIntegrals acc;
  const double len = piece.Length();
  for (size_t i = 0; i < x.size(); ++i) {
    Accumulate(piece.PointAt(x[i]), (*w)[i] * len, pr, xi, with_h, 0.0, &acc);
  }
  return Symmetrised(acc);
}

// Composite 16-point Gauss-Legendre on an arc with panels sized from the analytic error bound,
// or -1 panels when K is too close to the arc for that (then the sinh rule below is used).
// |v(theta)| = |omega| sqrt(rho^2 + r^2 - 2 rho r cos(theta - phi)) (rho, phi: K about the arc
// centre) is analytic in a strip |Im theta| < a = |ln(rho / r)|. A panel of half-width hw has
// its Bernstein ellipse parameter >= a/hw + sqrt((a/hw)^2 + 1), and 16-point Gauss-Legendre
// errs by about that to the power -32: with hw <= a / 1.2 this is below 1e-14 relative.
int ArcPanelsFromBound(const LipPiece& arc, const Eigen::Vector3d& xi) {
  const double span = std::abs(arc.sweep);
  const double quarter = 0.5 * std::numbers::pi;
  int panels = std::max(1, static_cast<int>(std::ceil(span / quarter - 1e-9)));
  const double omega = xi.z();
  if (omega == 0.0) {
    return panels;  // translation: v is constant along the lip
  }
  const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
  const double rho = (k - arc.center).norm();
  if (!(rho > 0.0)) {
    return panels;  // K at the centre: |v| constant on the arc
  }
  const double a = std::abs(std::log(rho / arc.radius));
  const double hw = std::min(0.5 * quarter, a / 1.2);
  const double n = std::ceil(span / (2.0 * hw) - 1e-9);  // +inf when K is on the circle
  return !(n <= 32.0) ? -1 : std::max(panels, static_cast<int>(n));
}

// The nodes of the periodic trapezoidal rule on a full circle: cos and sin of 2 pi j / n for
// j < n, computed once per thread for each n up to 28.
const std::vector<Eigen::Vector2d>& TrapezoidNodes(int n) {
  static thread_local std::vector<Eigen::Vector2d> table[29];
  std::vector<Eigen::Vector2d>& nodes = table[n];
  if (nodes.empty()) {
    for (int j = 0; j < n; ++j) {
      const double th = 2.0 * std::numbers::pi * j / n;
      nodes.emplace_back(std::cos(th), std::sin(th));
    }
  }
  return nodes;
}

// Full circle: the closed form where it keeps its digits, else the periodic trapezoidal rule.
// The integrand is analytic and 2 pi periodic in the angle within |Im theta| < a = |ln(rho / r)|,
// so n equal steps err like e^(-a n) times the degree 3 in cos and sin that the pressure and the
// lever arms add: against a 40-digit reference (mpmath) the relative error of R, W and S for
// rho / r from 0.01 to 0.3 and 50 to 1000 was at most e^(-a (n - 3)), below 1e-16 for
// n >= 3 + 37 / a. n = 8 is exact for a translation or K at the centre, where every integrand
// is a trigonometric polynomial of degree 3.
TwistIntegrals CircleTwist(const LipPiece& circle, const AffineLinePressure& pr,
                           const Eigen::Vector3d& xi, bool with_h) {
  const double omega = xi.z();
  double a = std::numeric_limits<double>::infinity();
  if (omega != 0.0) {
    const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
    const double x = (k - circle.center).norm() / circle.radius;
    if (x >= 0.2 && x <= 100.0) {
      return TwistFromPoint(CircleIntegralsAboutPoint(circle, pr, k, with_h), k, omega);
    }
    a = std::abs(std::log(x));
  }
  const int n = std::max(8, 4 * static_cast<int>(std::ceil((3.0 + 37.0 / a) / 4.0)));
  const std::vector<Eigen::Vector2d>& nodes = TrapezoidNodes(n);
  const double dl = 2.0 * std::numbers::pi * circle.radius / n, eps2 = ArcEps2(circle, xi);
  TwistIntegrals acc;
  for (const Eigen::Vector2d& u : nodes) {
    Accumulate(circle.center + circle.radius * u, dl, pr, xi, with_h, eps2, &acc);
  }
  return Symmetrised(acc);
}

TwistIntegrals GaussArc(const LipPiece& arc, const AffineLinePressure& pr,
                        const Eigen::Vector3d& xi, bool with_h, int panels) {
  const std::vector<double>* w = nullptr;
  const std::vector<double>& x = CachedGauss(16, &w);
  TwistIntegrals acc;
  const double dth = arc.sweep / panels, dl = arc.radius * std::abs(dth);
  const double eps2 = ArcEps2(arc, xi);
  for (int j = 0; j < panels; ++j) {
    for (size_t i = 0; i < x.size(); ++i) {
      const double th = arc.theta0 + (j + x[i]) * dth;
      const Eigen::Vector2d p =
          arc.center + arc.radius * Eigen::Vector2d(std::cos(th), std::sin(th));
      Accumulate(p, (*w)[i] * dl, pr, xi, with_h, eps2, &acc);
    }
  }
  return Symmetrised(acc);
}

// Near K: the sinh transformation (Johnston and Elliott 2005). With rho, phi the polar
// coordinates of K about the arc centre, |P - K|^2 = 4 rho r (eps^2 + sin^2 psi) with
// psi = (theta - phi) / 2 and eps = |rho - r| / (2 sqrt(rho r)). Substituting psi = eps sinh(tau)
// turns the near-kink sqrt(eps^2 + psi^2) into eps cosh(tau): the integrand is analytic in the
// strip |Im tau| < asin(asinh(eps) / eps) (>= 1.08 for eps <= 1) with its only singularities
// at Re tau = 0, whatever eps. Each side of tau = 0 gets Gauss-Legendre panels whose order
// follows from the Bernstein-ellipse bound (below 1e-15), so the point count grows only like
// ln(1/eps).
struct SinhSide {
  double a = 0, b = 0;  // tau interval
  int panels = 0, order = 0;
};
struct SinhMap {
  double phi = 0, eps = 0;
  SinhSide side[2];
  int points = -1;  // Gauss points in all; -1 when the map does not apply (eps > 1)
};

// The zeros of eps^2 + sin^2(psi) nearest the range, psi = j pi +- i asinh(eps) for j = 0 and
// j = +-1, mapped by tau = asinh(psi / eps); the conjugates give the same ellipses, and asinh
// is odd, so one complex asinh gives all three.
struct SinhSingularities {
  Eigen::Vector2d z[3];  // (Re, Im) of tau
};

SinhSingularities FindSingularities(double eps) {
  SinhSingularities s;
  const double im = std::asinh(eps) / eps;                      // <= 1
  s.z[0] = Eigen::Vector2d(0.0, std::asin(std::min(1.0, im)));  // asinh(i y) = i asin(y)
  const std::complex<double> zp = std::asinh(std::complex<double>(std::numbers::pi / eps, im));
  s.z[1] = Eigen::Vector2d(zp.real(), zp.imag());
  s.z[2] = Eigen::Vector2d(-zp.real(), zp.imag());
  return s;
}

// Bernstein-ellipse parameter of the interval [lo, hi] through the point z: the ellipse with
// foci lo and hi through z has semi-major axis A = (|z - lo| + |z - hi|) / 2, and
// rho = (A + sqrt(A^2 - c^2)) / c with c = (hi - lo) / 2.
double Bernstein(double lo, double hi, const Eigen::Vector2d& z) {
  const double c = 0.5 * (hi - lo);
  const double big_a =
      0.5 * ((z - Eigen::Vector2d(lo, 0.0)).norm() + (z - Eigen::Vector2d(hi, 0.0)).norm());
  const double q = big_a / c;
  return q + std::sqrt(std::max(0.0, q * q - 1.0));
}

// Panels and Gauss-Legendre order for the tau interval [a, b] so that the Bernstein-ellipse
// bound rho^(-2n) of the worst panel is below 1e-15; panels are added until it needs at most
// 64 points.
SinhSide SizeSide(double a, double b, const SinhSingularities& sing) {
  SinhSide sd;
  sd.a = a;
  sd.b = b;
  if (!(b > a)) {
    return sd;
  }
  auto worst_of = [&](double lo, double hi) {
    double rho = std::numeric_limits<double>::infinity();
    for (const auto& z : sing.z) {
      rho = std::min(rho, Bernstein(lo, hi, z));
    }
    return rho;
  };
  for (int k = 1; k <= 64; ++k) {
    const double h = (b - a) / k;
    // The singularities lie at Re tau = 0 and beyond the ends of the range, so the first or
    // the last panel is the worst.
    const double worst = k == 1 ? worst_of(a, b) : std::min(worst_of(a, a + h), worst_of(b - h, b));
    const int n = static_cast<int>(std::ceil(17.27 / std::log(worst)));
    if (n <= 64) {
      sd.panels = k;
      sd.order = std::max(n, 4);
      return sd;
    }
  }
  sd.panels = 64;
  sd.order = 64;
  return sd;
}

SinhMap MakeSinhMap(const LipPiece& arc, const Eigen::Vector3d& xi) {
  SinhMap m;
  const double omega = xi.z();
  if (omega == 0.0) {
    return m;
  }
  const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
  const Eigen::Vector2d dk = k - arc.center;
  const double rho = dk.norm(), r = arc.radius;
  if (!(rho > 0.0)) {
    return m;
  }
  m.eps = std::max(std::abs(rho - r) / (2.0 * std::sqrt(rho * r)), 1e-10);
  if (m.eps > 1.0) {
    return m;
  }
  const double lo = arc.sweep >= 0 ? arc.theta0 : arc.theta0 + arc.sweep;
  const double span = std::abs(arc.sweep);
  const double two_pi = 2.0 * std::numbers::pi;
  // Use the image of phi nearest the arc's middle (|psi| < 5 pi / 8 < pi for a quarter arc:
  // one near-kink).
  double phi = std::atan2(dk.y(), dk.x());
  const double mid = lo + 0.5 * span;
  phi += two_pi * std::round((mid - phi) / two_pi);
  const double th1 = lo, th2 = lo + span;
  m.phi = phi;
  const double tau1 = std::asinh(0.5 * (th1 - phi) / m.eps);
  const double tau2 = std::asinh(0.5 * (th2 - phi) / m.eps);
  // The two sides of tau = 0, the arc point nearest K: when K lies on the lip (eps at its
  // floor) the integrand has a true kink there, which no panel may straddle.
  const double split = std::clamp(0.0, tau1, tau2);
  const SinhSingularities sing = FindSingularities(m.eps);
  m.side[0] = SizeSide(tau1, split, sing);
  m.side[1] = SizeSide(split, tau2, sing);
  m.points = m.side[0].panels * m.side[0].order + m.side[1].panels * m.side[1].order;
  return m;
}

TwistIntegrals SinhArc(const LipPiece& arc, const AffineLinePressure& pr, const Eigen::Vector3d& xi,
                       bool with_h, const SinhMap& m) {
  TwistIntegrals acc;
  const double eps2 = ArcEps2(arc, xi);
  for (const SinhSide& sd : m.side) {
    if (sd.panels == 0) {
      continue;
    }
    const std::vector<double>* w = nullptr;
    const std::vector<double>& x = CachedGauss(sd.order, &w);
    const double dtau = (sd.b - sd.a) / sd.panels;
    for (int j = 0; j < sd.panels; ++j) {
      for (int i = 0; i < sd.order; ++i) {
        const double tau = sd.a + (j + x[i]) * dtau;
        const double e = std::exp(tau), ie = 1.0 / e;  // sinh and cosh from one exponential
        const double th = m.phi + m.eps * (e - ie);
        const double dth = m.eps * (e + ie) * dtau * (*w)[i];
        const Eigen::Vector2d p =
            arc.center + arc.radius * Eigen::Vector2d(std::cos(th), std::sin(th));
        Accumulate(p, arc.radius * dth, pr, xi, with_h, eps2, &acc);
      }
    }
  }
  return Symmetrised(acc);
}

}  // namespace

TwistIntegrals IntegrateTwist(const LipPiece& piece, const AffineLinePressure& pr,
                              const Eigen::Vector3d& xi, bool with_hessian) {
  if (piece.kind == LipPiece::Kind::kArc) {
    if (std::abs(piece.sweep) >= 2.0 * std::numbers::pi * (1 - 1e-12)) {
      return CircleTwist(piece, pr, xi, with_hessian);
    }
    // Whichever of the two a-priori rules needs fewer points; both err below ~1e-14. One of
    // them always applies: the plain rule fails only for K within 6 % of the radius from the
    // arc (eps < 0.03), where the sinh rule is at its best.
    const int plain = ArcPanelsFromBound(piece, xi);
    const SinhMap map = MakeSinhMap(piece, xi);
    if (map.points > 0 && (plain < 0 || map.points < 16 * plain)) {
      return SinhArc(piece, pr, xi, with_hessian, map);
    }
    return GaussArc(piece, pr, xi, with_hessian, plain);
  }
  const double omega = xi.z();
  const double len = piece.Length();
  if (omega != 0.0) {
    const Eigen::Vector2d k(-xi.y() / omega, xi.x() / omega);
    const Eigen::Vector2d mid = 0.5 * (piece.start + piece.end);
    // Near K: the closed form, exact. Far from K (more than 20 lengths), v varies by a few
    // percent along the piece and 8-point Gauss is exact to rounding, while the closed form
    // would lose digits to cancellation.
    if ((k - mid).norm() < 20.0 * len) {
      return TwistFromPoint(SegmentIntegralsAboutPoint(piece, pr, k, with_hessian), k, omega);
    }
  }
  return FixedGauss(piece, pr, xi, with_hessian);
}

}  // namespace holdfast
