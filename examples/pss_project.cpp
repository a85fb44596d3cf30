// Smooths a noisy sampling of a sphere by projecting it onto its APSS, then projects off-surface queries.
#include <pmorph/pss/apss.h>
#include <pmorph/pss/project_points.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Point_set_3.h>

#include <cmath>
#include <iostream>
#include <iterator>
#include <random>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point_set = CGAL::Point_set_3<Kernel::Point_3, Kernel::Vector_3>;

int main() {
  // A unit sphere, 20000 samples with exact normals and positional noise 0.005.
  Point_set points;
  points.add_normal_map();
  std::mt19937 rng(42);
  std::normal_distribution<double> g;
  for (int i = 0; i < 20000; ++i) {
    Kernel::Vector_3 n(g(rng), g(rng), g(rng));
    n = n / std::sqrt(n.squared_length());
    points.insert(CGAL::ORIGIN + n + 0.005 * Kernel::Vector_3(g(rng), g(rng), g(rng)), n);
  }

  // 1. The MeshLab-style smoothing: build the APSS of the points and project the points onto it.
  std::vector<pmorph::Surface_projection> smoothed;
  pmorph::project_points<CGAL::Parallel_if_available_tag>(points, pmorph::Surface_kind::apss,
                                                          std::back_inserter(smoothed));
  double before = 0, after = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    before += std::pow(std::sqrt((points.point(i) - CGAL::ORIGIN).squared_length()) - 1, 2);
    after += std::pow(smoothed[i].point.norm() - 1, 2);
  }
  std::cout << "RMS distance to the sphere: " << std::sqrt(before / double(points.size())) << " before, "
            << std::sqrt(after / double(points.size())) << " after projection\n";

  // 2. A surface object queried directly: value (signed, negative inside), gradient, projection.
  pmorph::Oriented_point_cloud cloud;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points.point(i);
    const auto& n = points.normal(i);
    cloud.push_back({p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()});
  }
  pmorph::Pss_parameters parameters;  // scale 0: about 30 samples in the kernel support
  const pmorph::Apss_surface surface(cloud, parameters);
  const pmorph::Vector3 q(0.6, 0.5, 0.7);
  const pmorph::Surface_projection p = surface.project(q);
  std::cout << "support " << surface.support() << "; value at q " << surface.value(q) << " (|q| - 1 = " << q.norm() - 1
            << "); projection at distance " << p.point.norm() - 1 << " from the sphere after " << p.iterations
            << " fits, status " << (p.status == pmorph::Projection_status::converged ? "converged" : "failed") << "\n";
  return p.status == pmorph::Projection_status::converged && std::sqrt(after / double(points.size())) < 0.005 ? 0 : 1;
}
