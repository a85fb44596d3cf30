// pmorph: mean spacing estimation on the uniform grid.
#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/mean_spacing.h>

#include <cmath>
#include <numeric>

namespace pmorph {

double estimate_mean_spacing(const std::vector<Vector3>& points, std::size_t k,
                             const std::function<bool(double)>& callback) {
  if (k == 0) throw Parameter_error("estimate_mean_spacing: k must be positive");
  if (points.size() < 2) return 0;
  if (callback && !callback(0.0)) throw Operation_cancelled("estimate_mean_spacing: cancelled");
  const internal::Neighbor_search grid(points);
  std::vector<double> mean(points.size());
  // Queried in the grid's order (consecutive queries touch the same cells; the input's order may be random),
  // each mean written to its point's slot.
  const bool done = internal::parallel_for_each_index<CGAL::Parallel_if_available_tag>(points.size(), [&](std::size_t slot) {
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<double> d2;
    const std::size_t i = grid.index_of_slot(slot);
    grid.k_nearest(grid.slot_point(slot), k + 1, indices, d2);
    double sum = 0;
    // The point itself (or a duplicate of it) is the first neighbour.
    for (std::size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
    mean[i] = sum / double(d2.size() - 1);
  }, callback);
  if (!done) throw Operation_cancelled("estimate_mean_spacing: cancelled");
  // Summed in index order: the same value whatever the thread count.
  return std::accumulate(mean.begin(), mean.end(), 0.0) / double(points.size());
}

double default_pss_scale(const std::vector<Vector3>& points, const std::function<bool(double)>& callback) {
  return default_pss_scale_factor * estimate_mean_spacing(points, 6, callback);
}

}  // namespace pmorph
