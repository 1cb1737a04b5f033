#pragma once
/// @file
/// The lip integrals of the friction model (paper eqs. 12-14, docs/model.md "Slip").
///
/// A twist xi = (vx, vy, omega) describes the part's incipient motion relative to the gripper:
/// the velocity of the part at lip point P is v(P) = (vx - omega y, vy + omega x) = J(P) xi.
/// For omega != 0 the part turns about K = (-vy/omega, vx/omega) with sense s = sign(omega)
/// (+1 counter-clockwise seen from +Z); omega = 0 is a pure translation (K at infinity).
/// Friction on the part at P is -f p(P) v/|v| dl (the paper's t(P) = s (P - K)^perp/|P - K|).
///
/// The dissipation D(xi) = \int p |v| dl is convex and positively homogeneous of degree one; its
/// gradient G = \int p J^T v/|v| dl is the friction wrench per unit f, (F_x, F_y, T_z) of
/// eqs. 12-14 with the opposite sign; equilibrium (eqs. 15, 16, 20) reads L = f G(xi).

#include <Eigen/Core>

#include "holdfast/geometry/lip.h"
#include "holdfast/model/gripper.h"

namespace holdfast {

/// Line pressure along one piece, p(P) = c + g . P (N/m): k (p0 + a x + b y) with c = k p0 and
/// g = k (a, b).
struct AffineLinePressure {
  double c = 0.0;                               ///< N/m
  Eigen::Vector2d g = Eigen::Vector2d::Zero();  ///< N/m^2
  [[nodiscard]] double At(const Eigen::Vector2d& p) const { return c + g.dot(p); }
};

/// D, its gradient and Hessian with respect to xi for one piece.
struct TwistIntegrals {
  double d = 0.0;                               ///< \int p |v| dl, N m/s per unit xi
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  ///< dD/dxi: (N, N, N m)
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();  ///< d2D/dxi2, regularised where v -> 0
  TwistIntegrals& operator+=(const TwistIntegrals& o);
};

/// Integrals about a point K (segments and full circles, closed forms), m and N.
struct PointIntegrals {
  double r = 0.0;                               ///< R = \int p |P - K| dl, N m
  Eigen::Vector2d w = Eigen::Vector2d::Zero();  ///< W = \int p (P - K)/|P - K| dl, N
  /// S = \int p (P - K)(P - K)^T / |P - K|^3 dl (N/m), with the distance of K from the piece
  /// bounded below by about 1e-9 times its length (segments) or radius (circles): S is
  /// log-infinite when K lies on the piece, and serves only Newton's step direction.
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
};

/// Closed form of R, W, S on a straight piece: with P - K = s u + h n along the segment, the
/// integrands reduce to s^k / r^m with r = sqrt(s^2 + h^2), integrated exactly.
PointIntegrals SegmentIntegralsAboutPoint(const LipPiece& segment, const AffineLinePressure& p,
                                          const Eigen::Vector2d& k, bool with_s);

/// Closed form of R, W, S on a full circle (`circle.sweep` = +-2 pi) about a point K off its
/// centre. With t the angle at the centre from the direction of K, rho = |K - c| and
/// q = |P - K|, q^2 = A - B cos t with A = r^2 + rho^2, B = 2 r rho; cos t = (A - q^2) / B turns
/// every even integrand into a polynomial in q^2 over q^m (the odd ones vanish on the full
/// turn), and with t = 2u, q^2 = (r + rho)^2 (1 - k^2 cos^2 u), k = 2 sqrt(r rho) / (r + rho):
///   \int_0^{2 pi} q dt = 4 (r + rho) E(k),   \int_0^{2 pi} dt / q = 4 K(k) / (r + rho),
///   \int_0^{2 pi} q^3 dt = 4/3 (r + rho) (4 A E(k) - (r - rho)^2 K(k)),
///   \int_0^{2 pi} (r - rho)^2 dt / q^3 = 4 E(k) / (r + rho),
/// the complete elliptic integrals of the first and second kind by the arithmetic-geometric
/// mean. The division by B^3 costs digits away from the lip: for 0.2 r <= rho <= 100 r, where
/// IntegrateTwist uses it, the relative error stays below 2e-14 (4e-15 at the ends of that
/// range, 1.3e-14 with K on the lip, where E comes from K(k) ~ 21 and the mean's sum). S is
/// log-infinite when K lies on the circle; K(k) is taken at k' = sqrt(1 - k^2) >= 1e-9 there,
/// which bounds S like the floor of the segments and changes R and W by below 1e-16.
PointIntegrals CircleIntegralsAboutPoint(const LipPiece& circle, const AffineLinePressure& p,
                                         const Eigen::Vector2d& k, bool with_s);

/// The same integrals by composite Gauss-Legendre quadrature on any piece (for tests).
PointIntegrals QuadratureIntegralsAboutPoint(const LipPiece& piece, const AffineLinePressure& p,
                                             const Eigen::Vector2d& k, int panels, int order);

/// D, G and (if `with_hessian`) H of one piece for the twist xi. Segments near K use the closed
/// form above; segments far from K use 8-point Gauss. Full circles use their closed form for
/// 0.2 r <= |K - c| <= 100 r and otherwise the periodic trapezoidal rule, whose error falls
/// like (rho / r)^n or (r / rho)^n with n points (n <= 28 there; 8 points are exact for a
/// translation and for K at the centre). Other arcs use composite Gauss-Legendre rules sized
/// from the analytic (Bernstein-ellipse) error bound, below about 1e-14 relative: 16-point
/// panels in the angle for K far from the arc, and, when K is near or on the arc, panels of
/// bounded order on each side of the arc point nearest K after the sinh transformation
/// psi = eps sinh(tau) of the half-angle (Johnston and Elliott 2005).
TwistIntegrals IntegrateTwist(const LipPiece& piece, const AffineLinePressure& p,
                              const Eigen::Vector3d& xi, bool with_hessian);

/// Convert integrals about K to the twist form for a twist with omega != 0 and rotation point K:
/// D = |omega| R, G = s (-W_y, W_x, R + K . W), H = B S B^T / |omega|, B = [I; (-y_K, x_K)].
TwistIntegrals TwistFromPoint(const PointIntegrals& pi, const Eigen::Vector2d& k, double omega);

/// The dissipation D, its gradient and Hessian summed over all lips for twist xi (gripper
/// frame): the building block of SolveFriction (model/friction_solve.h), here for its tests.
TwistIntegrals GripperTwistIntegrals(const Gripper& gripper, const PressureField& field,
                                     const Eigen::Vector3d& xi, bool with_hessian);

}  // namespace holdfast
