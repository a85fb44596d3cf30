// read_point_cloud(): format dispatch, the XYZ/PWN reader, and what to do about missing normals.
#include <pmorph/io/read_point_cloud.h>
#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/sampling/mesh_sampling.h>

#include "io_util.h"

namespace pmorph {

using io_internal::fail;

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
    cloud = io_internal::parse_xyz(path, io_internal::read_file(path), r.normals_in_file);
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
