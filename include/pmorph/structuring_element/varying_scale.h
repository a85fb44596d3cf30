// pmorph: Lp balls whose scale follows a function of the position (Fig. 20), and the linear ramp of the
// CLI's --size-ramp.
#ifndef PMORPH_STRUCTURING_ELEMENT_VARYING_SCALE_H
#define PMORPH_STRUCTURING_ELEMENT_VARYING_SCALE_H

#include <pmorph/error.h>
#include <pmorph/point_cloud.h>
#include <pmorph/structuring_element/lp_ball.h>
#include <pmorph/structuring_element/spatially_varying_element.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

namespace pmorph {

/// \ingroup PkgPmorphStructuringElements
/// A scale varying linearly along a segment: `scale_from` at `from`, `scale_to` at `to`, interpolated along
/// the segment's direction (planes orthogonal to it have one scale) and constant beyond its ends. The CLI's
/// `--size-ramp` puts the segment across the input's bounding box along one axis.
struct Linear_scale_ramp {
  Vector3 from = Vector3::Zero(), to = Vector3::UnitX();
  double scale_from = 1, scale_to = 1;

  double operator()(const Vector3& c) const {
    const Vector3 d = to - from;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((c - from).dot(d) / l2, 0.0, 1.0) : 0.0;
    return scale_from + t * (scale_to - scale_from);
  }
  double min_scale() const { return std::min(scale_from, scale_to); }
  double max_scale() const { return std::max(scale_from, scale_to); }
};

/// \ingroup PkgPmorphStructuringElements
/// The Lp ball `element` (its norm and rotation kept) with the scale `scale(c)` at each centre c, clamped to
/// [min_scale, max_scale] so that the bounds the searches rely on hold whatever the function returns
/// (`scale` must return finite values). Parameter_error unless 0 < min_scale <= max_scale (finite).
template <typename Norm>
Spatially_varying_element<Lp_ball<Norm>> make_varying_scale_element(const Lp_ball<Norm>& element,
                                                                    std::function<double(const Vector3&)> scale,
                                                                    double min_scale, double max_scale) {
  if (!(min_scale > 0) || !(max_scale >= min_scale) || !std::isfinite(max_scale))
    throw Parameter_error("spatially varying element: need 0 < min_scale <= max_scale (got " +
                          std::to_string(min_scale) + ", " + std::to_string(max_scale) + ")");
  if (!scale) throw Parameter_error("spatially varying element: the scale function is empty");
  // The Lp ball's bounding and inner radii are proportional to its scale.
  const double outer = element.bounding_radius() / element.scale(), inner = element.inner_radius() / element.scale();
  const Norm norm = element.norm();
  const Eigen::Matrix3d rotation = element.rotation();
  return Spatially_varying_element<Lp_ball<Norm>>(
      [norm, rotation, scale = std::move(scale), min_scale, max_scale](const Vector3& c) {
        return Lp_ball<Norm>(std::clamp(scale(c), min_scale, max_scale), norm, rotation);
      },
      max_scale * outer, min_scale * inner);
}

/// make_varying_scale_element with a Linear_scale_ramp.
template <typename Norm>
Spatially_varying_element<Lp_ball<Norm>> make_varying_scale_element(const Lp_ball<Norm>& element,
                                                                    const Linear_scale_ramp& ramp) {
  return make_varying_scale_element(element, ramp, ramp.min_scale(), ramp.max_scale());
}

}  // namespace pmorph

#endif  // PMORPH_STRUCTURING_ELEMENT_VARYING_SCALE_H
