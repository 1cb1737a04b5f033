#include "holdfast/geometry/lip_moments.h"

#include <cmath>

namespace holdfast {

LipMoments& LipMoments::operator+=(const LipMoments& o) {
  m0 += o.m0;
  mx += o.mx;
  my += o.my;
  mxx += o.mxx;
  mxy += o.mxy;
  myy += o.myy;
  return *this;
}

LipMoments LipMoments::Scaled(double k) const {
  LipMoments m = *this;
  m.m0 *= k;
  m.mx *= k;
  m.my *= k;
  m.mxx *= k;
  m.mxy *= k;
  m.myy *= k;
  return m;
}

LipMoments ComputeMoments(const LipPiece& p) {
  LipMoments m;
  if (p.kind == LipPiece::Kind::kSegment) {
    // P(t) = A + t (B - A), dl = len dt; \int t^k dt and products integrate exactly.
    const double len = (p.end - p.start).norm();
    const Eigen::Vector2d a = p.start, b = p.end;
    m.m0 = len;
    m.mx = len * 0.5 * (a.x() + b.x());
    m.my = len * 0.5 * (a.y() + b.y());
    m.mxx = len * (a.x() * a.x() + a.x() * b.x() + b.x() * b.x()) / 3.0;
    m.myy = len * (a.y() * a.y() + a.y() * b.y() + b.y() * b.y()) / 3.0;
    m.mxy = len * (2 * a.x() * a.y() + a.x() * b.y() + b.x() * a.y() + 2 * b.x() * b.y()) / 6.0;
    return m;
  }
  // Arc: x = cx + r cos th, y = cy + r sin th, dl = r |dth|. Integrate over [t0, t1] with the
  // sign of the sweep folded into dl.
  const double r = p.radius, cx = p.center.x(), cy = p.center.y();
  double t0 = p.theta0, t1 = p.theta0 + p.sweep;
  if (t1 < t0) {
    std::swap(t0, t1);
  }
  const double ic = std::sin(t1) - std::sin(t0);  // \int cos
  const double is = std::cos(t0) - std::cos(t1);  // \int sin
  const double i1 = t1 - t0;
  const double ic2 = 0.5 * i1 + 0.25 * (std::sin(2 * t1) - std::sin(2 * t0));
  const double is2 = 0.5 * i1 - 0.25 * (std::sin(2 * t1) - std::sin(2 * t0));
  const double isc = 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0));
  m.m0 = r * i1;
  m.mx = r * (cx * i1 + r * ic);
  m.my = r * (cy * i1 + r * is);
  m.mxx = r * (cx * cx * i1 + 2 * cx * r * ic + r * r * ic2);
  m.myy = r * (cy * cy * i1 + 2 * cy * r * is + r * r * is2);
  m.mxy = r * (cx * cy * i1 + cx * r * is + cy * r * ic + r * r * isc);
  return m;
}

LipMoments ComputeMoments(const Lip& lip) {
  LipMoments m;
  for (const auto& p : lip.pieces()) {
    m += ComputeMoments(p);
  }
  return m;
}

}  // namespace holdfast
