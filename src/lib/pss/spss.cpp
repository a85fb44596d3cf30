// pmorph: the SPSS point set surface.
#include <pmorph/pss/spss.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Spss_surface, Surface_kind::spss>;

Spss_surface::Spss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Spss_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  using internal::Array4;
  const bool per_point = nb.per_point_radii();
  Array4 aw = Array4::Zero(), apx = aw, apy = aw, apz = aw, anx = aw, any = aw, anz = aw, awh = aw;
  nb.for_each_batch(x, [&](const internal::Neighbor_batch& b) {
    aw += b.phi;
    apx += b.phi * b.qx;
    apy += b.phi * b.qy;
    apz += b.phi * b.qz;
    anx += b.phi * b.nx;
    any += b.phi * b.ny;
    anz += b.phi * b.nz;
    if (per_point) awh += b.phi * b.radius;
  });
  const double sw = aw.sum(), swh = awh.sum();
  const Vector3 sp(apx.sum(), apy.sum(), apz.sum()), sn(anx.sum(), any.sum(), anz.sum());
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
