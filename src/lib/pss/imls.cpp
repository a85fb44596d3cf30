// pmorph: the IMLS point set surface.
#include <pmorph/pss/imls.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Imls_surface, Surface_kind::imls>;

Imls_surface::Imls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Imls_surface::fit(const Vector3& x) const {
  const bool per_point = samples_.has_per_point_radii();
  double sw = 0, sf = 0, swh = 0;
  Vector3 sgw = Vector3::Zero(), sgf = Vector3::Zero(), sn = Vector3::Zero();
  samples_.for_each_neighbor(x, [&](std::size_t i, const Vector3& q, const internal::Kernel_value& k) {
    const Vector3& n = samples_.normal(i);
    const double fx = -q.dot(n);        // (x - p_i).n_i
    const Vector3 gw = -k.dphi * q;     // grad of the weight: dphi (x - p_i)
    sw += k.phi;
    sf += k.phi * fx;
    sgw += gw;
    sgf += gw * fx;
    sn += k.phi * n;
    if (per_point) swh += k.phi * samples_.radius(i);
  });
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
