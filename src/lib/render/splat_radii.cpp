#include <pmorph/error.h>
#include <pmorph/internal/sub_progress.h>
#include <pmorph/render/splat_radii.h>

#include <pmorph/internal/neighbor_search.h>

#include <cmath>
#include <string>

namespace pmorph {

std::vector<double> knn_splat_radii(const std::vector<Vector3>& points, unsigned int k, double scale, bool parallel,
                                    const Progress_callback& callback) {
  if (k == 0) throw Parameter_error("k: the number of neighbours must be positive");
  if (!(scale > 0) || !std::isfinite(scale)) throw Parameter_error("radius scale: must be positive");
  if (points.size() <= k)
    throw Input_error("splat radii: need more than k = " + std::to_string(k) + " points, got " +
                      std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vector3& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Input_error("splat radii: point " + std::to_string(i) + " has a non-finite coordinate");
  }
  if (callback && !callback(0.0)) throw Operation_cancelled("splat radii: cancelled");
  // The grid is about a third of the work, the k nearest of every point the rest.
  const internal::Neighbor_search search(points, 0, internal::sub_progress(callback, 0.0, 0.3));
  std::vector<double> radii(points.size(), 0.0);
  auto body = [&](std::size_t b, std::size_t e) {
    std::vector<std::size_t> indices;
    std::vector<double> squared;
    for (std::size_t i = b; i < e; ++i) {
      search.k_nearest(points[i], k + 1, indices, squared);  // the point itself comes back first
      radii[i] = scale * std::sqrt(squared.back());
    }
  };
  const Progress_callback queries = internal::sub_progress(callback, 0.3, 1.0);
  const bool done = parallel ? internal::chunked_for<CGAL::Parallel_if_available_tag>(points.size(), body, queries)
                             : internal::chunked_for<CGAL::Sequential_tag>(points.size(), body, queries);
  if (!done) throw Operation_cancelled("splat radii: cancelled");
  double sum = 0;
  std::size_t positive = 0;
  for (double r : radii)
    if (r > 0) sum += r, ++positive;
  if (positive == 0) throw Input_error("splat radii: all points coincide");
  for (double& r : radii)
    if (r == 0) r = sum / double(positive);
  return radii;
}

}  // namespace pmorph
