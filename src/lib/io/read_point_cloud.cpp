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
  // Progress: loading the bytes, then parsing them, then (when the file has no normals) their estimation,
  // which takes most of the time when it happens.
  const bool may_estimate = options.estimate_normals && !options.require_normals;
  const double read_end = may_estimate ? 0.25 : 1.0;
  auto part = [&](double begin, double end) -> Progress_callback {
    if (!options.callback) return {};
    return [&options, begin, end](double f) { return options.callback(begin + (end - begin) * f); };
  };
  Oriented_point_cloud cloud;
  if (ext == ".ply") {
    io_internal::Ply_data ply = io_internal::parse_ply(path, io_internal::read_file(path, part(0, 0.3 * read_end)),
                                                       false, part(0.3 * read_end, read_end));
    cloud = std::move(ply.cloud);
    r.format = "ply " + ply.format;
    r.normals_in_file = ply.has_normals;
  } else if (ext == ".xyz" || ext == ".pwn") {
    cloud = io_internal::parse_xyz(path, io_internal::read_file(path, part(0, 0.3 * read_end)), r.normals_in_file,
                                   part(0.3 * read_end, read_end));
    r.format = ext.substr(1);
  } else if (ext == ".off" || ext == ".obj" || ext == ".stl") {
    // Progress: the mesh 0-20 %, its sampling 20-100 %.
    Triangle_soup soup = read_triangle_soup(path, part(0, 0.2));
    Mesh_sampling_options sampling;
    sampling.spacing = options.sample_spacing;
    sampling.spacing_fraction = options.sample_spacing_fraction;
    sampling.method = options.sample_method;
    sampling.sharp_edge_angle = options.sample_sharp_edge_angle;
    sampling.seed = options.seed;
    sampling.max_points = options.max_points;
    sampling.callback = part(0.2, 1.0);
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
    r.sharp_edge_samples = sampled.sharp_edge_samples;
  } else {
    fail(path, "unknown point-cloud extension '" + ext + "' (expected .ply, .xyz, .pwn, .off, .obj or .stl)");
  }
  if (!cloud.has_normals()) {
    if (options.require_normals) fail(path, "the file has no normals (nx ny nz) and normals are required");
    if (options.estimate_normals) {
      try {
        r.normals_unoriented = estimate_and_orient_normals(cloud, options.normal_neighbors, part(read_end, 1.0));
      } catch (const Input_error& e) {
        fail(path, e.what());
      } catch (const Operation_cancelled&) {
        throw Operation_cancelled(path + ": normal estimation cancelled");
      }
      r.normals_estimated = true;
    }
  }
  // Sampling and normal estimation report their own end; a point file read as it is ends here.
  if (!r.sampled_from_mesh && !r.normals_estimated) io_internal::report_progress(options.callback, 1.0, path);
  r.points = cloud.size();
  return cloud;
}

}  // namespace pmorph
