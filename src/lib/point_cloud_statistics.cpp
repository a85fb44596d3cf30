#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud_statistics.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/property_map.h>

#include <cmath>

namespace pmorph {

Point_cloud_statistics compute_statistics(const Oriented_point_cloud& cloud) {
  using Kernel = CGAL::Epick;
  using Point = Kernel::Point_3;
  using Point_map = CGAL::Pointer_property_map<Point>::const_type;
  using Traits = CGAL::Search_traits_adapter<std::size_t, Point_map, CGAL::Search_traits_3<Kernel>>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  using Tree = Search::Tree;
  using Distance = Search::Distance;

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

  std::vector<Point> points;
  points.reserve(cloud.size());
  for (const Vector3& p : cloud.points) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::size_t> ids(points.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
  Point_map point_map(points.data());
  Tree tree(ids.begin(), ids.end(), Tree::Splitter(), Traits(point_map));
  tree.build<CGAL::Parallel_if_available_tag>();
  std::vector<double> nearest(points.size(), 0.0);
  internal::parallel_for_each_index<CGAL::Parallel_if_available_tag>(points.size(), [&](std::size_t i) {
    // Two neighbours: the point itself and the nearest other one (duplicates make the second one 0).
    Search search(tree, points[i], 2, 0, true, Distance(point_map));
    double best = HUGE_VAL;
    for (const auto& neighbor : search)
      if (neighbor.first != i) best = std::min(best, std::sqrt(neighbor.second));
    nearest[i] = best;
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
