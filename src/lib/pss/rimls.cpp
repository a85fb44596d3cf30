// pmorph: the RiMLS point set surface.
#include <pmorph/pss/rimls.h>

#include <pmorph/internal/pss_sums.h>

#include <algorithm>
#include <array>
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

/// The candidates of a neighbourhood that the kernel reaches from x, compacted lane by lane for the robust
/// refits. Those evaluate an exponential per candidate, and a gathered neighbourhood holds about 2.5x the
/// samples in reach (bench_pss: 50 candidates, 60 % of weight 0). Candidate k of lane j goes to lane j of
/// the next batch with a free lane j, so every lane accumulates the same terms in the same order as over
/// the whole neighbourhood, less exact zeros: the refits are bit-identical to refits over every candidate.
class In_reach {
 public:
  void reset(std::size_t batches) {
    if (batches_.size() < batches) batches_.resize(batches);
    count_ = {0, 0, 0, 0};
  }
  /// Appends the candidates of b that have a weight (phi or its derivative non-zero), without a branch.
  void add(const internal::Neighbor_batch& b) {
    for (int j = 0; j < 4; ++j) {
      internal::Neighbor_batch& c = batches_[count_[j]];
      c.qx[j] = b.qx[j];
      c.qy[j] = b.qy[j];
      c.qz[j] = b.qz[j];
      c.nx[j] = b.nx[j];
      c.ny[j] = b.ny[j];
      c.nz[j] = b.nz[j];
      c.phi[j] = b.phi[j];
      c.dphi[j] = b.dphi[j];
      count_[j] += b.phi[j] != 0 || b.dphi[j] != 0 ? 1 : 0;
    }
  }
  /// Pads the shorter lanes with weight 0 and returns the number of batches.
  std::size_t finish() {
    const std::size_t n = std::max(std::max(count_[0], count_[1]), std::max(count_[2], count_[3]));
    for (int j = 0; j < 4; ++j)
      for (std::size_t k = count_[j]; k < n; ++k) {
        internal::Neighbor_batch& c = batches_[k];
        c.qx[j] = c.qy[j] = c.qz[j] = c.nx[j] = c.ny[j] = c.nz[j] = c.phi[j] = c.dphi[j] = 0;
      }
    return n;
  }
  const internal::Neighbor_batch& operator[](std::size_t k) const { return batches_[k]; }

 private:
  std::vector<internal::Neighbor_batch> batches_;
  std::array<std::size_t, 4> count_{};
};
}  // namespace

internal::Pss_step Rimls_surface::fit(const internal::Pss_neighborhood& nb, const Vector3& x) const {
  using internal::Array4;
  const bool per_point = nb.per_point_radii();
  if (nb.empty()) return {};
  const Pss_parameters& prm = samples_.parameters();
  // sigma_r is relative to the local support (the paper gives it in units of the spacing scale). With
  // per-point radii the local support is the weighted mean radius, known after the first pass.
  const double inv_sn2 = 1 / (prm.rimls_sigma_n * prm.rimls_sigma_n);
  const double sr = prm.rimls_sigma_r > 0 ? prm.rimls_sigma_r : 0.5;
  double f = 0, h = 0, inv_sr2 = 0;
  Vector3 grad = Vector3::Zero();
  thread_local In_reach in_reach;
  in_reach.reset((nb.size() + 3) / 4);
  std::size_t reached = 0;  // batches of in_reach, once the first fit has filled it
  for (int refit = 0; refit <= max_refits; ++refit) {
    internal::Implicit_sums sums;
    if (refit == 0) {
      nb.for_each_batch(x, [&](const internal::Neighbor_batch& b) {
        sums.add(b, internal::plane_distances(b), b.phi, b.dphi);
        if (per_point) sums.add_radii(b);
        in_reach.add(b);
      });
      reached = in_reach.finish();
    } else {
      for (std::size_t k = 0; k < reached; ++k) {
        const internal::Neighbor_batch& b = in_reach[k];
        const Array4 fx = internal::plane_distances(b);
        const Array4 r = fx - f;
        const Array4 dn = (b.nx - grad.x()).square() + (b.ny - grad.y()).square() + (b.nz - grad.z()).square();
        const Array4 alpha = (-r * r * inv_sr2 - dn * inv_sn2).exp();
        sums.add(b, fx, b.phi * alpha, b.dphi * alpha);
      }
    }
    if (!(sums.weight() > 0)) {
      if (refit == 0) return {};  // no sample in reach
      break;                      // every weight vanished: keep the previous fit
    }
    if (refit == 0) {
      h = sums.local_support(samples_);
      inv_sr2 = 1 / (sr * h * sr * h);
    }
    const Vector3 previous = grad;
    sums.solve(f, grad);
    if (refit > 0 && (grad - previous).squaredNorm() <= refit_threshold * refit_threshold * grad.squaredNorm()) break;
  }
  return internal::implicit_step(f, grad, h);
}

}  // namespace pmorph
