#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/render/splat_radii.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>

#include <cmath>
#include <string>

namespace pmorph {

std::vector<double> knn_splat_radii(const std::vector<Vector3>& points, unsigned int k, double scale, bool parallel) {
  if (k == 0) throw Parameter_error("k: the number of neighbours must be positive");
  if (!(scale > 0) || !std::isfinite(scale)) throw Parameter_error("radius scale: must be positive");
  if (points.size() <= k)
    throw Input_error("splat radii: need more than k = " + std::to_string(k) + " points, got " +
                      std::to_string(points.size()));
  using K = CGAL::Epick;
  using Traits = CGAL::Search_traits_3<K>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  std::vector<K::Point_3> cgal_points;
  cgal_points.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vector3& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw Input_error("splat radii: point " + std::to_string(i) + " has a non-finite coordinate");
    cgal_points.emplace_back(p.x(), p.y(), p.z());
  }
  Search::Tree tree(cgal_points.begin(), cgal_points.end());
  tree.build();  // queries from several threads need the tree built beforehand
  std::vector<double> radii(points.size(), 0.0);
  auto body = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Search search(tree, cgal_points[i], k + 1);  // the point itself comes back first
      double farthest = 0;
      for (const auto& neighbour : search) farthest = std::max(farthest, neighbour.second);
      radii[i] = scale * std::sqrt(farthest);
    }
  };
  if (parallel)
    internal::chunked_for<CGAL::Parallel_if_available_tag>(points.size(), body);
  else
    internal::chunked_for<CGAL::Sequential_tag>(points.size(), body);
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
