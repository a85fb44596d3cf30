// pmorph: validation and set-up shared by the point set surfaces.
#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/internal/pss_samples.h>
#include <pmorph/mean_spacing.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

namespace pmorph::internal {

Pss_samples::Pss_samples(Oriented_point_cloud cloud, const Pss_parameters& parameters)
    : cloud_(std::move(cloud)), parameters_(parameters) {
  if (cloud_.empty()) throw Input_error("point set surface: the point cloud is empty");
  if (!cloud_.has_normals()) throw Input_error("point set surface: the point cloud has no normals");
  for (std::size_t i = 0; i < cloud_.size(); ++i) {
    if (!cloud_.points[i].allFinite())
      throw Input_error("point set surface: point " + std::to_string(i) + " has a non-finite coordinate");
    const double len = cloud_.normals[i].norm();
    if (!std::isfinite(len) || len == 0)
      throw Input_error("point set surface: normal " + std::to_string(i) + " is zero or not finite");
    cloud_.normals[i] /= len;
  }
  if (!(parameters_.scale >= 0) || !std::isfinite(parameters_.scale))
    throw Parameter_error("scale: must be positive (or 0 for the default), got " + std::to_string(parameters_.scale));
  if (parameters_.per_point_radii && parameters_.radius_neighbors < 1)
    throw Parameter_error("radius_neighbors: must be at least 1");
  if (!(parameters_.tolerance > 0)) throw Parameter_error("tolerance: must be positive");
  if (!(parameters_.apss_beta >= 0)) throw Parameter_error("apss_beta: must be in [0, 1]");
  if (!(parameters_.rimls_sigma_n > 0)) throw Parameter_error("rimls_sigma_n: must be positive");
  if (!(parameters_.rimls_sigma_r >= 0)) throw Parameter_error("rimls_sigma_r: must be positive (or 0 for the default)");

  grid_ = Neighbor_search(cloud_.points);
  normals_.resize(cloud_.size());
  for (std::size_t s = 0; s < cloud_.size(); ++s) normals_[s] = cloud_.normals[grid_.index_of_slot(s)];
  if (!parameters_.per_point_radii) {
    if (parameters_.scale == 0) parameters_.scale = default_pss_scale(cloud_.points);
    support_ = parameters_.scale;
    if (!(support_ > 0))  // every sample at the same place
      throw Input_error("point set surface: cannot derive a kernel scale (all points coincide); give one");
    inv_support2_ = 1 / (support_ * support_);
    return;
  }
  if (parameters_.scale == 0) parameters_.scale = default_pss_radius_factor;
  const std::size_t n = cloud_.size();
  const std::size_t k = std::min<std::size_t>(std::size_t(parameters_.radius_neighbors), n - 1);
  radii_.assign(n, 0);
  parallel_for_each_index<CGAL::Parallel_if_available_tag>(n, [&](std::size_t s) {
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<double> d2;
    grid_.k_nearest(grid_.slot_point(s), k + 1, indices, d2);  // the sample itself comes first
    radii_[s] = parameters_.scale * std::sqrt(d2.back());
  });
  // A sample whose k neighbours coincide with it would have no support: give it the smallest positive one.
  double smallest = 0;
  for (double r : radii_)
    if (r > 0 && (smallest == 0 || r < smallest)) smallest = r;
  if (smallest == 0) throw Input_error("point set surface: cannot derive per-point radii (all points coincide)");
  inv_radius2_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (radii_[i] == 0) radii_[i] = smallest;
    inv_radius2_[i] = 1 / (radii_[i] * radii_[i]);
  }
  max_radius_ = *std::max_element(radii_.begin(), radii_.end());
  support_ = std::accumulate(radii_.begin(), radii_.end(), 0.0) / double(n);
}

bool Pss_samples::is_defined_at(const Vector3& x) const {
  bool found = false;
  // Stops scanning cheaply once found: the remaining callbacks do nothing.
  for_each_neighbor(x, [&](std::size_t, const Vector3&, const Kernel_value&) { found = true; });
  return found;
}

std::size_t Pss_samples::nearest_in_reach(const Vector3& x) const {
  std::size_t best = cloud_.size();
  double best_phi = 0;
  for_each_neighbor(x, [&](std::size_t s, const Vector3&, const Kernel_value& k) {
    if (k.phi > best_phi || (k.phi == best_phi && s < best)) {
      best_phi = k.phi;
      best = s;
    }
  });
  return best;
}

Pss_samples::Plane_value Pss_samples::nearest_plane(const Vector3& x) const {
  const std::size_t i = grid_.nearest(x);
  return {(x - cloud_.points[i]).dot(cloud_.normals[i]), cloud_.normals[i]};
}

}  // namespace pmorph::internal
