// pmorph: the SPSS point set surface.
#include <pmorph/pss/spss.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Spss_surface, Surface_kind::spss>;

Spss_surface::Spss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Spss_surface::fit(const Vector3& x) const {
  const bool per_point = samples_.has_per_point_radii();
  double sw = 0, swh = 0;
  Vector3 sp = Vector3::Zero(), sn = Vector3::Zero();
  samples_.for_each_neighbor(x, [&](std::size_t i, const Vector3& q, const internal::Kernel_value& k) {
    sw += k.phi;
    sp += k.phi * q;
    sn += k.phi * samples_.normal(i);
    if (per_point) swh += k.phi * samples_.radius(i);
  });
  internal::Pss_step s;
  const double nn = sn.norm();
  if (!(sw > 0) || !(nn > 1e-12 * sw)) return s;
  const Vector3 n = sn / nn;
  // Plane through the weighted centroid c = sp / sw (relative to x): the distance of x is (0 - c).n.
  const double d = -(sp / sw).dot(n);
  s.defined = true;
  s.value = d;
  s.gradient = n;
  s.distance = d;
  s.direction = n;
  s.normal = n;
  s.local_support = per_point ? swh / sw : samples_.support();
  return s;
}

}  // namespace pmorph
