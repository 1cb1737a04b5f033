#pragma once
/// @file
/// The lip of a suction cup: the closed curve in the face plane (z = 0) that touches the part.
///
/// A lip is a closed chain of pieces, each a straight segment or a circular arc, in the gripper
/// frame (metres), oriented counter-clockwise so that it encloses a positive area. Every shape
/// of docs/model.md ("Lips") maps onto this form: a circle is one arc, a square, a rectangle or a
/// polygon are segments, a rounded rectangle (oval, slot cup) is four segments and four arcs.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace holdfast {

/// Thrown for a lip that is not a simple closed curve of positive size (misuse of the API or
/// bad input; the message says what is wrong).
class GeometryError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One piece of a lip.
struct LipPiece {
  enum class Kind { kSegment, kArc };
  Kind kind = Kind::kSegment;
  /// Segment: start and end points, m. Arc: its start and end points too (kept for vertices).
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  /// Arc only: centre (m), radius (m), start angle (rad) and signed sweep (rad, > 0 is CCW).
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double theta0 = 0.0;
  double sweep = 0.0;

  /// Length of the piece, m.
  [[nodiscard]] double Length() const;
  /// Point at parameter t in [0, 1] (uniform in arc length), m.
  [[nodiscard]] Eigen::Vector2d PointAt(double t) const;
};

/// The named lip shapes of docs/outputs.md.
enum class LipShape { kCircle, kSquare, kRectangle, kRoundedRectangle, kPolygon };

/// "circle", "square", "rectangle", "rounded_rectangle", "polygon".
std::string_view ToString(LipShape shape);
/// Inverse of ToString; also accepts "oval" and "slot" for kRoundedRectangle. Throws
/// std::invalid_argument listing the valid names.
LipShape LipShapeFromString(std::string_view name);
/// Every name LipShapeFromString takes, ", "-separated.
std::string LipShapeNames();

/// A closed, simple, counter-clockwise lip curve placed in the gripper frame.
class Lip {
 public:
  /// Circle of radius r (m) centred at `center` (m).
  static Lip Circle(double radius, const Eigen::Vector2d& center);
  /// Square of side L (m), centred at `center`, turned by `angle` (rad) about Z.
  static Lip Square(double side, const Eigen::Vector2d& center, double angle);
  /// Rectangle of size (sx, sy) (m) in its own axes, centred at `center`, turned by `angle`.
  static Lip Rectangle(const Eigen::Vector2d& size, const Eigen::Vector2d& center, double angle);
  /// Rectangle of size (sx, sy) with corners rounded to `corner_radius` (m), 0 <= r <= min/2.
  /// r = min(sx, sy)/2 is an oval (slot cup); r = 0 is a plain rectangle.
  static Lip RoundedRectangle(const Eigen::Vector2d& size, double corner_radius,
                              const Eigen::Vector2d& center, double angle);
  /// Simple polygon given by its vertices relative to `center` (m), turned by `angle` (rad).
  /// Either orientation is accepted; it is stored counter-clockwise. Throws GeometryError for
  /// fewer than three vertices, repeated consecutive vertices, zero area or self-intersection.
  static Lip Polygon(const std::vector<Eigen::Vector2d>& local_vertices,
                     const Eigen::Vector2d& center, double angle);

  [[nodiscard]] LipShape shape() const { return shape_; }
  [[nodiscard]] const std::vector<LipPiece>& pieces() const { return pieces_; }
  /// The reference point the shape was placed at, m.
  [[nodiscard]] const Eigen::Vector2d& center() const { return center_; }

  /// Total lip length, m.
  [[nodiscard]] double Length() const;
  /// Enclosed area A (m^2), on which the vacuum acts.
  [[nodiscard]] double Area() const;
  /// Centroid of the enclosed area, m: where the vacuum force acts (docs/model.md).
  [[nodiscard]] Eigen::Vector2d AreaCentroid() const;
  /// Largest distance from the area centroid to the lip, m: a length scale of the cup.
  [[nodiscard]] double Radius() const;
  /// The smallest axis-aligned box holding the lip, m (exact: arcs add their extreme points).
  [[nodiscard]] Eigen::AlignedBox2d BoundingBox() const;
  /// The corner points of the lip (segment ends), m; empty for a circle.
  [[nodiscard]] std::vector<Eigen::Vector2d> Vertices() const;

  /// The lip mapped by x -> Q x + t, with Q orthogonal (a rotation or a reflection). The result
  /// is counter-clockwise again (a reflection reverses the piece order).
  [[nodiscard]] Lip Transformed(const Eigen::Matrix2d& q, const Eigen::Vector2d& t) const;

 private:
  Lip(LipShape shape, std::vector<LipPiece> pieces, const Eigen::Vector2d& center);
  LipShape shape_;
  std::vector<LipPiece> pieces_;
  Eigen::Vector2d center_;
};

/// A point on a lip with its quadrature weight: for sampling-based checks and plots.
struct LipSample {
  Eigen::Vector2d point;    ///< m
  Eigen::Vector2d tangent;  ///< unit, along the counter-clockwise direction
  double weight;            ///< m of lip length this sample stands for
};

/// Composite Gauss-Legendre sampling: every piece is cut into `panels_per_piece` equal panels
/// (arcs: at least one panel per quarter turn, scaled by `panels_per_piece`) with `order`
/// points each. Weights integrate polynomials in arc length of degree 2*order-1 exactly per
/// panel.
std::vector<LipSample> SampleLip(const Lip& lip, int panels_per_piece, int order);

/// Gauss-Legendre nodes and weights on [0, 1] for 1 <= order <= 16.
void GaussLegendre01(int order, std::vector<double>* nodes, std::vector<double>* weights);

}  // namespace holdfast
