#include "io_options.h"

#include <chrono>

namespace pmorph::cli {

void add_input_options(CLI::App& sub, Input_options& options) {
  sub.add_option("--sample-spacing", options.sample_spacing,
                 "Mesh inputs (.off .obj .stl): spacing of the surface samples, absolute or % of the "
                 "bounding-box diagonal (default 0.5%)");
  sub.add_option("--sample-method", options.sample_method,
                 "Mesh inputs: poisson (Poisson disk by sample elimination) or stratified (one jittered sample per "
                 "equal-area stratum: as many samples, much faster and parallel, larger gaps; doc/io.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"poisson", "stratified"}));
  sub.add_option("--sample-sharp-edges", options.sample_sharp_edges,
                 "Mesh inputs: also sample the edges whose faces' normals differ by more than this angle (degrees), "
                 "at the spacing, and their end vertices (0: not; doc/io.md, \"Sharp edges\")")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  sub.add_flag("--require-normals", options.require_normals,
               "Fail when the input has no normals instead of estimating them");
}

void add_output_options(CLI::App& sub, Output_options& options) {
  sub.add_flag("--ascii", options.ascii, "Write ASCII PLY instead of binary little-endian");
}

void check_output_path(const std::string& path) {
  if (!is_writable_point_format(path))
    throw Usage_error("output '" + path + "': unknown extension (expected .ply, .xyz or .pwn)");
}

Oriented_point_cloud load_points(Context& ctx, const std::string& path, const Input_options& options,
                                 const std::string& key) {
  Read_options read;
  if (!options.sample_spacing.empty()) {
    Size_value spacing = parse_size(options.sample_spacing, "--sample-spacing");
    if (spacing.percent)
      read.sample_spacing_fraction = spacing.value / 100.0;
    else
      read.sample_spacing = spacing.value;
  }
  read.sample_method = options.sample_method == "stratified" ? Mesh_sampling_method::stratified
                                                              : Mesh_sampling_method::sample_elimination;
  read.sample_sharp_edge_angle = options.sample_sharp_edges;
  read.require_normals = options.require_normals;
  read.estimate_normals = options.estimate_normals;
  read.max_points = options.max_points;
  read.seed = ctx.seed;
  read.callback = ctx.progress("reading");
  Read_report report;
  auto start = std::chrono::steady_clock::now();
  Oriented_point_cloud cloud = read_point_cloud(path, read, &report);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (report.normals_estimated)
    ctx.warn(path + " has no normals: estimated them (jet fit, " + std::to_string(read.normal_neighbors) +
             " neighbours) and oriented them (MST); results depend on that orientation" +
             (report.normals_unoriented ? " (" + std::to_string(report.normals_unoriented) + " could not be oriented)"
                                        : std::string()));
  if (report.sampled_from_mesh)
    ctx.info("sampled " + std::to_string(cloud.size()) + " points on the " + std::to_string(report.mesh_triangles) +
             " triangles of " + path + " (spacing " + std::to_string(report.sample_spacing) + ")");

  nlohmann::json& j = ctx.report[key];
  j["path"] = path;
  j["format"] = report.format;
  j["points"] = cloud.size();
  j["normals"] = report.sampled_from_mesh   ? "mesh faces"
                 : report.normals_estimated ? "estimated"
                 : report.normals_in_file   ? "file"
                                            : "none";
  if (report.normals_estimated) j["normals_unoriented"] = report.normals_unoriented;
  if (report.sampled_from_mesh)
    j["mesh"] = {{"vertices", report.mesh_vertices},
                 {"triangles", report.mesh_triangles},
                 {"surface_area", report.surface_area},
                 {"sample_spacing", report.sample_spacing},
                 {"sample_method", options.sample_method},
                 {"sample_sharp_edges", options.sample_sharp_edges},
                 {"sharp_edge_samples", report.sharp_edge_samples}};
  j["seconds"] = seconds;
  return cloud;
}

void save_points(Context& ctx, const std::string& path, const Oriented_point_cloud& cloud, bool ascii,
                 const std::string& key) {
  check_output_path(path);
  Write_options write;
  write.ascii = ascii;
  auto start = std::chrono::steady_clock::now();
  write_point_cloud(path, cloud, write);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json& j = ctx.report[key];
  j["path"] = path;
  j["points"] = cloud.size();
  j["normals"] = cloud.has_normals();
  j["seconds"] = seconds;
  ctx.info("wrote " + std::to_string(cloud.size()) + " points to " + path);
}

}  // namespace pmorph::cli
