// pmorph internal: what the four point set surfaces share: the samples, their grid, the kernel, and the
// iterated projection loop.
#ifndef PMORPH_INTERNAL_PSS_SAMPLES_H
#define PMORPH_INTERNAL_PSS_SAMPLES_H

#include <pmorph/internal/neighbor_search.h>
#include <pmorph/pss/point_set_surface.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace pmorph::internal {

/// The kernel of every model: phi(d) = (1 - d^2/h^2)^4 on [0, h), the compactly supported kernel of
/// Guennebaud & Gross 2007. It is smooth (C^3 at the border), cheap (no exp), and its support h is the radius
/// of the ball the grid is queried with. `dphi` is d phi / d(x) / (x - p) so that grad phi = dphi (x - p).
struct Kernel_value {
  double phi = 0;
  double dphi = 0;
};
inline Kernel_value kernel(double d2, double inv_h2) {
  const double t = 1 - d2 * inv_h2;
  if (t <= 0) return {};
  const double t3 = t * t * t;
  return {t3 * t, -8 * inv_h2 * t3};
}

/// The sample set of a point set surface: oriented samples, their grid, and the kernel support of each
/// sample (one global support, or per-point radii).
class Pss_samples {
 public:
  /// Validates (non-empty, normals, finite, positive scale) and builds the grid and the radii.
  Pss_samples(Oriented_point_cloud cloud, const Pss_parameters& parameters);

  const Oriented_point_cloud& cloud() const { return cloud_; }
  const Pss_parameters& parameters() const { return parameters_; }
  /// Global support, or the mean of the per-point radii.
  double support() const { return support_; }

  /// Calls f(slot, q, kernel) for every sample whose kernel reaches x, with q = p - x (the fit frame is
  /// centred on x: large coordinates cancel here, once) and the kernel value at x (phi > 0). `slot` indexes
  /// the grid order: read the sample's data with normal(slot) and radius(slot), stored in that order so the
  /// scan stays contiguous in memory.
  template <typename F>
  void for_each_neighbor(const Vector3& x, F&& f) const {
    if (inv_radius2_.empty()) {
      grid_.for_each_slot_in_ball(x, support_, [&](std::size_t s, double d2) {
        const Kernel_value k = kernel(d2, inv_support2_);
        if (k.phi > 0) f(s, Vector3(grid_.slot_point(s) - x), k);
      });
    } else {
      grid_.for_each_slot_in_ball(x, max_radius_, [&](std::size_t s, double d2) {
        const Kernel_value k = kernel(d2, inv_radius2_[s]);
        if (k.phi > 0) f(s, Vector3(grid_.slot_point(s) - x), k);
      });
    }
  }
  const Vector3& normal(std::size_t slot) const { return normals_[slot]; }
  const Vector3& slot_point(std::size_t slot) const { return grid_.slot_point(slot); }
  /// Support of the sample in `slot`.
  double radius(std::size_t slot) const { return inv_radius2_.empty() ? support_ : radii_[slot]; }
  bool has_per_point_radii() const { return !inv_radius2_.empty(); }
  bool is_defined_at(const Vector3& x) const;
  /// Slot of the sample nearest to x among those whose kernel reaches x (size() when none). With per-point
  /// radii, "nearest" is the highest kernel value.
  std::size_t nearest_in_reach(const Vector3& x) const;
  /// Where no kernel reaches x, the implicit value and gradient continue as those of the nearest sample's
  /// tangent plane, so that value() has a meaningful sign everywhere (inside/outside far from the samples).
  struct Plane_value {
    double value;
    Vector3 gradient;
  };
  Plane_value nearest_plane(const Vector3& x) const;

 private:
  Oriented_point_cloud cloud_;
  Pss_parameters parameters_;
  Neighbor_search grid_;
  std::vector<Vector3> normals_;      // unit normals, in grid slot order
  std::vector<double> radii_;         // per-point supports in slot order (empty with a global support)
  std::vector<double> inv_radius2_;
  double support_ = 0, inv_support2_ = 0, max_radius_ = 0;
};

/// A fit at x: the implicit value and gradient there, and one projection step: x - distance * direction is
/// the projection onto the primitive fitted at x, whose normal there is `normal`.
struct Pss_step {
  bool defined = false;  ///< false: no sample in reach, or a degenerate fit
  double value = 0;
  Vector3 gradient = Vector3::Zero();
  double distance = 0;
  Vector3 direction = Vector3::Zero();
  Vector3 normal = Vector3::Zero();
  double local_support = 0;  ///< kernel support around x: the length the tolerance is relative to
};

/// The projection rule shared by the models: refit at the moved point (x_{k+1} = x_k - d_k g_k, the paper's
/// iterated Eq. 5, as Ponca does), until the step is below tolerance x local support. MeshLab instead
/// projects the original query onto the primitive fitted at the current iterate; both stop on the
/// stationary set P(x) = x, and moving the point lets the neighbourhood follow it.
///
/// The iteration starts from the projection of x onto the tangent plane of the nearest sample in reach.
/// Started at x itself, a query near the border of the kernel support sees a handful of samples with tiny
/// weights; the primitive fitted to them can pass through x, which is then a (spurious) stationary point
/// far off the surface, and elsewhere there the iteration converges slowly. On the benchmark input (queries
/// 0.01 off a sphere, support 0.011) this is the difference between a few % and no stray projection.
template <typename StepFunction>
Surface_projection iterate_projection(const Pss_samples& samples, const Vector3& x0, StepFunction&& step) {
  const Pss_parameters& parameters = samples.parameters();
  Surface_projection result;
  result.point = x0;
  const std::size_t nearest = samples.nearest_in_reach(x0);
  if (nearest == samples.cloud().size()) {
    result.status = Projection_status::too_far;  // no sample in reach: the surface is undefined here
    return result;
  }
  const Vector3& n = samples.normal(nearest);
  Vector3 x = x0 - (x0 - samples.slot_point(nearest)).dot(n) * n;
  const int budget = parameters.max_iterations > 0 ? parameters.max_iterations : 1;
  for (int it = 1; it <= budget; ++it) {
    const Pss_step s = step(x);
    result.iterations = it;
    if (!s.defined) {  // the iterate left the data, or a degenerate fit
      result.status = Projection_status::unstable;
      return result;
    }
    x -= s.distance * s.direction;
    result.point = x;
    result.normal = s.normal;
    if (std::abs(s.distance) <= parameters.tolerance * s.local_support) {
      result.status = Projection_status::converged;
      return result;
    }
  }
  result.status = Projection_status::not_converged;
  return result;
}

/// value and gradient from a fit, or from the nearest sample's plane where the fit is undefined.
template <typename Fit>
Pss_samples::Plane_value evaluate(const Pss_samples& samples, const Vector3& x, Fit&& fit) {
  const Pss_step s = fit(x);
  if (s.defined) return {s.value, s.gradient};
  return samples.nearest_plane(x);
}

}  // namespace pmorph::internal

#endif  // PMORPH_INTERNAL_PSS_SAMPLES_H
