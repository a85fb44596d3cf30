// pmorph: reading oriented point clouds from PLY, XYZ/PWN and (sampled) OFF/OBJ/STL meshes.
#ifndef PMORPH_IO_READ_POINT_CLOUD_H
#define PMORPH_IO_READ_POINT_CLOUD_H

#include <pmorph/error.h>
#include <pmorph/internal/parallel.h>
#include <pmorph/point_cloud.h>
#include <pmorph/sampling/mesh_sampling_method.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace pmorph {

/// \ingroup PkgPmorphIO
/// Options of read_point_cloud() and read_point_set().
struct Read_options {
  /// Meshes (.off, .obj, .stl) are sampled at this spacing (absolute length). 0: use
  /// `sample_spacing_fraction` times the mesh's bounding-box diagonal.
  double sample_spacing = 0;
  double sample_spacing_fraction = 0.005;
  /// How meshes are sampled (Mesh_sampling_options::method): Poisson disk by default, or stratified.
  Mesh_sampling_method sample_method = Mesh_sampling_method::sample_elimination;
  /// Meshes: also sample the edges sharper than this angle (degrees; Mesh_sampling_options::sharp_edge_angle).
  /// 0: not.
  double sample_sharp_edge_angle = 0;
  /// Missing normals are an Input_error instead of being estimated.
  bool require_normals = false;
  /// When normals are missing (and not required): estimate them with a jet fit on this many neighbours
  /// and orient them with a minimum spanning tree (estimate_and_orient_normals(): the method of
  /// CGAL::jet_estimate_normals and CGAL::mst_orient_normals, interruptible). false: return the cloud
  /// without normals.
  bool estimate_normals = true;
  unsigned int normal_neighbors = 18;
  /// Seed of the mesh sampler: the same seed gives the same samples.
  std::uint64_t seed = 0;
  /// Mesh sampling refuses (Parameter_error) a spacing that would produce more points than this.
  std::size_t max_points = 50'000'000;
  /// Progress and cancellation: loading and parsing (polled every few MB and every 65536 lines or
  /// elements), mesh sampling, normal estimation (every stage, every few ms). Returning false stops with
  /// Operation_cancelled; nothing is returned.
  Progress_callback callback;
};

/// \ingroup PkgPmorphIO
/// What read_point_cloud() found and did, for reports and warnings.
struct Read_report {
  std::string format;          ///< "ply ascii", "ply binary_little_endian", "xyz", "off", "stl binary", ...
  std::size_t points = 0;      ///< points returned
  bool normals_in_file = false;
  bool normals_estimated = false;  ///< normals were missing and were estimated and oriented
  std::size_t normals_unoriented = 0;  ///< estimated normals the MST could not reach (orientation is a guess)
  bool sampled_from_mesh = false;
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  double sample_spacing = 0;  ///< absolute spacing used for a mesh
  double surface_area = 0;    ///< of a sampled mesh
  std::size_t sharp_edge_samples = 0;  ///< of them, on the mesh's sharp edges (sample_sharp_edge_angle)
};

/// \ingroup PkgPmorphIO
/// Reads `path`, choosing the format from its extension (case-insensitive):
/// - `.ply`: ASCII, binary little- or big-endian; properties x, y, z and optionally nx, ny, nz of element
///   `vertex` (any numeric type; other properties and elements are skipped). Faces are ignored.
/// - `.xyz`, `.pwn`: one point a line, `x y z` or `x y z nx ny nz` (the same on every line); empty lines and
///   lines starting with `#` are skipped.
/// - `.off`, `.obj`, `.stl` (ASCII or binary): the surface is sampled with sample_triangle_soup()
///   (area-uniform, exact face normals, Poisson-disk thinning or `options.sample_method`) at
///   `options.sample_spacing`.
///
/// Normals read from a file are normalised. Throws Input_error, naming the file and the line (text formats) or
/// element (binary), for a missing or unreadable file, an unknown extension, an empty cloud, a malformed or
/// truncated file, a header whose counts do not match the data, non-numeric tokens, non-finite coordinates,
/// zero or non-finite normals, and missing normals when `require_normals` is set; Operation_cancelled when
/// `options.callback` stops it. Memory is only reserved for what the file's size can actually hold,
/// whatever a header claims.
Oriented_point_cloud read_point_cloud(const std::string& path, const Read_options& options = {},
                                      Read_report* report = nullptr);

/// \ingroup PkgPmorphIO
/// Estimates normals of `cloud` with a jet fit over each point and its `k` nearest neighbours (CGAL's
/// Monge_via_jet_fitting, degree 2, as CGAL::jet_estimate_normals) and orients them along a minimum
/// spanning tree of the k-nearest-neighbour graph (Hoppe et al. 1992, as CGAL::mst_orient_normals: weights
/// 1 - |n_i . n_j|, from the highest point, whose normal points to +z). Returns how many normals the tree
/// could not reach (they keep the jet fit's sign). Throws Input_error when the cloud has fewer than 3
/// points, Operation_cancelled when `callback` stops the work (polled every few ms in every stage; the
/// cloud's normals are then unchanged).
std::size_t estimate_and_orient_normals(Oriented_point_cloud& cloud, unsigned int k = 18,
                                        const Progress_callback& callback = {});

}  // namespace pmorph

#endif  // PMORPH_IO_READ_POINT_CLOUD_H
