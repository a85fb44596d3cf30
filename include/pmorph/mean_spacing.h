// pmorph: the mean sample spacing of a point cloud, and the default kernel scales derived from it.
#ifndef PMORPH_MEAN_SPACING_H
#define PMORPH_MEAN_SPACING_H

#include <pmorph/point_cloud.h>

#include <cstddef>
#include <functional>
#include <vector>

namespace pmorph {

namespace internal {
class Neighbor_search;
}

/// Mean over the points of the average distance to their k nearest neighbours (the point itself excluded),
/// as CGAL's compute_average_spacing. Deterministic, TBB-parallel when available. Returns 0 for fewer than
/// two points; throws Input_error on a non-finite point and Parameter_error when k == 0. `callback` gets the
/// fraction done (false: Operation_cancelled).
double estimate_mean_spacing(const std::vector<Vector3>& points, std::size_t k = 6,
                             const std::function<bool(double)>& callback = {});
inline double estimate_mean_spacing(const Oriented_point_cloud& cloud, std::size_t k = 6,
                                    const std::function<bool(double)>& callback = {}) {
  return estimate_mean_spacing(cloud.points, k, callback);
}

/// Ratio of the default global PSS support to estimate_mean_spacing(points, 6): about 30 samples in the
/// kernel support of a surface sampling, the neighbourhood size PSS implementations usually aim at.
constexpr double default_pss_scale_factor = 3.0;
/// Default per-point radius factor (radius of sample i = factor x distance to its 16th neighbour).
constexpr double default_pss_radius_factor = 1.5;

/// Query points of the default scale's estimate: at most this many, spread over space (see default_pss_scale).
constexpr std::size_t default_pss_scale_queries = 32768;

/// default_pss_scale_factor x the mean distance to the 6 nearest neighbours, averaged over at most
/// default_pss_scale_queries points taken at regular steps of a grid's cell order (every point when there are
/// fewer; the neighbours are searched among all points): an estimate of 3 x estimate_mean_spacing(points, 6)
/// to the statistical error of that subsample, at about a tenth of its cost for 300k points
/// (benchmark/README.md, end to end); the scale is a smoothing length. Deterministic, whatever the threads.
double default_pss_scale(const std::vector<Vector3>& points, const std::function<bool(double)>& callback = {});

namespace internal {
/// The mean distance to the k nearest neighbours of the points of `grid`, over `max_queries` of them at regular
/// steps of its slot order (all of them when max_queries >= size). Shared by estimate_mean_spacing() and the
/// default PSS scale, which reuses the surface's own grid.
double mean_spacing_on_grid(const Neighbor_search& grid, std::size_t k, std::size_t max_queries,
                            const std::function<bool(double)>& callback = {});
}  // namespace internal

}  // namespace pmorph

#endif  // PMORPH_MEAN_SPACING_H
