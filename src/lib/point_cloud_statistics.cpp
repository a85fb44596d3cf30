#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud_statistics.h>

#include <pmorph/internal/neighbor_search.h>

#include <cmath>

namespace pmorph {

Point_cloud_statistics compute_statistics(const Oriented_point_cloud& cloud) {
  Point_cloud_statistics s;
  s.points = cloud.size();
  s.has_normals = cloud.has_normals();
  if (cloud.empty()) return s;
  s.bbox_min = s.bbox_max = cloud.points.front();
  for (const Vector3& p : cloud.points) {
    s.bbox_min = s.bbox_min.cwiseMin(p);
    s.bbox_max = s.bbox_max.cwiseMax(p);
  }
  s.diagonal = (s.bbox_max - s.bbox_min).norm();
  if (cloud.size() < 2) return s;

  const internal::Neighbor_search search(cloud.points);
  std::vector<double> nearest(cloud.size(), 0.0);
  internal::chunked_for<CGAL::Parallel_if_available_tag>(cloud.size(), [&](std::size_t b, std::size_t e) {
    std::vector<std::size_t> indices;
    std::vector<double> squared;
    for (std::size_t i = b; i < e; ++i) {
      // Two neighbours: the point itself and the nearest other one (duplicates make the second one 0).
      search.k_nearest(cloud.points[i], 2, indices, squared);
      double best = HUGE_VAL;
      for (std::size_t k = 0; k < indices.size(); ++k)
        if (indices[k] != i) best = std::min(best, std::sqrt(squared[k]));
      nearest[i] = best;
    }
  });
  double sum = 0;
  for (double d : nearest) {
    sum += d;
    s.max_spacing = std::max(s.max_spacing, d);
    if (d == 0) ++s.duplicate_points;
  }
  s.mean_spacing = sum / double(nearest.size());
  return s;
}

}  // namespace pmorph
