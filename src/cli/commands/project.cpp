// `pmorph project IN -o OUT --surface spss|apss|rimls|imls [--scale S]`: projects every point of a cloud
// onto the point set surface of that cloud (the PSS smoothing of MeshLab's MLS filters).
#include "cli.h"
#include "io_options.h"

#include <pmorph/mean_spacing.h>
#include <pmorph/pss/project_points.h>

#include <chrono>
#include <iterator>
#include <memory>

namespace pmorph::cli {
namespace {

struct Project_options {
  std::string input, output, surface = "apss", scale;
  double radius_factor = 0;
  int radius_neighbors = 16;
  int max_iterations = 16;
  double beta = 1, sigma_n = 0.8, sigma_r = 0.5;
  bool keep_failed = false;
  Input_options in;
  Output_options out;
};

const bool registered = register_command(
    {"project", "Project every point onto the point set surface of the cloud (SPSS, APSS, RiMLS or IMLS smoothing)",
     [](CLI::App& sub, Context&) {
       auto o = std::make_shared<Project_options>();
       sub.add_option("input", o->input, "Oriented point cloud, or a mesh (sampled)")->required();
       sub.add_option("-o,--output", o->output, "Output point cloud (.ply .xyz .pwn)")->required();
       sub.add_option("--surface", o->surface, "Point set surface model")
           ->check(CLI::IsMember({"spss", "apss", "rimls", "imls"}))
           ->capture_default_str();
       sub.add_option("--scale", o->scale,
                      "Kernel support, absolute or % of the bounding-box diagonal (default: 3 x mean spacing)");
       sub.add_option("--radius-factor", o->radius_factor,
                      "Per-point supports instead: factor x distance to the k-th neighbour (see --radius-neighbors)")
           ->check(CLI::PositiveNumber);
       sub.add_option("--radius-neighbors", o->radius_neighbors, "k for --radius-factor")
           ->capture_default_str()
           ->check(CLI::Range(1, 1000));
       sub.add_option("--iterations", o->max_iterations, "Maximum fits per projection")
           ->capture_default_str()
           ->check(CLI::Range(1, 1000));
       sub.add_option("--beta", o->beta, "APSS spherical parameter (0: plane, 1: sphere)")
           ->capture_default_str()
           ->check(CLI::Range(0.0, 1.0));
       sub.add_option("--sigma-n", o->sigma_n, "RiMLS normal residual")->capture_default_str()->check(CLI::PositiveNumber);
       sub.add_option("--sigma-r", o->sigma_r, "RiMLS spatial residual, relative to the support")
           ->capture_default_str()
           ->check(CLI::PositiveNumber);
       sub.add_flag("--keep-failed", o->keep_failed,
                    "Keep the points whose projection did not converge (at their last iterate); default: drop them");
       add_input_options(sub, o->in);
       add_output_options(sub, o->out);
       return std::function<int(Context&)>([o](Context& ctx) {
         check_output_path(o->output);
         if (!o->scale.empty() && o->radius_factor > 0)
           throw Usage_error("--scale and --radius-factor are exclusive");
         const Size_value scale = o->scale.empty() ? Size_value{} : parse_size(o->scale, "--scale");
         Input_options in = o->in;
         in.estimate_normals = true;
         const Oriented_point_cloud cloud = load_points(ctx, o->input, in);
         if (cloud.empty()) throw Input_error(o->input + ": no points");

         Pss_parameters prm;
         prm.per_point_radii = o->radius_factor > 0;
         prm.scale = prm.per_point_radii ? o->radius_factor : scale.resolve(bbox_diagonal(cloud));
         prm.radius_neighbors = o->radius_neighbors;
         prm.max_iterations = o->max_iterations;
         prm.apss_beta = o->beta;
         prm.rimls_sigma_n = o->sigma_n;
         prm.rimls_sigma_r = o->sigma_r;
         const Surface_kind kind = surface_kind_from_string(o->surface, "--surface");

         const auto start = std::chrono::steady_clock::now();
         prm.callback = ctx.progress("surface");
         const auto surface = make_point_set_surface(kind, cloud, prm);
         std::vector<Surface_projection> projected;
         projected.reserve(cloud.size());
         if (!project_points<CGAL::Parallel_if_available_tag>(cloud.points, *surface, std::back_inserter(projected),
                                                             CGAL::parameters::callback(ctx.progress("projecting"))))
           throw Operation_cancelled("projection cancelled");
         const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

         Oriented_point_cloud result;
         result.reserve(cloud.size());
         std::size_t counts[4] = {0, 0, 0, 0};
         for (const Surface_projection& p : projected) {
           ++counts[int(p.status)];
           if (p.status == Projection_status::converged ||
               (o->keep_failed && p.status != Projection_status::too_far))
             result.push_back(p.point, p.normal);
         }
         const std::size_t failed = cloud.size() - counts[0];
         if (failed > 0)
           ctx.warn(std::to_string(failed) + " of " + std::to_string(cloud.size()) + " projections did not converge" +
                    (o->keep_failed ? " (kept at their last iterate)" : " (dropped; --keep-failed keeps them)"));
         ctx.report["parameters"] = {{"surface", to_string(kind)},
                                     {"scale", surface->parameters().scale},
                                     {"support", surface->support()},
                                     {"per_point_radii", prm.per_point_radii},
                                     {"radius_neighbors", prm.radius_neighbors},
                                     {"max_iterations", prm.max_iterations},
                                     {"tolerance", prm.tolerance},
                                     {"apss_beta", prm.apss_beta},
                                     {"rimls_sigma_n", prm.rimls_sigma_n},
                                     {"rimls_sigma_r", prm.rimls_sigma_r}};
         ctx.report["projections"] = {{"converged", counts[0]},
                                      {"too_far", counts[1]},
                                      {"not_converged", counts[2]},
                                      {"unstable", counts[3]},
                                      {"seconds", seconds},
                                      {"per_second", double(cloud.size()) / seconds}};
         save_points(ctx, o->output, result, o->out.ascii);
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
