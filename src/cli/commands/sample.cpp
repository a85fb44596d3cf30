// `pmorph sample MESH -o OUT [--spacing H] [--sampling poisson|stratified] [--sharp-edges DEG]`: a Poisson-disk
// (or stratified) sampling of a mesh's surface with face normals, optionally with its sharp edges.
#include "cli.h"
#include "io_options.h"

#include <pmorph/io/read_triangle_mesh.h>
#include <pmorph/sampling/mesh_sampling.h>

#include <chrono>

namespace pmorph::cli {
namespace {

struct Sample_options {
  std::string input, output, spacing = "0.5%";
  std::string sampling = "poisson";
  double oversampling = 5;
  double sharp_edges = 0;
  std::size_t max_points = Mesh_sampling_options().max_points;
  Output_options out;
};

const bool registered = register_command(
    {"sample", "Sample a mesh's surface (Poisson disk, exact face normals) into a point cloud",
     [](CLI::App& sub, Context&) {
       auto options = std::make_shared<Sample_options>();
       sub.add_option("mesh", options->input, "Triangle mesh (.off .obj .stl, or .ply with faces)")->required();
       sub.add_option("-o,--output", options->output, "Output point cloud (.ply .xyz .pwn)")->required();
       sub.add_option("--spacing", options->spacing,
                      "Distance between neighbouring samples, absolute or % of the bounding-box diagonal")
           ->capture_default_str();
       sub.add_option("--sampling", options->sampling,
                      "poisson: Poisson disk by sample elimination; stratified: one jittered sample per equal-area "
                      "stratum, as many samples, much faster and parallel, larger gaps (doc/io.md)")
           ->capture_default_str()
           ->check(CLI::IsMember({"poisson", "stratified"}));
       sub.add_option("--oversampling", options->oversampling,
                      "Candidates per sample before the elimination (more: more uniform, slower)")
           ->capture_default_str()
           ->check(CLI::Range(1.0, 100.0));
       sub.add_option("--sharp-edges", options->sharp_edges,
                      "Also sample the edges whose faces' normals differ by more than this angle (degrees), at the "
                      "spacing, and their end vertices (0: not; doc/io.md, \"Sharp edges\")")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 180.0));
       sub.add_option("--max-points", options->max_points,
                      "Memory budget: refuse, before any work, a spacing that would give more samples than this")
           ->capture_default_str()
           ->check(CLI::PositiveNumber);
       add_output_options(sub, options->out);
       return std::function<int(Context&)>([options](Context& ctx) {
         check_output_path(options->output);
         Size_value spacing = parse_size(options->spacing, "--spacing");
         auto start = std::chrono::steady_clock::now();
         Triangle_soup soup = read_triangle_soup(options->input);
         Mesh_sampling_options sampling;
         if (spacing.percent)
           sampling.spacing_fraction = spacing.value / 100.0;
         else
           sampling.spacing = spacing.value;
         sampling.method = options->sampling == "stratified" ? Mesh_sampling_method::stratified
                                                             : Mesh_sampling_method::sample_elimination;
         sampling.oversampling = options->oversampling;
         sampling.sharp_edge_angle = options->sharp_edges;
         sampling.max_points = options->max_points;
         sampling.seed = ctx.seed;
         sampling.callback = ctx.progress("sampling");
         Mesh_sampling_report report;
         Oriented_point_cloud cloud = sample_triangle_soup(soup, sampling, &report);
         double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
         ctx.report["input"] = {{"path", options->input},
                                {"vertices", soup.vertices.size()},
                                {"triangles", soup.triangles.size()},
                                {"degenerate_triangles", report.degenerate_triangles},
                                {"surface_area", report.surface_area}};
         ctx.report["parameters"] = {{"spacing", report.spacing},
                                     {"spacing_given", spacing.str()},
                                     {"sampling", options->sampling},
                                     {"oversampling", options->oversampling},
                                     {"sharp_edges", options->sharp_edges},
                                     {"max_points", options->max_points},
                                     {"seed", ctx.seed}};
         ctx.report["candidates"] = report.candidates;
         ctx.report["sharp_edge_samples"] = report.sharp_edge_samples;
         ctx.report["sampling_seconds"] = seconds;
         save_points(ctx, options->output, cloud, options->out.ascii);
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
