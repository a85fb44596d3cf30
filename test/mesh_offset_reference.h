// Exact references for dilations / erosions of a closed triangle mesh by a ball: signed distances through
// CGAL's AABB_tree and Side_of_triangle_mesh, and points of the exact offset surface for coverage.
#ifndef PMORPH_TEST_MESH_OFFSET_REFERENCE_H
#define PMORPH_TEST_MESH_OFFSET_REFERENCE_H

#include <pmorph/point_cloud.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace pmorph_test {

class Mesh_offset_reference {
 public:
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

  explicit Mesh_offset_reference(const Mesh& mesh) : mesh_(mesh), tree_(faces(mesh_).first, faces(mesh_).second, mesh_) {
    tree_.accelerate_distance_queries();
    side_ = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(tree_);
    const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(mesh_);
    diagonal_ = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                          CGAL::square(box.zmax() - box.zmin()));
  }
  double diagonal() const { return diagonal_; }
  const Mesh& mesh() const { return mesh_; }
  /// Points of the exact offset surface {signed distance = offset} (offset > 0: dilation by a ball, < 0:
  /// erosion): candidates p + offset u from the samples p, along their normal and along random directions,
  /// kept when their signed distance is the offset (so their closest point is p's region).
  std::vector<pmorph::Vector3> offset_surface_points(const pmorph::Oriented_point_cloud& samples, double offset,
                                                     int random_directions = 4) const {
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    std::vector<pmorph::Vector3> out;
    const double tolerance = 1e-9 * diagonal_;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      for (int k = 0; k <= random_directions; ++k) {
        pmorph::Vector3 u = samples.normals[i];
        if (k > 0) {
          u = pmorph::Vector3(g(rng), g(rng), g(rng)).normalized();
          if (u.dot(samples.normals[i]) < 0) u = -u;
        }
        const pmorph::Vector3 q = samples.points[i] + offset * u;
        if (std::abs(signed_distance(q) - offset) < tolerance) out.push_back(q);
      }
    }
    return out;
  }
  /// Distance to the mesh, positive outside, negative inside.
  double signed_distance(const pmorph::Vector3& x) const {
    const K::Point_3 p(x.x(), x.y(), x.z());
    const double d = std::sqrt(CGAL::to_double(tree_.squared_distance(p)));
    return (*side_)(p) == CGAL::ON_BOUNDED_SIDE ? -d : d;
  }

 private:
  Mesh mesh_;
  Tree tree_;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, K>> side_;
  double diagonal_ = 0;
};

}  // namespace pmorph_test

#endif  // PMORPH_TEST_MESH_OFFSET_REFERENCE_H
