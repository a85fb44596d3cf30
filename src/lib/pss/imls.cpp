// pmorph: the IMLS point set surface.
#include <pmorph/pss/imls.h>

#include <pmorph/internal/pss_sums.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Imls_surface, Surface_kind::imls>;

Imls_surface::Imls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Imls_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  const bool per_point = nb.per_point_radii();
  internal::Implicit_sums sums;
  nb.for_each_batch(x, [&](const internal::Neighbor_batch& b) {
    sums.add(b, internal::plane_distances(b), b.phi, b.dphi);
    if (per_point) sums.add_radii(b);
  });
  if (!(sums.weight() > 0)) return {};
  double f = 0;
  Vector3 grad = Vector3::Zero();
  sums.solve(f, grad);
  return internal::implicit_step(f, grad, sums.local_support(samples_));
}

}  // namespace pmorph
