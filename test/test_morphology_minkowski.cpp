// Dilations of small non-convex polyhedra by a cube and an octahedron against CGAL's exact Minkowski sum
// (minkowski_sum_3 on Epeck Nef polyhedra): two-sided Hausdorff distance between the output points and the
// exact boundary.
#include <pmorph/internal/neighbor_search.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/sampling/mesh_sampling.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/minkowski_sum_3.h>

#include <gtest/gtest.h>

#include <vector>

using namespace pmorph;

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using Nef = CGAL::Nef_polyhedron_3<EK>;
using EMesh = CGAL::Surface_mesh<EK::Point_3>;
using IK = CGAL::Exact_predicates_inexact_constructions_kernel;
using IMesh = CGAL::Surface_mesh<IK::Point_3>;

// A union of axis-aligned boxes as an exact Nef polyhedron.
Nef box(double x0, double y0, double z0, double x1, double y1, double z1) {
  EMesh m;
  CGAL::make_hexahedron(EK::Point_3(x0, y0, z0), EK::Point_3(x1, y0, z0), EK::Point_3(x1, y1, z0), EK::Point_3(x0, y1, z0),
                        EK::Point_3(x0, y1, z1), EK::Point_3(x0, y0, z1), EK::Point_3(x1, y0, z1), EK::Point_3(x1, y1, z1), m);
  return Nef(m);
}

Nef octahedron(double s) {
  EMesh m;
  const EK::Point_3 v[6] = {{s, 0, 0}, {-s, 0, 0}, {0, s, 0}, {0, -s, 0}, {0, 0, s}, {0, 0, -s}};
  std::vector<EMesh::Vertex_index> vi;
  for (const auto& p : v) vi.push_back(m.add_vertex(p));
  const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const auto& t : f) m.add_face(vi[t[0]], vi[t[1]], vi[t[2]]);
  return Nef(m);
}

IMesh to_inexact(const Nef& nef) {
  EMesh e;
  CGAL::convert_nef_polyhedron_to_polygon_mesh(nef, e, true);
  IMesh m;
  std::vector<IMesh::Vertex_index> map(e.number_of_vertices());
  for (auto v : e.vertices()) {
    const auto& p = e.point(v);
    map[v.idx()] = m.add_vertex(IK::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  }
  for (auto f : e.faces()) {
    std::vector<IMesh::Vertex_index> face;
    for (auto v : CGAL::vertices_around_face(e.halfedge(f), e)) face.push_back(map[v.idx()]);
    m.add_face(face);
  }
  return m;
}

class Exact_surface : public Point_set_surface {
 public:
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<IMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<IK, Primitive>>;
  Exact_surface(const IMesh& mesh, Oriented_point_cloud samples)
      : mesh_(mesh), tree_(faces(mesh_).first, faces(mesh_).second, mesh_), samples_(std::move(samples)) {
    tree_.accelerate_distance_queries();
  }
  double value(const Vector3&) const override { return 0; }
  Vector3 gradient(const Vector3&) const override { return Vector3::UnitZ(); }
  // The exact closest point on the mesh, with the normal of its face.
  Surface_projection project(const Vector3& x) const override {
    const auto [p, f] = tree_.closest_point_and_primitive(IK::Point_3(x.x(), x.y(), x.z()));
    Surface_projection r;
    r.point = Vector3(p.x(), p.y(), p.z());
    const auto n = CGAL::Polygon_mesh_processing::compute_face_normal(f, mesh_);
    r.normal = Vector3(n.x(), n.y(), n.z());
    r.status = Projection_status::converged;
    return r;
  }
  bool is_inside(const Vector3&) const override { return false; }
  bool is_defined_at(const Vector3&) const override { return false; }
  const Oriented_point_cloud& samples() const override { return samples_; }
  Surface_kind kind() const override { return Surface_kind::imls; }
  double support() const override { return 0; }
  const Pss_parameters& parameters() const override { return parameters_; }
  double distance(const Vector3& x) const {
    return std::sqrt(tree_.squared_distance(IK::Point_3(x.x(), x.y(), x.z())));
  }

 private:
  IMesh mesh_;
  Tree tree_;
  Oriented_point_cloud samples_;
  Pss_parameters parameters_;
};

template <typename Element>
void expect_matches_minkowski_sum(const Nef& shape, const Nef& element_nef, const Element& element, double h) {
  Nef a = shape, b = element_nef;
  const Nef sum = CGAL::minkowski_sum_3(a, b);
  IMesh input = to_inexact(shape), result = to_inexact(sum);
  CGAL::Polygon_mesh_processing::triangulate_faces(input);
  CGAL::Polygon_mesh_processing::triangulate_faces(result);
  Mesh_sampling_options options;
  options.spacing = h / 2;
  const Exact_surface surface(input, sample_triangle_mesh(input, options));
  Morphology_sampling_parameters p;
  p.spacing = h;
  Oriented_point_cloud out;
  const Morphology_report rep = sample_morphology(surface, element, Morphology_side::dilation, p, out);
  ASSERT_EQ(rep.status, Morphology_status::success);
  const Exact_surface exact(result, Oriented_point_cloud());
  double out_to_exact = 0;
  for (const Vector3& x : out.points) out_to_exact = std::max(out_to_exact, exact.distance(x));
  options.spacing = h / 4;
  const Oriented_point_cloud reference = sample_triangle_mesh(result, options);
  const internal::Neighbor_search search(out.points);
  double exact_to_out = 0;
  for (const Vector3& r : reference.points)
    exact_to_out = std::max(exact_to_out, (search.point(search.nearest(r)) - r).norm());
  std::printf("%zu points: Hausdorff output->exact %.2e, exact->output %.2e (spacing %.2e)\n", out.size(),
              out_to_exact, exact_to_out, h);
  // The goal for polyhedral elements against the exact sum: Hausdorff <= 0.5 x spacing.
  EXPECT_LT(out_to_exact, 0.5 * h);
  EXPECT_LT(exact_to_out, 2 * h);
}

// An L-shape: two boxes; a notched box: a box minus a slot.
Nef l_shape() { return box(0, 0, 0, 2, 1, 1) + box(0, 0, 0, 1, 2, 1); }
Nef notched_box() { return box(0, 0, 0, 2, 2, 1) - box(0.7, -0.1, 0.5, 1.3, 2.1, 1.1); }

}  // namespace

TEST(MorphologyMinkowski, LShapeDilatedByACube) {
  const double s = 0.2;
  expect_matches_minkowski_sum(l_shape(), box(-s, -s, -s, s, s, s), Cube_element(s), 0.05);
}

TEST(MorphologyMinkowski, NotchedBoxDilatedByAnOctahedron) {
  const double s = 0.2;
  expect_matches_minkowski_sum(notched_box(), octahedron(s), Octahedron_element(s), 0.05);
}
