#include "holdfast/geometry/lip.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "text/enum_names.h"

namespace holdfast {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Matrix2d Rotation(double angle) { return Eigen::Rotation2Dd(angle).toRotationMatrix(); }

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

LipPiece Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  LipPiece p;
  p.kind = LipPiece::Kind::kSegment;
  p.start = a;
  p.end = b;
  return p;
}

LipPiece Arc(const Eigen::Vector2d& c, double r, double theta0, double sweep) {
  LipPiece p;
  p.kind = LipPiece::Kind::kArc;
  p.center = c;
  p.radius = r;
  p.theta0 = theta0;
  p.sweep = sweep;
  p.start = c + r * Eigen::Vector2d(std::cos(theta0), std::sin(theta0));
  p.end = c + r * Eigen::Vector2d(std::cos(theta0 + sweep), std::sin(theta0 + sweep));
  return p;
}

bool Finite(const Eigen::Vector2d& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

void RequirePositive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0.0)) {
    std::ostringstream os;
    os << what << " must be a positive finite number (got " << v << ")";
    throw GeometryError(os.str());
  }
}

void RequirePlacement(const Eigen::Vector2d& center, double angle) {
  if (!Finite(center)) {
    throw GeometryError("lip centre must be finite");
  }
  if (!std::isfinite(angle)) {
    throw GeometryError("lip angle must be finite");
  }
}

// Proper or touching intersection of segments [a, b] and [c, d].
bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double scale = std::max({(b - a).norm(), (d - c).norm(), 1e-300});
  const double eps = 1e-12 * scale * scale;
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
      ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))) {
    return true;
  }
  auto on_segment = [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                        const Eigen::Vector2d& r, double cr) {
    // r lies on [p, q]?
    if (std::abs(cr) > eps) {
      return false;
    }
    return (r - p).dot(r - q) <= eps;
  };
  return on_segment(a, b, c, d1) || on_segment(a, b, d, d2) || on_segment(c, d, a, d3) ||
         on_segment(c, d, b, d4);
}

}  // namespace

double LipPiece::Length() const {
  return kind == Kind::kSegment ? (end - start).norm() : radius * std::abs(sweep);
}

Eigen::Vector2d LipPiece::PointAt(double t) const {
  if (kind == Kind::kSegment) {
    return start + t * (end - start);
  }
  const double th = theta0 + t * sweep;
  return center + radius * Eigen::Vector2d(std::cos(th), std::sin(th));
}

// The canonical name first; "oval" and "slot" are other names of the rounded rectangle.
constexpr std::array<text::EnumName<LipShape>, 7> kShapeNames{{
    {LipShape::kCircle, "circle"},
    {LipShape::kSquare, "square"},
    {LipShape::kRectangle, "rectangle"},
    {LipShape::kRoundedRectangle, "rounded_rectangle"},
    {LipShape::kRoundedRectangle, "oval"},
    {LipShape::kRoundedRectangle, "slot"},
    {LipShape::kPolygon, "polygon"},
}};

std::string_view ToString(LipShape shape) { return text::NameOf(kShapeNames, shape); }

LipShape LipShapeFromString(std::string_view name) {
  return text::ValueOf(kShapeNames, name, "shape");
}

std::string LipShapeNames() { return text::NameList(kShapeNames); }

Lip::Lip(LipShape shape, std::vector<LipPiece> pieces, const Eigen::Vector2d& center)
    : shape_(shape), pieces_(std::move(pieces)), center_(center) {}

Lip Lip::Circle(double radius, const Eigen::Vector2d& center) {
  RequirePositive(radius, "circle radius");
  RequirePlacement(center, 0.0);
  return Lip(LipShape::kCircle, {Arc(center, radius, 0.0, 2.0 * kPi)}, center);
}

Lip Lip::Square(double side, const Eigen::Vector2d& center, double angle) {
  RequirePositive(side, "square side");
  Lip lip = Rectangle(Eigen::Vector2d(side, side), center, angle);
  lip.shape_ = LipShape::kSquare;
  return lip;
}

Lip Lip::Rectangle(const Eigen::Vector2d& size, const Eigen::Vector2d& center, double angle) {
  RequirePositive(size.x(), "rectangle width");
  RequirePositive(size.y(), "rectangle height");
  Lip lip = RoundedRectangle(size, 0.0, center, angle);
  lip.shape_ = LipShape::kRectangle;
  return lip;
}

Lip Lip::RoundedRectangle(const Eigen::Vector2d& size, double corner_radius,
                          const Eigen::Vector2d& center, double angle) {
  RequirePositive(size.x(), "rounded rectangle width");
  RequirePositive(size.y(), "rounded rectangle height");
  RequirePlacement(center, angle);
  const double r = corner_radius;
  if (!(std::isfinite(r) && r >= 0.0 && r <= 0.5 * std::min(size.x(), size.y()) * (1 + 1e-12))) {
    throw GeometryError("corner radius must be in [0, min(size)/2]");
  }
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  const Eigen::Matrix2d q = Rotation(angle);
  auto place = [&](double x, double y) -> Eigen::Vector2d {
    return center + q * Eigen::Vector2d(x, y);
  };
  std::vector<LipPiece> pieces;
  // Counter-clockwise from the bottom edge; an arc at each corner when r > 0. Edges that shrink
  // to nothing (an oval's short sides) are left out.
  const double ex = hx - r, ey = hy - r;
  const double min_edge = 1e-12 * std::max(hx, hy);
  struct Corner {
    double cx, cy, th;
  };
  const Corner corners[4] = {
      {ex, -ey, -0.5 * kPi}, {ex, ey, 0.0}, {-ex, ey, 0.5 * kPi}, {-ex, -ey, kPi}};
  const Eigen::Vector2d edge_start[4] = {{-ex, -hy}, {hx, -ey}, {ex, hy}, {-hx, ey}};
  const Eigen::Vector2d edge_end[4] = {{ex, -hy}, {hx, ey}, {-ex, hy}, {-hx, -ey}};
  for (int i = 0; i < 4; ++i) {
    if ((edge_end[i] - edge_start[i]).norm() > min_edge) {
      pieces.push_back(Segment(place(edge_start[i].x(), edge_start[i].y()),
                               place(edge_end[i].x(), edge_end[i].y())));
    }
    if (r > 0.0) {
      const Corner& c = corners[i];
      pieces.push_back(Arc(place(c.cx, c.cy), r, c.th + angle, 0.5 * kPi));
    }
  }
  return Lip(LipShape::kRoundedRectangle, std::move(pieces), center);
}

Lip Lip::Polygon(const std::vector<Eigen::Vector2d>& local_vertices, const Eigen::Vector2d& center,
                 double angle) {
  RequirePlacement(center, angle);
  const size_t n = local_vertices.size();
  if (n < 3) {
    throw GeometryError("polygon lip needs at least 3 vertices");
  }
  double extent = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (!Finite(local_vertices[i])) {
      throw GeometryError("polygon lip vertex " + std::to_string(i) + " is not finite");
    }
    extent = std::max(extent, local_vertices[i].cwiseAbs().maxCoeff());
  }
  double twice_area = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const auto& a = local_vertices[i];
    const auto& b = local_vertices[(i + 1) % n];
    if ((b - a).norm() <= 1e-12 * extent) {
      throw GeometryError("polygon lip has repeated vertices " + std::to_string(i) + " and " +
                          std::to_string((i + 1) % n));
    }
    twice_area += Cross(a, b);
  }
  if (!(std::abs(twice_area) > 1e-12 * extent * extent)) {
    throw GeometryError("polygon lip has zero area");
  }
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) {
        continue;  // neighbours share a vertex
      }
      if (SegmentsIntersect(local_vertices[i], local_vertices[(i + 1) % n], local_vertices[j],
                            local_vertices[(j + 1) % n])) {
        throw GeometryError("polygon lip is self-intersecting (edges " + std::to_string(i) +
                            " and " + std::to_string(j) + ")");
      }
    }
  }
  std::vector<Eigen::Vector2d> v = local_vertices;
  if (twice_area < 0.0) {
    std::reverse(v.begin(), v.end());
  }
  const Eigen::Matrix2d q = Rotation(angle);
  std::vector<LipPiece> pieces;
  for (size_t i = 0; i < n; ++i) {
    pieces.push_back(Segment(center + q * v[i], center + q * v[(i + 1) % n]));
  }
  return Lip(LipShape::kPolygon, std::move(pieces), center);
}

double Lip::Length() const {
  double sum = 0.0;
  for (const auto& p : pieces_) {
    sum += p.Length();
  }
  return sum;
}

// Green's theorem: A = 1/2 \oint (x dy - y dx), A c_x = 1/2 \oint x^2 dy, A c_y = -1/2 \oint y^2
// dx.
namespace {
struct AreaTerms {
  double a = 0, qx = 0, qy = 0;
};

AreaTerms PieceAreaTerms(const LipPiece& p) {
  AreaTerms t;
  if (p.kind == LipPiece::Kind::kSegment) {
    const double x0 = p.start.x(), y0 = p.start.y(), x1 = p.end.x(), y1 = p.end.y();
    t.a = 0.5 * (x0 * y1 - x1 * y0);
    // \int x^2 dy along the segment, x linear: (y1-y0)(x0^2 + x0 x1 + x1^2)/3.
    t.qx = 0.5 * (y1 - y0) * (x0 * x0 + x0 * x1 + x1 * x1) / 3.0;
    t.qy = -0.5 * (x1 - x0) * (y0 * y0 + y0 * y1 + y1 * y1) / 3.0;
    return t;
  }
  const double cx = p.center.x(), cy = p.center.y(), r = p.radius;
  const double t0 = p.theta0, t1 = p.theta0 + p.sweep;
  const double s0 = std::sin(t0), s1 = std::sin(t1), c0 = std::cos(t0), c1 = std::cos(t1);
  // x = cx + r cos, y = cy + r sin; x dy - y dx = (r (cx cos + cy sin) + r^2) dth.
  t.a = 0.5 * (r * (cx * (s1 - s0) - cy * (c1 - c0)) + r * r * (t1 - t0));
  // \int x^2 dy = \int (cx + r cos)^2 r cos dth.
  auto int_cos2 = [](double a, double b) {
    return 0.5 * (b - a) + 0.25 * (std::sin(2 * b) - std::sin(2 * a));
  };
  auto int_sin2 = [](double a, double b) {
    return 0.5 * (b - a) - 0.25 * (std::sin(2 * b) - std::sin(2 * a));
  };
  auto int_cos3 = [](double a, double b) {
    return (std::sin(b) - std::pow(std::sin(b), 3) / 3.0) -
           (std::sin(a) - std::pow(std::sin(a), 3) / 3.0);
  };
  auto int_sin3 = [](double a, double b) {
    return (-std::cos(b) + std::pow(std::cos(b), 3) / 3.0) -
           (-std::cos(a) + std::pow(std::cos(a), 3) / 3.0);
  };
  t.qx = 0.5 * (cx * cx * r * (s1 - s0) + 2 * cx * r * r * int_cos2(t0, t1) +
                r * r * r * int_cos3(t0, t1));
  // \int y^2 dx = -\int (cy + r sin)^2 r sin dth.
  const double int_y2dx =
      -(cy * cy * r * (c0 - c1) + 2 * cy * r * r * int_sin2(t0, t1) + r * r * r * int_sin3(t0, t1));
  t.qy = -0.5 * int_y2dx;
  return t;
}
}  // namespace

double Lip::Area() const {
  double a = 0.0;
  for (const auto& p : pieces_) {
    a += PieceAreaTerms(p).a;
  }
  return a;
}

Eigen::Vector2d Lip::AreaCentroid() const {
  AreaTerms sum;
  for (const auto& p : pieces_) {
    const AreaTerms t = PieceAreaTerms(p);
    sum.a += t.a;
    sum.qx += t.qx;
    sum.qy += t.qy;
  }
  return Eigen::Vector2d(sum.qx / sum.a, sum.qy / sum.a);
}

double Lip::Radius() const {
  const Eigen::Vector2d c = AreaCentroid();
  double r = 0.0;
  for (const auto& p : pieces_) {
    r = std::max(r, (p.start - c).norm());
    if (p.kind == LipPiece::Kind::kArc) {
      r = std::max(r, (p.center - c).norm() + p.radius);
    }
  }
  return r;
}

Eigen::AlignedBox2d Lip::BoundingBox() const {
  Eigen::AlignedBox2d box;
  for (const auto& p : pieces_) {
    box.extend(p.start);
    box.extend(p.end);
    if (p.kind != LipPiece::Kind::kArc) {
      continue;
    }
    // The arc's extreme points in x and y: angles k pi / 2 inside its sweep.
    const double lo = std::min(p.theta0, p.theta0 + p.sweep);
    const double hi = std::max(p.theta0, p.theta0 + p.sweep);
    const double quarter = 0.5 * std::numbers::pi;
    for (double k = std::ceil(lo / quarter); k * quarter <= hi; k += 1.0) {
      box.extend(p.center +
                 p.radius * Eigen::Vector2d(std::cos(k * quarter), std::sin(k * quarter)));
    }
  }
  return box;
}

std::vector<Eigen::Vector2d> Lip::Vertices() const {
  std::vector<Eigen::Vector2d> v;
  if (shape_ == LipShape::kCircle) {
    return v;
  }
  for (const auto& p : pieces_) {
    if (p.kind == LipPiece::Kind::kSegment) {
      if (v.empty() || (v.back() - p.start).norm() > 0.0) {
        v.push_back(p.start);
      }
      v.push_back(p.end);
    }
  }
  if (v.size() > 1 && (v.front() - v.back()).norm() == 0.0) {
    v.pop_back();
  }
  return v;
}

Lip Lip::Transformed(const Eigen::Matrix2d& q, const Eigen::Vector2d& t) const {
  const double det = q.determinant();
  std::vector<LipPiece> out;
  out.reserve(pieces_.size());
  for (const auto& p : pieces_) {
    if (p.kind == LipPiece::Kind::kSegment) {
      out.push_back(Segment(q * p.start + t, q * p.end + t));
    } else {
      const Eigen::Vector2d c = q * p.center + t;
      const Eigen::Vector2d s = q * p.start + t - c;
      out.push_back(Arc(c, p.radius, std::atan2(s.y(), s.x()), det > 0 ? p.sweep : -p.sweep));
    }
  }
  if (det < 0) {
    // Reflection: reverse the chain to keep it counter-clockwise.
    std::reverse(out.begin(), out.end());
    for (auto& p : out) {
      if (p.kind == LipPiece::Kind::kSegment) {
        std::swap(p.start, p.end);
      } else {
        p = Arc(p.center, p.radius, p.theta0 + p.sweep, -p.sweep);
      }
    }
  }
  return Lip(shape_, std::move(out), q * center_ + t);
}

void GaussLegendre01(int order, std::vector<double>* nodes, std::vector<double>* weights) {
  if (order < 1 || order > 64) {
    throw std::invalid_argument("Gauss-Legendre order must be 1..64");
  }
  nodes->assign(order, 0.0);
  weights->assign(order, 0.0);
  // Newton iteration on P_n from the Chebyshev guess; nodes on [-1, 1] then mapped to [0, 1].
  for (int i = 0; i < order; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (order + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= order; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = order * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) {
        break;
      }
    }
    (*nodes)[i] = 0.5 * (1.0 - x);
    (*weights)[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2/((1-x^2) P'^2) on [-1,1], halved
  }
}

std::vector<LipSample> SampleLip(const Lip& lip, int panels_per_piece, int order) {
  if (panels_per_piece < 1) {
    throw std::invalid_argument("panels_per_piece must be >= 1");
  }
  std::vector<double> x, w;
  GaussLegendre01(order, &x, &w);
  std::vector<LipSample> out;
  for (const auto& p : lip.pieces()) {
    int panels = panels_per_piece;
    if (p.kind == LipPiece::Kind::kArc) {
      panels *= std::max(1, static_cast<int>(std::ceil(std::abs(p.sweep) / (0.5 * kPi) - 1e-9)));
    }
    const double len = p.Length();
    for (int k = 0; k < panels; ++k) {
      for (int i = 0; i < order; ++i) {
        const double t = (k + x[i]) / panels;
        LipSample s;
        s.point = p.PointAt(t);
        if (p.kind == LipPiece::Kind::kSegment) {
          s.tangent = (p.end - p.start).normalized();
        } else {
          const double th = p.theta0 + t * p.sweep;
          s.tangent = (p.sweep > 0 ? 1.0 : -1.0) * Eigen::Vector2d(-std::sin(th), std::cos(th));
        }
        s.weight = w[i] * len / panels;
        out.push_back(s);
      }
    }
  }
  return out;
}

}  // namespace holdfast
