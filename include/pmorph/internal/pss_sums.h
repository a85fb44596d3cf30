// pmorph internal: the weighted sums the point set surface fits accumulate over a gathered neighbourhood.
#ifndef PMORPH_INTERNAL_PSS_SUMS_H
#define PMORPH_INTERNAL_PSS_SUMS_H

#include <pmorph/internal/pss_samples.h>

namespace pmorph::internal {

// Every sum is accumulated in four lanes, one per candidate of a Neighbor_batch, in the frame centred on
// the evaluation point x (q = p - x); the lanes are added once at the end. A fit is therefore the same
// whichever thread runs it.

/// The kernel support a fit's tolerance is relative to: the global support, or with per-point radii the
/// supports of the samples in reach averaged with their weights (sum_w_radius / sum_w).
inline double local_support(const Pss_samples& samples, double sum_w, double sum_w_radius) {
  return samples.has_per_point_radii() ? sum_w_radius / sum_w : samples.support();
}

/// Weighted moments of the positions and normals: the plane fit of SPSS and, with `Sphere`, the algebraic
/// sphere fit of APSS.
struct Pss_moments {
  double w = 0;                                   ///< sum w
  Vector3 q = Vector3::Zero(), n = Vector3::Zero();  ///< sum w q, sum w n
  double qq = 0, qn = 0;                          ///< sum w q.q, sum w q.n (Sphere only)
  double w_radius = 0;                            ///< sum w h_i (per-point radii only)
};

template <bool Sphere>
Pss_moments weighted_moments(const Pss_neighborhood& nb, const Vector3& x) {
  const bool per_point = nb.per_point_radii();
  Array4 aw = Array4::Zero(), aqx = aw, aqy = aw, aqz = aw, anx = aw, any = aw, anz = aw, aqq = aw, aqn = aw,
         awh = aw;
  nb.for_each_batch(x, [&](const Neighbor_batch& b) PMORPH_BATCH_INLINE {
    const Array4& w = b.phi;
    aw += w;
    aqx += w * b.qx;
    aqy += w * b.qy;
    aqz += w * b.qz;
    anx += w * b.nx;
    any += w * b.ny;
    anz += w * b.nz;
    if constexpr (Sphere) {
      aqq += w * (b.qx * b.qx + b.qy * b.qy + b.qz * b.qz);
      aqn += w * (b.qx * b.nx + b.qy * b.ny + b.qz * b.nz);
    }
    if (per_point) awh += w * b.radius;
  });
  Pss_moments m;
  m.w = aw.sum();
  m.q = Vector3(aqx.sum(), aqy.sum(), aqz.sum());
  m.n = Vector3(anx.sum(), any.sum(), anz.sum());
  if constexpr (Sphere) {
    m.qq = aqq.sum();
    m.qn = aqn.sum();
  }
  m.w_radius = awh.sum();
  return m;
}

/// (x - p_i).n_i for the four candidates of b: the signed distances of x to the samples' tangent planes.
inline Array4 plane_distances(const Neighbor_batch& b) { return -(b.qx * b.nx + b.qy * b.ny + b.qz * b.nz); }

/// Kolluri's implicit f(x) = sum w_i f_i / sum w_i with f_i = (x - p_i).n_i (IMLS; RiMLS with its robust
/// weights) and the sums of its gradient: grad w_i = dw_i (x - p_i), grad f_i = n_i.
class Implicit_sums {
 public:
  /// Adds four candidates with plane distances fx (plane_distances(b)), weights w and weight-gradient
  /// factors dw.
  void add(const Neighbor_batch& b, const Array4& fx, const Array4& w, const Array4& dw) {
    const Array4 gx = -dw * b.qx, gy = -dw * b.qy, gz = -dw * b.qz;
    w_ += w;
    f_ += w * fx;
    gwx_ += gx;
    gwy_ += gy;
    gwz_ += gz;
    gfx_ += gx * fx;
    gfy_ += gy * fx;
    gfz_ += gz * fx;
    nx_ += w * b.nx;
    ny_ += w * b.ny;
    nz_ += w * b.nz;
  }
  /// With per-point radii: adds the candidates' supports, weighted by their kernel, for local_support().
  void add_radii(const Neighbor_batch& b) { w_radius_ += b.phi * b.radius; }
  double weight() const { return w_.sum(); }
  double local_support(const Pss_samples& samples) const {
    return internal::local_support(samples, weight(), w_radius_.sum());
  }
  /// f(x) and its gradient by the quotient rule. Needs weight() > 0.
  void solve(double& f, Vector3& gradient) const {
    const double sw = w_.sum();
    const Vector3 sgw(gwx_.sum(), gwy_.sum(), gwz_.sum()), sgf(gfx_.sum(), gfy_.sum(), gfz_.sum()),
        sn(nx_.sum(), ny_.sum(), nz_.sum());
    f = f_.sum() / sw;
    gradient = (sgf + sn - f * sgw) / sw;
  }

 private:
  Array4 w_ = Array4::Zero(), f_ = Array4::Zero(), w_radius_ = Array4::Zero();
  Array4 gwx_ = Array4::Zero(), gwy_ = Array4::Zero(), gwz_ = Array4::Zero();
  Array4 gfx_ = Array4::Zero(), gfy_ = Array4::Zero(), gfz_ = Array4::Zero();
  Array4 nx_ = Array4::Zero(), ny_ = Array4::Zero(), nz_ = Array4::Zero();
};

/// The projection step of an implicit with value f and gradient g at x: the Newton step x - f g / |g|^2,
/// undefined where the gradient vanishes.
inline Pss_step implicit_step(double f, const Vector3& gradient, double local_support) {
  Pss_step s;
  const double gn = gradient.norm();
  if (!(gn > 1e-12)) return s;
  s.defined = true;
  s.value = f;
  s.gradient = gradient;
  s.distance = f / gn;
  s.direction = gradient / gn;
  s.normal = s.direction;
  s.local_support = local_support;
  return s;
}

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_PSS_SUMS_H
