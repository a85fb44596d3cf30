// read_point_cloud(): format dispatch, the XYZ/PWN reader, and what to do about missing normals.
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "io_util.h"

namespace pmorph {

namespace {
using io_internal::fail;
using io_internal::quoted;

Oriented_point_cloud read_xyz(const std::string& path, const std::string& text, bool& has_normals) {
  io_internal::Tokenizer tokens(text, 0, 1, false);
  Oriented_point_cloud cloud;
  // A point line needs at least 6 bytes: reserve no more than the file can hold.
  cloud.points.reserve(text.size() / 6);
  int columns = 0;  // 3 or 6, fixed by the first point line
  double v[7];
  do {
    if (!tokens.skip_blank_lines()) break;
    std::string_view token;
    int n = 0;
    while (tokens.next_on_line(token)) {
      if (n == 0 && token.front() == '#') break;
      if (n == 7) break;
      if (!io_internal::parse_double(token, v[n]))
        fail(path, "line " + std::to_string(tokens.line()) + ": not a number: " + quoted(token));
      ++n;
    }
    if (n == 0) continue;  // comment
    const std::string at = "line " + std::to_string(tokens.line()) + ": ";
    if (columns == 0) {
      if (n != 3 && n != 6) fail(path, at + "expected 'x y z' or 'x y z nx ny nz', found " + std::to_string(n) + " values");
      columns = n;
      if (columns == 6) cloud.normals.reserve(cloud.points.capacity());
    } else if (n != columns) {
      fail(path, at + "expected " + std::to_string(columns) + " values like the first point line, found " +
                     (n == 7 ? std::string("more") : std::to_string(n)));
    }
    Vector3 p(v[0], v[1], v[2]);
    if (!io_internal::is_finite(p)) fail(path, at + "non-finite coordinate");
    cloud.points.push_back(p);
    if (columns == 6) cloud.normals.push_back(io_internal::checked_normal(path, "line " + std::to_string(tokens.line()), Vector3(v[3], v[4], v[5])));
  } while (tokens.next_line());
  if (cloud.points.empty()) fail(path, text.empty() ? "empty file" : "no point in the file");
  cloud.points.shrink_to_fit();
  cloud.normals.shrink_to_fit();
  has_normals = columns == 6;
  return cloud;
}

}  // namespace

Oriented_point_cloud read_point_cloud(const std::string& path, const Read_options& options, Read_report* report) {
  Read_report local;
  Read_report& r = report ? *report : local;
  r = Read_report{};
  const std::string ext = io_internal::extension(path);
  Oriented_point_cloud cloud;
  if (ext == ".ply") {
    io_internal::Ply_data ply = io_internal::parse_ply(path, io_internal::read_file(path), false);
    cloud = std::move(ply.cloud);
    r.format = "ply " + ply.format;
    r.normals_in_file = ply.has_normals;
  } else if (ext == ".xyz" || ext == ".pwn") {
    cloud = read_xyz(path, io_internal::read_file(path), r.normals_in_file);
    r.format = ext.substr(1);
  } else if (ext == ".off" || ext == ".obj" || ext == ".stl") {
    Triangle_soup soup = read_triangle_soup(path);
    Mesh_sampling_options sampling;
    sampling.spacing = options.sample_spacing;
    sampling.spacing_fraction = options.sample_spacing_fraction;
    sampling.seed = options.seed;
    sampling.max_points = options.max_points;
    sampling.callback = options.callback;
    Mesh_sampling_report sampled;
    try {
      cloud = sample_triangle_soup(soup, sampling, &sampled);
    } catch (const Input_error& e) {
      fail(path, e.what());
    }
    r.format = ext.substr(1);
    r.sampled_from_mesh = true;
    r.normals_in_file = true;  // exact face normals
    r.mesh_vertices = soup.vertices.size();
    r.mesh_triangles = soup.triangles.size();
    r.sample_spacing = sampled.spacing;
    r.surface_area = sampled.surface_area;
  } else {
    fail(path, "unknown point-cloud extension '" + ext + "' (expected .ply, .xyz, .pwn, .off, .obj or .stl)");
  }
  if (!cloud.has_normals()) {
    if (options.require_normals) fail(path, "the file has no normals (nx ny nz) and normals are required");
    if (options.estimate_normals) {
      try {
        r.normals_unoriented = estimate_and_orient_normals(cloud, options.normal_neighbors, options.callback);
      } catch (const Input_error& e) {
        fail(path, e.what());
      }
      r.normals_estimated = true;
    }
  }
  r.points = cloud.size();
  return cloud;
}

}  // namespace pmorph
