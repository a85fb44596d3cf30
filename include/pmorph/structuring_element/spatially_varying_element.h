// pmorph: a structuring element whose scale or shape follows a user function of the position (Fig. 20).
#ifndef PMORPH_STRUCTURING_ELEMENT_SPATIALLY_VARYING_ELEMENT_H
#define PMORPH_STRUCTURING_ELEMENT_SPATIALLY_VARYING_ELEMENT_H

#include <pmorph/error.h>
#include <pmorph/point_cloud.h>

#include <functional>
#include <memory>
#include <string>

namespace pmorph {

/// \ingroup PkgPmorphStructuringElements
/// The element placed at a centre c is `element_at(c)`, any model of StructuringElement (an Lp ball whose
/// scale or exponent depends on c, a point-sampled element of varying scale...). The paper (Fig. 20) only
/// shows the idea; we chose to let the element depend on its centre c (a point of the input surface), so
/// B_c(x) = element_at(c).value(x - c): the dilation is then the union of the elements placed on the
/// surface, exactly as in the set definition D = U_{c in I} B_c.
///
/// `max_bounding_radius` and `min_inner_radius` bound every element the function returns (the searches
/// need them); they are not checked at each call.
template <typename Element>
class Spatially_varying_element {
 public:
  static constexpr bool is_euclidean_ball = false;
  using Element_function = std::function<Element(const Vector3&)>;

  Spatially_varying_element(Element_function element_at, double max_bounding_radius, double min_inner_radius)
      : f_(std::make_shared<Element_function>(std::move(element_at))),
        bound_(max_bounding_radius),
        inner_(min_inner_radius) {
    if (!*f_) throw Parameter_error("spatially varying element: the element function is empty");
    if (!(min_inner_radius > 0) || !(max_bounding_radius >= min_inner_radius))
      throw Parameter_error("spatially varying element: need 0 < min_inner_radius <= max_bounding_radius");
  }

  Element element_at(const Vector3& c) const { return (*f_)(c); }
  double value_at(const Vector3& c, const Vector3& x) const { return (*f_)(c).value(x - c); }
  Vector3 gradient_at(const Vector3& c, const Vector3& x) const { return (*f_)(c).gradient(x - c); }
  double extent_at(const Vector3& c, const Vector3& d) const { return (*f_)(c).extent(d); }
  Vector3 support_point_at(const Vector3& c, const Vector3& d) const { return (*f_)(c).support_point(d); }

  /// The nominal scale: the largest bounding radius.
  double scale() const { return bound_; }
  double bounding_radius() const { return bound_; }
  double inner_radius() const { return inner_; }
  /// A lower bound of every placed element's minimum.
  double minimum() const { return -bound_; }
  double max_gradient_norm() const { return 2.0; }
  /// B†: every placed element mirrored through its centre.
  Spatially_varying_element reflection() const {
    auto f = f_;
    return Spatially_varying_element([f](const Vector3& c) { return (*f)(c).reflection(); }, bound_, inner_);
  }
  std::string name() const { return "spatially varying"; }

 private:
  std::shared_ptr<Element_function> f_;
  double bound_, inner_;
};

}  // namespace pmorph

#endif  // PMORPH_STRUCTURING_ELEMENT_SPATIALLY_VARYING_ELEMENT_H
