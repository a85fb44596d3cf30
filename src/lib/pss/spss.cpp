// pmorph: the SPSS point set surface.
#include <pmorph/pss/spss.h>

#include <pmorph/internal/pss_sums.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Spss_surface, Surface_kind::spss>;

Spss_surface::Spss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Spss_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  const internal::Pss_moments m = internal::weighted_moments<false>(nb, x);
  internal::Pss_step s;
  const double nn = m.n.norm();
  if (!(m.w > 0) || !(nn > 1e-12 * m.w)) return s;
  const Vector3 n = m.n / nn;
  // Plane through the weighted centroid c = sum w q / sum w (relative to x): the distance of x is (0 - c).n.
  const double d = -(m.q / m.w).dot(n);
  s.defined = true;
  s.value = d;
  s.gradient = n;
  s.distance = d;
  s.direction = n;
  s.normal = n;
  s.local_support = internal::local_support(samples_, m.w, m.w_radius);
  return s;
}

}  // namespace pmorph
