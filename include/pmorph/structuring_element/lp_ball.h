// pmorph: analytic point structuring elements, the Lp balls of Eq. 7 (sphere, cube, octahedron, any p >= 1).
#ifndef PMORPH_STRUCTURING_ELEMENT_LP_BALL_H
#define PMORPH_STRUCTURING_ELEMENT_LP_BALL_H

#include <pmorph/error.h>
#include <pmorph/point_cloud.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace pmorph {

/// \name Norm policies of Lp_ball
/// Each gives the unit ball's gauge `operator()`, its gradient, the support function of the unit ball
/// (the dual norm), the support point, the directions along the face of the unit ball supporting a
/// direction (polyhedral norms; `tolerance` on the direction's components), and the extreme ratios |u|_2 / |u|_p that bound the ball between
/// two Euclidean spheres. The exponent is a compile-time choice so that the sphere pays for nothing else.
/// @{

/// p = 2: the Euclidean ball (the sphere element).
struct L2_norm {
  static constexpr bool is_euclidean = true;
  double exponent() const { return 2; }
  double operator()(const Vector3& v) const { return v.norm(); }
  Vector3 gradient(const Vector3& v) const {
    const double n = v.norm();
    return n > 0 ? Vector3(v / n) : Vector3::UnitZ();
  }
  double dual(const Vector3& d) const { return d.norm(); }
  Vector3 support_point(const Vector3& d) const { return gradient(d); }
  double max_ratio() const { return 1; }
  double min_ratio() const { return 1; }
  double max_gradient_norm() const { return 1; }
  int support_face_directions(const Vector3&, double, Vector3*) const { return 0; }
  std::string name() const { return "sphere"; }
};

/// p = 1: the octahedron.
struct L1_norm {
  static constexpr bool is_euclidean = false;
  double exponent() const { return 1; }
  double operator()(const Vector3& v) const { return v.cwiseAbs().sum(); }
  Vector3 gradient(const Vector3& v) const {
    Vector3 g;
    for (int a = 0; a < 3; ++a) g[a] = v[a] > 0 ? 1.0 : (v[a] < 0 ? -1.0 : 0.0);
    if (g.isZero()) g = Vector3::UnitZ();
    return g;
  }
  double dual(const Vector3& d) const { return d.cwiseAbs().maxCoeff(); }
  Vector3 support_point(const Vector3& d) const {
    int k = 0;
    d.cwiseAbs().maxCoeff(&k);
    Vector3 u = Vector3::Zero();
    u[k] = d[k] >= 0 ? 1 : -1;
    return u;
  }
  double max_ratio() const { return 1; }
  double min_ratio() const { return 1 / std::sqrt(3.0); }
  double max_gradient_norm() const { return std::sqrt(3.0); }
  // The face supporting d has the vertices sign(d_a) e_a of the components within `tolerance` of the
  // largest: one (a vertex), two (an edge along their difference) or three (a face, normal to the signs).
  int support_face_directions(const Vector3& d, double tolerance, Vector3* directions) const {
    const Vector3 a = d.cwiseAbs();
    const double m = a.maxCoeff();
    Vector3 vertices[3];
    int k = 0;
    for (int i = 0; i < 3; ++i)
      if (a[i] >= m - tolerance * d.norm()) vertices[k++] = (d[i] >= 0 ? 1.0 : -1.0) * Vector3::Unit(i);
    if (k <= 1) return 0;
    directions[0] = (vertices[1] - vertices[0]).normalized();
    if (k == 2) return 1;
    directions[1] = (vertices[0] + vertices[1] - 2 * vertices[2]).normalized();
    return 2;
  }
  std::string name() const { return "octahedron"; }
};

/// p = infinity: the cube (`scale` is its half side).
struct Linf_norm {
  static constexpr bool is_euclidean = false;
  double exponent() const { return std::numeric_limits<double>::infinity(); }
  double operator()(const Vector3& v) const { return v.cwiseAbs().maxCoeff(); }
  Vector3 gradient(const Vector3& v) const {
    int k = 0;
    v.cwiseAbs().maxCoeff(&k);
    Vector3 g = Vector3::Zero();
    g[k] = v[k] >= 0 ? 1 : -1;
    return g;
  }
  double dual(const Vector3& d) const { return d.cwiseAbs().sum(); }
  Vector3 support_point(const Vector3& d) const {
    Vector3 u;
    for (int a = 0; a < 3; ++a) u[a] = d[a] > 0 ? 1.0 : (d[a] < 0 ? -1.0 : 0.0);
    return u;
  }
  double max_ratio() const { return std::sqrt(3.0); }
  double min_ratio() const { return 1; }
  double max_gradient_norm() const { return 1; }
  // The face supporting d extends along the axes whose components are within `tolerance` of 0: none (a
  // vertex), one (an edge) or two (a face).
  int support_face_directions(const Vector3& d, double tolerance, Vector3* directions) const {
    int k = 0;
    for (int i = 0; i < 3 && k < 2; ++i)
      if (std::abs(d[i]) <= tolerance * d.norm()) directions[k++] = Vector3::Unit(i);
    return k;
  }
  std::string name() const { return "cube"; }
};

/// Any finite p >= 1 (p < 1 is not a norm and its ball is not convex: Parameter_error).
class Lp_norm {
 public:
  static constexpr bool is_euclidean = false;
  explicit Lp_norm(double p = 2) : p_(p) {
    if (!(p >= 1) || !std::isfinite(p))
      throw Parameter_error("structuring element: the Lp exponent p must be a finite number >= 1 (got " +
                            std::to_string(p) + "); use the cube element for p = infinity");
    q_ = p_ > 1 ? p_ / (p_ - 1) : std::numeric_limits<double>::infinity();
  }
  double exponent() const { return p_; }
  double operator()(const Vector3& v) const { return norm(v, p_); }
  Vector3 gradient(const Vector3& v) const { return dual_map(v, p_); }
  double dual(const Vector3& d) const { return std::isinf(q_) ? d.cwiseAbs().maxCoeff() : norm(d, q_); }
  Vector3 support_point(const Vector3& d) const {
    if (std::isinf(q_)) return L1_norm().support_point(d);
    return dual_map(d, q_);
  }
  double max_ratio() const { return p_ >= 2 ? std::pow(3.0, 0.5 - 1 / p_) : 1.0; }
  double min_ratio() const { return p_ >= 2 ? 1.0 : std::pow(3.0, 0.5 - 1 / p_); }
  // |grad|_2 <= max |w|_2 over |w|_q = 1.
  double max_gradient_norm() const { return std::isinf(q_) || q_ >= 2 ? std::pow(3.0, 0.5 - (std::isinf(q_) ? 0 : 1 / q_)) : 1.0; }
  // Strictly convex for p > 1 (a unique support point); p = 1 is the octahedron.
  int support_face_directions(const Vector3& d, double tolerance, Vector3* directions) const {
    return std::isinf(q_) ? L1_norm().support_face_directions(d, tolerance, directions) : 0;
  }
  /// "lp:P" with P as the user would type it ("lp:3", "lp:2.5"; up to 15 significant digits).
  std::string name() const {
    std::ostringstream text;
    text.precision(15);
    text << p_;
    return "lp:" + text.str();
  }

 private:
  // Scaled by the largest component so that large p neither overflows nor underflows.
  static double norm(const Vector3& v, double p) {
    const Vector3 a = v.cwiseAbs();
    const double m = a.maxCoeff();
    if (m == 0) return 0;
    double s = 0;
    for (int i = 0; i < 3; ++i) s += std::pow(a[i] / m, p);
    return m * std::pow(s, 1 / p);
  }
  // The gradient of |.|_p at v (unit in the dual norm): sign(v_i) (|v_i| / |v|_p)^(p-1).
  static Vector3 dual_map(const Vector3& v, double p) {
    const double n = norm(v, p);
    if (n == 0) return Vector3::UnitZ();
    Vector3 g;
    for (int i = 0; i < 3; ++i) {
      const double t = std::pow(std::abs(v[i]) / n, p - 1);
      g[i] = v[i] >= 0 ? t : -t;
    }
    return g;
  }
  double p_ = 2, q_ = 2;
};
/// @}

/// \ingroup PkgPmorphStructuringElements
/// An Lp ball of radius `scale` (Eq. 7): B_c(x) = |R^T (x - c)|_p - s, optionally rotated by R.
/// Model of the StructuringElement concept (doc/concepts/StructuringElement.md). Lp balls are symmetric,
/// so the reflection B† is the element itself.
template <typename Norm>
class Lp_ball {
 public:
  static constexpr bool is_euclidean_ball = Norm::is_euclidean;

  explicit Lp_ball(double scale, Norm norm = Norm(), const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity())
      : s_(scale), norm_(norm), r_(rotation), rotated_(!rotation.isIdentity(0)) {
    if (!(scale > 0) || !std::isfinite(scale))
      throw Parameter_error("structuring element: the scale must be positive and finite (got " +
                            std::to_string(scale) + ")");
    if (rotated_ && !(rotation.transpose() * rotation).isIdentity(1e-9))
      throw Parameter_error("structuring element: the rotation must be an orthonormal matrix");
  }

  /// B(y) for the element centred at the origin: |R^T y|_p - s.
  double value(const Vector3& y) const { return norm_(local(y)) - s_; }
  Vector3 gradient(const Vector3& y) const { return world(norm_.gradient(local(y))); }
  /// The element placed at `c`: B_c(x) = B(x - c). Constant shape, so the centre only translates it.
  double value_at(const Vector3& c, const Vector3& x) const { return value(x - c); }
  Vector3 gradient_at(const Vector3& c, const Vector3& x) const { return gradient(x - c); }
  /// h(d) = max over b in B of b . d for a unit direction d (the extent e_m of Sec. 3.4).
  double extent(const Vector3& d) const { return s_ * norm_.dual(local(d)); }
  double extent_at(const Vector3&, const Vector3& d) const { return extent(d); }
  /// A point b of B's boundary where b . d = h(d).
  Vector3 support_point(const Vector3& d) const { return s_ * world(norm_.support_point(local(d))); }
  Vector3 support_point_at(const Vector3&, const Vector3& d) const { return support_point(d); }
  /// Orthonormal directions along the face of B whose outward normals include the unit direction d, up
  /// to `tolerance` on d's components: 0 for a vertex (and for every strictly convex element), 1 for an
  /// edge, 2 for a face. Along them B_c(x) is flat where that face touches the surface.
  int support_face_directions(const Vector3& d, double tolerance, Vector3* directions) const {
    const int k = norm_.support_face_directions(local(d), tolerance, directions);
    for (int i = 0; i < k; ++i) directions[i] = world(directions[i]);
    return k;
  }
  int support_face_directions_at(const Vector3&, const Vector3& d, double tolerance, Vector3* directions) const {
    return support_face_directions(d, tolerance, directions);
  }

  double scale() const { return s_; }
  /// Radius of the smallest origin-centred sphere containing B.
  double bounding_radius() const { return s_ * norm_.max_ratio(); }
  /// Radius of the largest origin-centred ball inside B.
  double inner_radius() const { return s_ * norm_.min_ratio(); }
  /// min over y of B(y) (the gamma of Eq. 37).
  double minimum() const { return -s_; }
  /// Upper bound of |grad B|.
  double max_gradient_norm() const { return norm_.max_gradient_norm(); }
  Lp_ball reflection() const { return *this; }
  const Norm& norm() const { return norm_; }
  const Eigen::Matrix3d& rotation() const { return r_; }
  std::string name() const { return norm_.name(); }

 private:
  Vector3 local(const Vector3& y) const { return rotated_ ? Vector3(r_.transpose() * y) : y; }
  Vector3 world(const Vector3& y) const { return rotated_ ? Vector3(r_ * y) : y; }

  double s_;
  Norm norm_;
  Eigen::Matrix3d r_;
  bool rotated_;
};

using Ball_element = Lp_ball<L2_norm>;
using Cube_element = Lp_ball<Linf_norm>;
using Octahedron_element = Lp_ball<L1_norm>;
using Lp_ball_element = Lp_ball<Lp_norm>;

}  // namespace pmorph

#endif  // PMORPH_STRUCTURING_ELEMENT_LP_BALL_H
