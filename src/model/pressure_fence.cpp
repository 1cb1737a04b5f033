#include "holdfast/model/pressure_fence.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace holdfast {
namespace {

using Vec = Eigen::Vector2d;

// Outward unit normal of a piece at parameter t: the counter-clockwise tangent turned by -90
// degrees, (t_y, -t_x).
Vec PieceNormal(const LipPiece& piece, double t) {
  if (piece.kind == LipPiece::Kind::kSegment) {
    const Vec d = (piece.end - piece.start).normalized();
    return {d.y(), -d.x()};
  }
  const double th = piece.theta0 + piece.sweep * t;
  return (piece.sweep >= 0 ? 1.0 : -1.0) * Vec(std::cos(th), std::sin(th));
}

double SignedAngle(const Vec& from, const Vec& to) {
  return std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));
}

}  // namespace

std::vector<FencePoint> FencePolyline(const Lip& lip, const PressureField& field, double k,
                                      double scale, int samples_per_piece) {
  if (samples_per_piece < 2) {
    throw std::invalid_argument("FencePolyline: samples_per_piece must be >= 2, got " +
                                std::to_string(samples_per_piece));
  }
  std::vector<FencePoint> out;
  auto push = [&](const Vec& p, const Vec& n) {
    const double value = field.At(p, k);
    out.push_back({p, n, value, p + scale * value * n});
  };
  const auto& pieces = lip.pieces();
  const std::size_t m = pieces.size();
  for (std::size_t j = 0; j < m; ++j) {
    const LipPiece& piece = pieces[j];
    const LipPiece& next = pieces[(j + 1) % m];
    const Vec n_end = PieceNormal(piece, 1.0);
    const Vec n_next = PieceNormal(next, 0.0);
    const double turn = SignedAngle(n_end, n_next);
    const bool smooth = std::abs(turn) < 1e-9;
    // The end point is the next piece's start: kept only where the normal jumps there.
    const int last = smooth ? samples_per_piece - 2 : samples_per_piece - 1;
    for (int i = 0; i <= last; ++i) {
      const double t = static_cast<double>(i) / (samples_per_piece - 1);
      push(i == samples_per_piece - 1 ? piece.end : piece.PointAt(t), PieceNormal(piece, t));
    }
    // The normal turns through the corner where the fence goes round its outside: a convex
    // corner for p > 0, a concave one for p < 0. On the other side the two edges' fences cross
    // each other, and nothing is added.
    if (!smooth && turn * field.At(piece.end, k) > 0.0) {
      for (int i = 1; i < kFenceCornerSteps; ++i) {
        const double a = turn * i / kFenceCornerSteps;
        const Vec n(std::cos(a) * n_end.x() - std::sin(a) * n_end.y(),
                    std::sin(a) * n_end.x() + std::cos(a) * n_end.y());
        push(piece.end, n);
      }
    }
  }
  return out;
}

}  // namespace holdfast
