// pmorph: a structuring element given by any oriented point sampling of its shape (Eq. 8).
#ifndef PMORPH_STRUCTURING_ELEMENT_POINT_SAMPLED_ELEMENT_H
#define PMORPH_STRUCTURING_ELEMENT_POINT_SAMPLED_ELEMENT_H

#include <pmorph/point_cloud.h>

#include <memory>
#include <string>

namespace pmorph {

/// \ingroup PkgPmorphStructuringElements
/// B_c(x) = s I(x - c / s) with I the IMLS field (Kolluri 2008) of a sampling of the shape B (Eq. 8).
/// Model of the StructuringElement concept.
///
/// The sampling is normalised once: translated so that the centre of its bounding box is the origin (the
/// element's reference point) and scaled so that its bounding radius is 1; `scale` is then the bounding
/// radius of the placed element. Normals must point outward and the shape must contain its centre.
/// The IMLS kernel width is 1.5 times the sampling's mean nearest-neighbour spacing; far from the sampling
/// the field tends to the signed distance to the nearest tangent plane (Gaussian weights are taken
/// relative to the nearest sample so they never underflow). Copies share the sampling (cheap to copy).
class Point_sampled_element {
 public:
  static constexpr bool is_euclidean_ball = false;
  /// Throws Input_error on fewer than 4 samples or missing normals, Parameter_error on a non-positive
  /// scale or a sampling whose IMLS field is not negative at its centre.
  Point_sampled_element(const Oriented_point_cloud& shape, double scale);

  double value(const Vector3& y) const;
  Vector3 gradient(const Vector3& y) const;
  double value_at(const Vector3& c, const Vector3& x) const { return value(x - c); }
  Vector3 gradient_at(const Vector3& c, const Vector3& x) const { return gradient(x - c); }
  /// max over the (normalised, scaled) samples of q . d.
  double extent(const Vector3& d) const;
  double extent_at(const Vector3&, const Vector3& d) const { return extent(d); }
  Vector3 support_point(const Vector3& d) const;
  Vector3 support_point_at(const Vector3&, const Vector3& d) const { return support_point(d); }

  double scale() const { return s_; }
  double bounding_radius() const { return s_; }
  /// The distance from the centre to the nearest tangent plane of the samples (a lower bound of the
  /// inscribed radius for a star-shaped, densely sampled element).
  double inner_radius() const;
  double minimum() const;
  /// The IMLS field is a distance only approximately: its gradient may exceed 1 slightly.
  double max_gradient_norm() const { return 1.5; }
  /// B†: the sampling mirrored through the centre.
  Point_sampled_element reflection() const;
  /// The normalised sampling (bounding radius 1).
  const Oriented_point_cloud& unit_samples() const;
  std::string name() const { return "points"; }

  struct Data;

 private:
  Point_sampled_element(std::shared_ptr<const Data> data, double scale) : data_(std::move(data)), s_(scale) {}
  std::shared_ptr<const Data> data_;
  double s_;
};

}  // namespace pmorph

#endif  // PMORPH_STRUCTURING_ELEMENT_POINT_SAMPLED_ELEMENT_H
