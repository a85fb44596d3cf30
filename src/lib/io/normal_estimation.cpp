// Normal estimation for clouds read without normals: CGAL's jet fit, then its MST orientation.
#include <pmorph/io/read_point_cloud.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <atomic>
#include <functional>
#include <tuple>

namespace pmorph {

std::size_t estimate_and_orient_normals(Oriented_point_cloud& cloud, unsigned int k, const Progress_callback& callback) {
  using Kernel = CGAL::Epick;
  using Item = std::tuple<Kernel::Point_3, Kernel::Vector_3, std::size_t>;
  if (cloud.size() < 3) throw Input_error("cannot estimate normals of fewer than 3 points");
  if (k < 3) throw Parameter_error("normal_neighbors: at least 3 neighbours are needed, got " + std::to_string(k));
  k = static_cast<unsigned int>(std::min<std::size_t>(k, cloud.size() - 1));
  std::vector<Item> items(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Vector3& p = cloud.points[i];
    items[i] = Item(Kernel::Point_3(p.x(), p.y(), p.z()), Kernel::Vector_3(0, 0, 0), i);
  }
  CGAL::Nth_of_tuple_property_map<0, Item> point_map;
  CGAL::Nth_of_tuple_property_map<1, Item> normal_map;
  // Progress: the jet fit is most of the time. CGAL 5.5's mst_orient_normals takes no callback (its
  // named parameters have none), so the orientation is polled only before and after.
  // CGAL builds its kd-tree before the jet fit's first report: poll once before that too.
  std::atomic<bool> stopped{callback && !callback(0.0)};
  if (stopped) throw Operation_cancelled("normal estimation cancelled");
  std::function<bool(double)> jet_callback;
  if (callback)
    jet_callback = [&](double f) {
      if (!callback(0.8 * f)) stopped = true;
      return !stopped;
    };
  CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(
      items, k, CGAL::parameters::point_map(point_map).normal_map(normal_map).callback(jet_callback));
  if (stopped || (callback && !callback(0.8))) throw Operation_cancelled("normal estimation cancelled");
  // mst_orient_normals reorders the range (oriented first); the index restores the input order.
  auto first_unoriented =
      CGAL::mst_orient_normals(items, k, CGAL::parameters::point_map(point_map).normal_map(normal_map));
  const std::size_t unoriented = static_cast<std::size_t>(items.end() - first_unoriented);
  if (callback && !callback(1.0)) throw Operation_cancelled("normal estimation cancelled");
  cloud.normals.assign(cloud.size(), Vector3::Zero());
  for (const Item& item : items) {
    const Kernel::Vector_3& n = std::get<1>(item);
    Vector3 v(n.x(), n.y(), n.z());
    double length = v.norm();
    // A degenerate neighbourhood (all neighbours collinear) has no normal: keep an arbitrary unit vector
    // rather than a zero one, which every consumer would have to special-case.
    cloud.normals[std::get<2>(item)] = length > 0 && std::isfinite(length) ? Vector3(v / length) : Vector3(0, 0, 1);
  }
  return unoriented;
}

}  // namespace pmorph
