// pmorph: mean spacing estimation on the uniform grid.
#include <pmorph/error.h>
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/mean_spacing.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pmorph {

namespace internal {

double mean_spacing_on_grid(const Neighbor_search& grid, std::size_t k, std::size_t max_queries,
                            const std::function<bool(double)>& callback) {
  if (k == 0) throw Parameter_error("estimate_mean_spacing: k must be positive");
  const std::size_t n = grid.size();
  if (n < 2) return 0;
  if (callback && !callback(0.0)) throw Operation_cancelled("estimate_mean_spacing: cancelled");
  const std::size_t m = std::max<std::size_t>(1, std::min(n, max_queries));
  std::vector<double> mean(m);
  // Queried in the grid's order (consecutive queries touch the same cells; the input's order may be random),
  // query q at slot q n / m: spread over the cells, hence over space. Each mean is written to its own entry.
  const bool done = parallel_for_each_index<CGAL::Parallel_if_available_tag>(m, [&](std::size_t q) {
    thread_local std::vector<std::size_t> indices;
    thread_local std::vector<double> d2;
    const std::size_t slot = m == n ? q : std::size_t(double(q) * double(n) / double(m));
    grid.k_nearest(grid.slot_point(slot), k + 1, indices, d2);
    double sum = 0;
    // The point itself (or a duplicate of it) is the first neighbour.
    for (std::size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
    mean[q] = sum / double(d2.size() - 1);
  }, callback);
  if (!done) throw Operation_cancelled("estimate_mean_spacing: cancelled");
  // Summed in query order: the same value whatever the thread count.
  return std::accumulate(mean.begin(), mean.end(), 0.0) / double(m);
}

}  // namespace internal

double estimate_mean_spacing(const std::vector<Vector3>& points, std::size_t k,
                             const std::function<bool(double)>& callback) {
  if (k == 0) throw Parameter_error("estimate_mean_spacing: k must be positive");
  if (points.size() < 2) return 0;
  return internal::mean_spacing_on_grid(internal::Neighbor_search(points), k, points.size(), callback);
}

double default_pss_scale(const std::vector<Vector3>& points, const std::function<bool(double)>& callback) {
  if (points.size() < 2) return 0;
  return default_pss_scale_factor *
         internal::mean_spacing_on_grid(internal::Neighbor_search(points), 6, default_pss_scale_queries, callback);
}

}  // namespace pmorph
