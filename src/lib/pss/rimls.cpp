// pmorph: the RiMLS point set surface.
#include <pmorph/pss/rimls.h>

#include <cmath>
#include <utility>
#include <vector>

namespace pmorph {

template class internal::Fitted_surface<Rimls_surface, Surface_kind::rimls>;

Rimls_surface::Rimls_surface(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : Fitted_surface(std::move(cloud), parameters) {}

namespace {
// Öztireli et al. stop refitting when the gradient settles; MeshLab's defaults (at most 3 refits, 1e-3).
constexpr int max_refits = 3;
constexpr double refit_threshold = 1e-3;
}  // namespace

internal::Pss_step Rimls_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  using internal::Array4;
  const bool per_point = nb.per_point_radii();
  internal::Pss_step s;
  if (nb.empty()) return s;
  const Pss_parameters& prm = samples_.parameters();
  // sigma_r is relative to the local support (the paper gives it in units of the spacing scale). With
  // per-point radii the local support is the weighted mean radius, known after the first pass.
  const double inv_sn2 = 1 / (prm.rimls_sigma_n * prm.rimls_sigma_n);
  const double sr = prm.rimls_sigma_r > 0 ? prm.rimls_sigma_r : 0.5;
  double f = 0, h = samples_.support(), inv_sr2 = 0;
  Vector3 grad = Vector3::Zero();
  for (int refit = 0; refit <= max_refits; ++refit) {
    Array4 aw = Array4::Zero(), af = aw, awh = aw, agwx = aw, agwy = aw, agwz = aw, agfx = aw, agfy = aw,
           agfz = aw, anx = aw, any = aw, anz = aw;
    nb.for_each_batch(x, [&](const internal::Neighbor_batch& b) {
      const Array4 fx = -(b.qx * b.nx + b.qy * b.ny + b.qz * b.nz);  // (x - p_i).n_i
      Array4 phi = b.phi, dphi = b.dphi;
      if (refit > 0) {
        const Array4 r = fx - f;
        const Array4 dn = (b.nx - grad.x()).square() + (b.ny - grad.y()).square() + (b.nz - grad.z()).square();
        const Array4 alpha = (-r * r * inv_sr2 - dn * inv_sn2).exp();
        phi *= alpha;
        dphi *= alpha;
      } else if (per_point) {
        awh += phi * b.radius;
      }
      const Array4 gx = -dphi * b.qx, gy = -dphi * b.qy, gz = -dphi * b.qz;
      aw += phi;
      af += phi * fx;
      agwx += gx;
      agwy += gy;
      agwz += gz;
      agfx += gx * fx;
      agfy += gy * fx;
      agfz += gz * fx;
      anx += phi * b.nx;
      any += phi * b.ny;
      anz += phi * b.nz;
    });
    const double sw = aw.sum();
    if (!(sw > 0)) {
      if (refit == 0) return s;  // no sample in reach
      break;                     // every weight vanished: keep the previous fit
    }
    if (refit == 0) {
      if (per_point) h = awh.sum() / sw;
      inv_sr2 = 1 / (sr * h * sr * h);
    }
    const Vector3 sgw(agwx.sum(), agwy.sum(), agwz.sum()), sgf(agfx.sum(), agfy.sum(), agfz.sum()),
        sn(anx.sum(), any.sum(), anz.sum());
    const Vector3 previous = grad;
    f = af.sum() / sw;
    grad = (sgf + sn - f * sgw) / sw;
    if (refit > 0 && (grad - previous).squaredNorm() <= refit_threshold * refit_threshold * grad.squaredNorm()) break;
  }
  const double gn = grad.norm();
  if (!(gn > 1e-12)) return s;
  s.defined = true;
  s.value = f;
  s.gradient = grad;
  s.distance = f / gn;  // Newton step on the implicit
  s.direction = grad / gn;
  s.normal = s.direction;
  s.local_support = h;
  return s;
}

}  // namespace pmorph
