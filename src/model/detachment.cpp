#include "holdfast/model/detachment.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace holdfast {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A pressure along an arc: p(th) = c + A cos th + B sin th.
struct Sinusoid {
  double c, A, B;
  double At(double th) const { return c + A * std::cos(th) + B * std::sin(th); }
};

Sinusoid OnArc(const PressureField& f, double k, const LipPiece& arc) {
  const double r = arc.radius;
  return {k * (f.p0 + f.a * arc.center.x() + f.b * arc.center.y()), k * f.a * r, k * f.b * r};
}

// Angles in [lo, lo + span] at which cos(th - phi) takes its extreme: phi and phi + pi.
// Appends every th = phi + j pi that lies in the span.
void AppendAnglesIn(double phi, double lo, double span, std::vector<double>* out) {
  for (int j = -4; j <= 4; ++j) {
    const double th = phi + j * std::numbers::pi;
    if (th >= lo && th <= lo + span) {
      out->push_back(th);
    }
  }
}

// Arc sweep as an increasing interval [lo, lo + span].
void ArcInterval(const LipPiece& arc, double* lo, double* span) {
  *span = std::abs(arc.sweep);
  *lo = arc.sweep >= 0 ? arc.theta0 : arc.theta0 + arc.sweep;
}

void Consider(double value, int cup, const Eigen::Vector2d& p, PressureMinimum* best) {
  if (best->cup < 0 || value < best->value) {
    best->value = value;
    best->cup = cup;
    best->point = p;
  }
}

Eigen::Vector2d ArcPoint(const LipPiece& arc, double th) {
  return arc.center + arc.radius * Eigen::Vector2d(std::cos(th), std::sin(th));
}

}  // namespace

PressureMinimum MinimumPressureOnCup(const Gripper& gripper, int cup, const PressureField& field) {
  PressureMinimum best;
  const Cup& c = gripper.cups().at(cup);
  const double k = c.stiffness;
  for (const auto& piece : c.lip.pieces()) {
    Consider(field.At(piece.start, k), cup, piece.start, &best);
    Consider(field.At(piece.end, k), cup, piece.end, &best);
    if (piece.kind != LipPiece::Kind::kArc) {
      continue;
    }
    // Interior minimum where the lip faces -(a, b).
    if (field.a == 0.0 && field.b == 0.0) {
      continue;
    }
    double lo, span;
    ArcInterval(piece, &lo, &span);
    std::vector<double> ths;
    AppendAnglesIn(std::atan2(-field.b, -field.a), lo, span, &ths);
    for (double th : ths) {
      Consider(field.At(ArcPoint(piece, th), k), cup, ArcPoint(piece, th), &best);
    }
  }
  return best;
}

PressureMinimum MinimumPressure(const Gripper& gripper, const PressureField& field) {
  PressureMinimum best;
  for (int i = 0; i < static_cast<int>(gripper.cups().size()); ++i) {
    const PressureMinimum m = MinimumPressureOnCup(gripper, i, field);
    Consider(m.value, m.cup, m.point, &best);
  }
  return best;
}

std::string LipsUnloadedReason(const Gripper& gripper, const PressureField& field) {
  const PressureMinimum pmin = MinimumPressure(gripper, field);
  const double p_scale = std::abs(field.p0) + gripper.Extent() * std::hypot(field.a, field.b);
  if (pmin.value >= -1e-12 * p_scale && gripper.TotalLineLoad(field) > 0.0) {
    return {};
  }
  std::ostringstream os;
  os << "the lip pressure is negative (" << pmin.value << " N/m at cup " << pmin.cup
     << "): the cup detaches before it can slip";
  return os.str();
}

namespace {

// Running maximum of the ratio -p_load/p_vac (the vl at which a lip point touches p = 0), the
// running minimum of the upper bounds where p_vac < 0, and "impossible" where p_vac <= 0 and
// p_load < 0.
struct RatioState {
  Detachment d;
  bool any = false;
  void Point(double pl, double pv, int cup, const Eigen::Vector2d& pt) {
    if (pv > 0.0) {
      const double vl = -pl / pv;
      if (!any || vl > d.vl_min) {
        d.vl_min = vl;
        d.cup = cup;
        d.point = pt;
        any = true;
      }
    } else if (pv < 0.0) {
      const double vl = -pl / pv;
      if (vl < d.vl_max) {
        d.vl_max = vl;
        d.upper_cup = cup;
        d.upper_point = pt;
      }
    } else if (pl < 0.0) {
      d.vl_min = kInf;
      d.cup = cup;
      d.point = pt;
      any = true;
    }
  }
};

}  // namespace

Detachment MinimumVacuum(const Gripper& gripper, const Wrench& load) {
  const PressureField fl = gripper.LoadField(load);
  const PressureField fv = gripper.VacuumField();
  RatioState st;
  st.d.vl_min = -kInf;
  const auto& cups = gripper.cups();
  for (int i = 0; i < static_cast<int>(cups.size()); ++i) {
    const double k = cups[i].stiffness;
    for (const auto& piece : cups[i].lip.pieces()) {
      // Along a straight piece both pressures are affine, so the ratio is monotone between
      // zeros of p_vac: the ends decide, plus the point where p_vac changes sign.
      st.Point(fl.At(piece.start, k), fv.At(piece.start, k), i, piece.start);
      st.Point(fl.At(piece.end, k), fv.At(piece.end, k), i, piece.end);
      if (piece.kind == LipPiece::Kind::kSegment) {
        const double v0 = fv.At(piece.start, k), v1 = fv.At(piece.end, k);
        if ((v0 > 0) != (v1 > 0)) {
          const double t = v0 / (v0 - v1);
          const Eigen::Vector2d pt = piece.PointAt(t);
          st.Point(fl.At(pt, k), 0.0, i, pt);
        }
        continue;
      }
      // On an arc, p_load = cL + AL cos + BL sin and p_vac = cV + AV cos + BV sin. The ratio
      // -pL/pV is stationary where (pL' pV - pL pV') = 0, which reduces to
      //   alpha sin th + beta cos th + gamma = 0  with
      //   alpha = cL AV - AL cV, beta = BL cV - cL BV, gamma = BL AV - AL BV.
      const Sinusoid L = OnArc(fl, k, piece), V = OnArc(fv, k, piece);
      double lo, span;
      ArcInterval(piece, &lo, &span);
      std::vector<double> ths;
      const double alpha = L.c * V.A - L.A * V.c, beta = L.B * V.c - L.c * V.B,
                   gamma = L.B * V.A - L.A * V.B;
      const double rho = std::hypot(alpha, beta);
      if (rho > 0.0 && std::abs(gamma) <= rho) {
        // rho cos(th - phi) = -gamma with (alpha, beta) = rho (sin phi, cos phi).
        const double phi = std::atan2(alpha, beta), dth = std::acos(-gamma / rho);
        for (double base : {phi + dth, phi - dth}) {
          for (int j = -3; j <= 3; ++j) {
            const double th = base + j * kTwoPi;
            if (th >= lo && th <= lo + span) {
              ths.push_back(th);
            }
          }
        }
      }
      // Zeros of p_vac on the arc (only if the vacuum alone lifts part of it).
      const double rv = std::hypot(V.A, V.B);
      if (rv > 0.0 && std::abs(V.c) <= rv) {
        const double phi = std::atan2(V.B, V.A), dth = std::acos(-V.c / rv);
        for (double base : {phi + dth, phi - dth}) {
          for (int j = -3; j <= 3; ++j) {
            const double th = base + j * kTwoPi;
            if (th >= lo && th <= lo + span) {
              st.Point(L.At(th), 0.0, i, ArcPoint(piece, th));
            }
          }
        }
      }
      // Minimum of p_load over the arc where p_vac <= 0 is covered by the zeros above and the
      // extremes of p_load inside that region:
      std::vector<double> ext;
      if (L.A != 0.0 || L.B != 0.0) {
        AppendAnglesIn(std::atan2(L.B, L.A), lo, span, &ext);
      }
      for (double th : ext) {
        if (V.At(th) <= 0.0) {
          st.Point(L.At(th), 0.0, i, ArcPoint(piece, th));
        }
      }
      for (double th : ths) {
        st.Point(L.At(th), V.At(th), i, ArcPoint(piece, th));
      }
    }
  }
  return st.d;
}

}  // namespace holdfast
