// Exact samples of the offset surface {d_I = s} of a closed triangle mesh I by a ball of radius s, on one side:
// the boundary of the dilation D = {d_I <= s} (outward) or of the erosion E = {d_I <= -s} (inward). Used by
// test_closing_opening and bench_closing_opening to build the exact closing and opening (∂C = {x in D :
// d(x, ∂D) = s}, ∂O = {x outside E : d(x, ∂E) = s}).
#ifndef PMORPH_TEST_EXACT_OFFSET_BOUNDARY_H
#define PMORPH_TEST_EXACT_OFFSET_BOUNDARY_H

#include "mesh_offset_reference.h"

#include <pmorph/point_cloud.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pmorph_test {

enum class Offset_side { outward, inward };

/// Points f + s u for mesh points f at spacing about `delta` and every direction u of f's outer (inward: inner)
/// normal cone (faces: the face normal on a barycentric grid; edges: the arc between the two face normals;
/// vertices: random convex combinations of the incident face normals), kept when their distance to the mesh
/// is s to 1e-9 s (their foot is f). Unsigned distances suffice: a candidate at distance s from the mesh along
/// a direction of its point's cone has not crossed the mesh (it would be closer). Distances to this sampling
/// exceed the true ones by at most about delta² / (4 s).
inline std::vector<pmorph::Vector3> exact_offset_boundary(const Mesh_offset_reference::Mesh& mesh, double s,
                                                          Offset_side side, double delta) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using pmorph::Vector3;
  using K = Mesh_offset_reference::K;
  using Mesh = Mesh_offset_reference::Mesh;
  Mesh_offset_reference::Tree tree(faces(mesh).first, faces(mesh).second, mesh);
  tree.accelerate_distance_queries();
  auto point = [&](Mesh::Vertex_index v) {
    const auto& p = mesh.point(v);
    return Vector3(p.x(), p.y(), p.z());
  };
  const double sign = side == Offset_side::outward ? 1 : -1;
  std::vector<Vector3> face_normal(mesh.number_of_faces());
  for (auto f : mesh.faces()) {
    const auto n = PMP::compute_face_normal(f, mesh);
    face_normal[std::size_t(f)] = sign * Vector3(n.x(), n.y(), n.z());
  }
  std::vector<Vector3> out;
  auto keep = [&](const Vector3& f, const Vector3& u) {
    const Vector3 q = f + s * u;
    if (std::abs(std::sqrt(tree.squared_distance(K::Point_3(q.x(), q.y(), q.z()))) - s) < 1e-9 * s) out.push_back(q);
  };
  for (auto f : mesh.faces()) {
    std::vector<Vector3> v;
    for (auto w : vertices_around_face(mesh.halfedge(f), mesh)) v.push_back(point(w));
    const double longest = std::max({(v[1] - v[0]).norm(), (v[2] - v[1]).norm(), (v[0] - v[2]).norm()});
    const int n = std::max(1, int(std::ceil(longest / delta)));
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j)
        keep(v[0] + (v[1] - v[0]) * (double(i) / n) + (v[2] - v[0]) * (double(j) / n), face_normal[std::size_t(f)]);
  }
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge(e);
    const Vector3 a = point(mesh.source(h)), b = point(mesh.target(h));
    const Vector3 n1 = face_normal[std::size_t(mesh.face(h))], n2 = face_normal[std::size_t(mesh.face(mesh.opposite(h)))];
    const double angle = std::acos(std::clamp(n1.dot(n2), -1.0, 1.0));
    const int along = std::max(1, int(std::ceil((b - a).norm() / delta)));
    const int across = std::max(1, int(std::ceil(s * angle / delta)));
    for (int i = 0; i < along; ++i)
      for (int k = 0; k <= across; ++k) {
        // Spherical interpolation between the two normals (normalised below, so no division by sin(angle)).
        const double t = double(k) / across;
        const Vector3 u = angle > 1e-9 ? Vector3(std::sin((1 - t) * angle) * n1 + std::sin(t * angle) * n2) : n1;
        keep(a + (b - a) * ((i + 0.5) / along), u.normalized());
      }
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (auto v : mesh.vertices()) {
    std::vector<Vector3> normals;
    for (auto f : faces_around_target(mesh.halfedge(v), mesh))
      if (f != Mesh::null_face()) normals.push_back(face_normal[std::size_t(f)]);
    double spread = 0;
    for (const Vector3& a : normals)
      for (const Vector3& b : normals) spread = std::max(spread, std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
    const int count = std::min(400, int(std::ceil(std::pow(s * spread / delta, 2))));
    for (int k = 0; k < count; ++k) {
      Vector3 u = Vector3::Zero();
      for (const Vector3& n : normals) u += -std::log(uniform(rng) + 1e-300) * n;
      if (u.norm() > 0) keep(point(v), u.normalized());
    }
  }
  return out;
}

}  // namespace pmorph_test

#endif  // PMORPH_TEST_EXACT_OFFSET_BOUNDARY_H
