// pmorph: the IMLS point set surface.
#include <pmorph/pss/imls.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Imls_surface, Surface_kind::imls>;

Imls_surface::Imls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Imls_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  using internal::Array4;
  const bool per_point = nb.per_point_radii();
  Array4 aw = Array4::Zero(), af = aw, awh = aw, agwx = aw, agwy = aw, agwz = aw, agfx = aw, agfy = aw, agfz = aw,
         anx = aw, any = aw, anz = aw;
  nb.for_each_batch(x, [&](const internal::Neighbor_batch& b) {
    const Array4 fx = -(b.qx * b.nx + b.qy * b.ny + b.qz * b.nz);  // (x - p_i).n_i
    // grad of the weight: dphi (x - p_i)
    const Array4 gx = -b.dphi * b.qx, gy = -b.dphi * b.qy, gz = -b.dphi * b.qz;
    aw += b.phi;
    af += b.phi * fx;
    agwx += gx;
    agwy += gy;
    agwz += gz;
    agfx += gx * fx;
    agfy += gy * fx;
    agfz += gz * fx;
    anx += b.phi * b.nx;
    any += b.phi * b.ny;
    anz += b.phi * b.nz;
    if (per_point) awh += b.phi * b.radius;
  });
  const double sw = aw.sum(), sf = af.sum(), swh = awh.sum();
  const Vector3 sgw(agwx.sum(), agwy.sum(), agwz.sum()), sgf(agfx.sum(), agfy.sum(), agfz.sum()),
      sn(anx.sum(), any.sum(), anz.sum());
  internal::Pss_step s;
  if (!(sw > 0)) return s;
  const double f = sf / sw;
  // Quotient rule on f = sum w fx / sum w, with grad fx = n_i.
  const Vector3 grad = (sgf + sn - f * sgw) / sw;
  const double gn = grad.norm();
  if (!(gn > 1e-12)) return s;
  s.defined = true;
  s.value = f;
  s.gradient = grad;
  // Newton step on the implicit: x - f grad / |grad|^2.
  s.distance = f / gn;
  s.direction = grad / gn;
  s.normal = s.direction;
  s.local_support = per_point ? swh / sw : samples_.support();
  return s;
}

}  // namespace pmorph
