// pmorph: uniform sampling of triangle meshes (Poisson disk or stratified), with exact face normals.
#ifndef PMORPH_SAMPLING_MESH_SAMPLING_H
#define PMORPH_SAMPLING_MESH_SAMPLING_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>
#include <pmorph/sampling/mesh_sampling_method.h>
#include <pmorph/triangle_soup.h>

#include <boost/graph/graph_traits.hpp>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace pmorph {

/// \ingroup PkgPmorphSampling
struct Mesh_sampling_options {
  /// Target distance between neighbouring samples. 0: `spacing_fraction` times the bounding-box diagonal.
  double spacing = 0;
  double spacing_fraction = 0.005;
  Mesh_sampling_method method = Mesh_sampling_method::sample_elimination;
  /// Candidates drawn per output sample before the elimination (Yuksel recommends 3 to 5; more is more
  /// uniform and slower). Not used by the stratified method.
  double oversampling = 5;
  std::uint64_t seed = 0;
  /// Also sample the sharp edges: every edge shared by exactly two triangles whose normals differ by more than
  /// this angle (degrees, in [0, 180)) gets samples at most `spacing` apart along it, plus one at each of its
  /// end vertices, appended after the surface samples. Their normal is the mean of the two faces' (at a vertex:
  /// of its sharp edges' means). 0 (default): none. A ball dilation from samples off a convex edge errs at first
  /// order in their distance to it (benchmark/README.md, Table 2). Edges are found through shared vertex
  /// indices: a soup with duplicated vertices has none.
  double sharp_edge_angle = 0;
  /// Memory budget: Parameter_error, before any work, when the spacing would give more samples than this;
  /// the message gives the estimate in samples, candidates and bytes (about 540 bytes per sample with the
  /// default oversampling).
  std::size_t max_points = 50'000'000;
  /// Progress (fraction done); returning false stops the work within a few ms: Operation_cancelled.
  Progress_callback callback;
};

/// \ingroup PkgPmorphSampling
struct Mesh_sampling_report {
  double spacing = 0;       ///< absolute spacing used
  double surface_area = 0;  ///< total area of the triangles
  std::size_t candidates = 0;  ///< candidates of the elimination (stratified: the samples)
  std::size_t degenerate_triangles = 0;  ///< zero-area triangles, never sampled
  /// For each sample, the index of the triangle it lies on (a sharp-edge sample: one of its edge's triangles).
  std::vector<std::size_t> triangle_of_sample;
  std::size_t sharp_edge_samples = 0;  ///< samples on sharp edges and their vertices (the last ones)
};

/// \ingroup PkgPmorphSampling
/// Samples the surface of `soup`:
/// 1. `oversampling * N` candidates are drawn uniformly by area (each carries its triangle's exact unit
///    normal, from the vertex order), with N = 2 A / (sqrt(3) h^2), the number of points of a hexagonal
///    packing of spacing h on area A;
/// 2. sample elimination (C. Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets",
///    Eurographics 2015) removes, one at a time, the candidate with the largest weight
///    sum_j (1 - d_ij / (2 r_max))^8 over neighbours closer than 2 r_max = h, until N remain. Distances
///    are clamped below at 2 r_min = h * 0.65 * (1 - (N/M)^1.5), the paper's weight limiting.
/// The result is a Poisson-disk set whose nearest-neighbour distances concentrate around 0.8 h, every point
/// exactly on a triangle with that triangle's normal. With `method = Mesh_sampling_method::stratified`, step 1
/// draws the N samples themselves, one per stratum of area A / N (see Mesh_sampling_method), and there is
/// no step 2. Deterministic for a given seed, whatever the thread
/// count. Throws Parameter_error for a non-positive or non-finite spacing or oversampling < 1, or too many
/// points; Input_error when the soup has no non-degenerate triangle, non-finite vertices or indices out of
/// range; Operation_cancelled when the callback stops the work.
Oriented_point_cloud sample_triangle_soup(const Triangle_soup& soup, const Mesh_sampling_options& options = {},
                                          Mesh_sampling_report* report = nullptr);

/// \ingroup PkgPmorphSampling
/// The same for any CGAL `FaceListGraph` whose faces are triangles (CGAL::Surface_mesh, Polyhedron_3...),
/// read through its `vertex_point` property map. Triangle indices in the report are the faces' positions in
/// `faces(mesh)`.
template <typename TriangleMesh>
Oriented_point_cloud sample_triangle_mesh(const TriangleMesh& mesh, const Mesh_sampling_options& options = {},
                                          Mesh_sampling_report* report = nullptr) {
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  auto vpm = get(CGAL::vertex_point, mesh);
  Triangle_soup soup;
  std::unordered_map<vertex_descriptor, std::size_t> index;
  for (vertex_descriptor v : vertices(mesh)) {
    const auto& p = get(vpm, v);
    index.emplace(v, soup.vertices.size());
    soup.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  for (auto f : faces(mesh)) {
    if (!CGAL::is_triangle(halfedge(f, mesh), mesh))
      throw Input_error("sample_triangle_mesh: face " + std::to_string(soup.triangles.size()) +
                        " is not a triangle (triangulate the mesh first)");
    auto h = halfedge(f, mesh);
    soup.triangles.push_back({index.at(source(h, mesh)), index.at(target(h, mesh)),
                              index.at(target(next(h, mesh), mesh))});
  }
  return sample_triangle_soup(soup, options, report);
}

}  // namespace pmorph

#endif  // PMORPH_SAMPLING_MESH_SAMPLING_H
