// pmorph: the APSS point set surface.
#include <pmorph/pss/apss.h>

#include <pmorph/internal/pss_sums.h>

#include <cmath>
#include <utility>

namespace pmorph {

template class internal::Fitted_surface<Apss_surface, Surface_kind::apss>;

Apss_surface::Apss_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

internal::Pss_step Apss_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  const internal::Pss_moments m = internal::weighted_moments<true>(nb, x);
  const double sw = m.w, spp = m.qq, spn = m.qn;
  const Vector3& sp = m.q;
  const Vector3& sn = m.n;
  internal::Pss_step s;
  if (!(sw > 0)) return s;
  const double inv = 1 / sw;
  const double h = internal::local_support(samples_, sw, m.w_radius);
  // Guennebaud & Gross 2007, Eq. 13-15 (normalised weights), with u4 scaled by the spherical parameter.
  // The denominator is sw times the weighted positional variance: near zero for one sample or coincident
  // samples, where the sphere is undetermined and the plane (u4 = 0) is kept.
  const double denom = spp - inv * sp.squaredNorm();
  double u4 = 0;
  if (denom > 1e-12 * h * h * sw) u4 = samples_.parameters().apss_beta * 0.5 * (spn - inv * sp.dot(sn)) / denom;
  const Vector3 u = (sn - 2 * u4 * sp) * inv;
  const double u0 = -(u.dot(sp) + u4 * spp) * inv;
  const double un = u.norm();
  if (!(un > 1e-12)) return s;  // the normals cancel out: no orientation here
  const double disc = un * un - 4 * u0 * u4;
  // Signed distance from x (the origin of the frame) to the sphere; an imaginary sphere (disc < 0, only far
  // from the data) falls back to the first-order distance u0/|u|.
  const double d = disc >= 0 ? 2 * u0 / (un + std::sqrt(disc)) : u0 / un;
  s.defined = true;
  s.value = d;
  s.direction = u / un;
  s.gradient = s.direction;
  s.distance = d;
  // Sphere normal at the projected point y = -d g: grad = u + 2 u4 y.
  const Vector3 g = u - 2 * u4 * d * s.direction;
  const double gn = g.norm();
  s.normal = gn > 0 ? Vector3(g / gn) : s.direction;
  s.local_support = h;
  return s;
}

}  // namespace pmorph
