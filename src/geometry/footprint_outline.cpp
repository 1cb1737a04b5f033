#include "holdfast/geometry/footprint_outline.h"

#include <cmath>
#include <numbers>
#include <vector>

namespace holdfast {
namespace {

// Appends the edge from `start` with the given sweep (rad, 0 for a segment), split in two when
// more than half a turn, so that the bulge stays finite.
void AddEdge(CurvedRing* ring, const LipPiece& piece) {
  if (piece.kind == LipPiece::Kind::kArc && std::abs(piece.sweep) > std::numbers::pi) {
    ring->points.push_back(piece.start);
    ring->bulges.push_back(std::tan(piece.sweep / 8.0));
    ring->points.push_back(piece.PointAt(0.5));
    ring->bulges.push_back(std::tan(piece.sweep / 8.0));
    return;
  }
  ring->points.push_back(piece.start);
  ring->bulges.push_back(piece.kind == LipPiece::Kind::kArc ? std::tan(piece.sweep / 4.0) : 0.0);
}

// Unit tangent of a piece at its start or end, along the lip's direction.
Eigen::Vector2d Tangent(const LipPiece& piece, bool at_end) {
  if (piece.kind == LipPiece::Kind::kSegment) {
    return (piece.end - piece.start).normalized();
  }
  const double theta = piece.theta0 + (at_end ? piece.sweep : 0.0);
  const double s = piece.sweep > 0 ? 1.0 : -1.0;
  return s * Eigen::Vector2d(-std::sin(theta), std::cos(theta));
}

// Outward normal (the lip is counter-clockwise: outside is on the right).
Eigen::Vector2d Outward(const Eigen::Vector2d& tangent) { return {tangent.y(), -tangent.x()}; }

}  // namespace

CurvedRing LipOutline(const Lip& lip) {
  CurvedRing ring;
  for (const LipPiece& piece : lip.pieces()) {
    AddEdge(&ring, piece);
  }
  return ring;
}

CurvedRing FootprintOutline(const Lip& lip, double rim) {
  if (!(rim > 0.0)) {
    return LipOutline(lip);
  }
  const auto& pieces = lip.pieces();
  const std::size_t n = pieces.size();
  // Each piece shifted outward by rim; an arc keeps its centre and sweep (the same bulge).
  std::vector<LipPiece> off(pieces);
  for (std::size_t i = 0; i < n; ++i) {
    off[i].start = pieces[i].start + rim * Outward(Tangent(pieces[i], false));
    off[i].end = pieces[i].end + rim * Outward(Tangent(pieces[i], true));
    if (off[i].kind == LipPiece::Kind::kArc) {
      off[i].radius += rim;
    }
  }
  CurvedRing ring;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const Eigen::Vector2d t0 = Tangent(pieces[i], true), t1 = Tangent(pieces[j], false);
    const double turn = std::atan2(t0.x() * t1.y() - t0.y() * t1.x(), t0.dot(t1));
    Eigen::Vector2d end = off[i].end;
    Eigen::Vector2d next_start = off[j].start;
    if (turn < -1e-12 && pieces[i].kind == LipPiece::Kind::kSegment &&
        pieces[j].kind == LipPiece::Kind::kSegment) {
      // Concave corner between two segments: the offset lines meet at the vertex shifted by
      // rim / cos(turn/2) along the bisector of the outward normals.
      const Eigen::Vector2d bis = (Outward(t0) + Outward(t1)).normalized();
      end = next_start = pieces[i].end + rim / std::cos(turn / 2.0) * bis;
    }
    AddEdge(&ring, off[i]);
    if (turn > 1e-12) {
      ring.points.push_back(end);  // convex corner: an arc of radius rim about the vertex
      ring.bulges.push_back(std::tan(turn / 4.0));
    } else if ((end - next_start).norm() > 1e-15) {
      ring.points.push_back(end);
      ring.bulges.push_back(0.0);
    }
    if (turn < -1e-12) {
      off[j].start = next_start;
    }
  }
  // The first vertex may have moved at a concave corner closing the chain.
  ring.points[0] = off[0].start;
  return ring;
}

}  // namespace holdfast
