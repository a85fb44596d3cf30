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
struct Rimls_neighbor {
  Vector3 px;  // x - p_i
  Vector3 n;
  double fx;   // (x - p_i).n_i
  double phi, dphi;
};
// Öztireli et al. stop refitting when the gradient settles; MeshLab's defaults (at most 3 refits, 1e-3).
constexpr int max_refits = 3;
constexpr double refit_threshold = 1e-3;
}  // namespace

internal::Pss_step Rimls_surface::fit(const Vector3& x) const {
  // The refits revisit the same neighbours: gather them once into a per-thread buffer (no allocation once warm).
  thread_local std::vector<Rimls_neighbor> nbs;
  nbs.clear();
  const bool per_point = samples_.has_per_point_radii();
  double swh = 0, sw0 = 0;
  samples_.for_each_neighbor(x, [&](std::size_t i, const Vector3& q, const internal::Kernel_value& k) {
    nbs.push_back({-q, samples_.normal(i), -q.dot(samples_.normal(i)), k.phi, k.dphi});
    sw0 += k.phi;
    if (per_point) swh += k.phi * samples_.radius(i);
  });
  internal::Pss_step s;
  if (nbs.empty() || !(sw0 > 0)) return s;
  const Pss_parameters& prm = samples_.parameters();
  const double h = per_point ? swh / sw0 : samples_.support();
  // sigma_r is relative to the local support (the paper gives it in units of the spacing scale).
  const double inv_sr2 = 1 / std::pow((prm.rimls_sigma_r > 0 ? prm.rimls_sigma_r : 0.5) * h, 2);
  const double inv_sn2 = 1 / (prm.rimls_sigma_n * prm.rimls_sigma_n);
  double f = 0;
  Vector3 grad = Vector3::Zero();
  for (int refit = 0; refit <= max_refits; ++refit) {
    double sw = 0, sf = 0;
    Vector3 sgw = Vector3::Zero(), sgf = Vector3::Zero(), sn = Vector3::Zero();
    for (const Rimls_neighbor& nb : nbs) {
      double alpha = 1;
      if (refit > 0) {
        const double r = nb.fx - f;
        alpha = std::exp(-r * r * inv_sr2 - (nb.n - grad).squaredNorm() * inv_sn2);
      }
      const double w = alpha * nb.phi;
      const Vector3 gw = (alpha * nb.dphi) * nb.px;
      sw += w;
      sf += w * nb.fx;
      sgw += gw;
      sgf += gw * nb.fx;
      sn += w * nb.n;
    }
    if (!(sw > 0)) break;  // every weight vanished: keep the previous fit
    const Vector3 previous = grad;
    f = sf / sw;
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
