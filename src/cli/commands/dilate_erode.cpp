// `pmorph dilate|erode IN -o OUT --se SE --size S [--spacing H] [--surface KIND]`: a sampling of the
// dilation / erosion of a point cloud by a structuring element (one call to sample_morphology).
#include "cli.h"
#include "io_options.h"
#include "morphology_options.h"

#include <pmorph/mean_spacing.h>
#include <pmorph/morphology/morphology_sampling.h>

#include <chrono>
#include <memory>

namespace pmorph::cli {
namespace {

Command make_command(Morphology_side side) {
  const std::string name = side == Morphology_side::dilation ? "dilate" : "erode";
  return {name,
          side == Morphology_side::dilation ? "Dilate a point cloud by a structuring element (sampled result)"
                                            : "Erode a point cloud by a structuring element (sampled result)",
          [side, name](CLI::App& sub, Context&) {
            auto o = std::make_shared<Morphology_options>();
            add_morphology_options(sub, *o,
                                   "Output spacing, absolute or %; default: half the input's mean spacing, at most s/2");
            add_element_options(sub, *o);
            return std::function<int(Context&)>([o, side, name](Context& ctx) {
              check_output_path(o->output);
              const Size_value size = parse_size(o->size, "--size");
              const Surface_kind kind = surface_kind_from_string(o->surface, "--surface");
              o->in.max_points = o->max_points;
              Oriented_point_cloud cloud = load_points(ctx, o->input, o->in);
              if (!cloud.has_normals()) throw Input_error(o->input + ": the points have no normals");
              const double diagonal = bbox_diagonal(cloud);
              const double s = size.resolve(diagonal);
              Pss_parameters pss;
              if (!o->pss_scale.empty()) pss.scale = parse_size(o->pss_scale, "--pss-scale").resolve(diagonal);
              Morphology_sampling_parameters parameters;
              const double mean_spacing = estimate_mean_spacing(cloud);
              parameters.spacing = o->spacing.empty() ? std::min(mean_spacing / 2, s / 2)
                                                      : parse_size(o->spacing, "--spacing").resolve(diagonal);
              parameters.max_points = o->max_points;
              parameters.random_seed = ctx.seed;
              parameters.parallel = ctx.threads != 1;
              parameters.callback = ctx.progress(name);

              const Any_structuring_element element = load_structuring_element(ctx, o->element, s, o->in, "--se");

              const auto start = std::chrono::steady_clock::now();
              pss.callback = ctx.progress("surface");
              const auto surface = make_point_set_surface(kind, cloud, pss);
              Oriented_point_cloud result;
              const Morphology_report report = sample_morphology(*surface, element, side, parameters, result);
              const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
              ctx.report["morphology"] = {{"operation", name},
                                          {"element", name_of(element)},
                                          {"size", s},
                                          {"size_given", size.str()},
                                          {"spacing", report.spacing},
                                          {"surface", to_string(kind)},
                                          {"pss_support", surface->support()},
                                          {"status", to_string(report.status)},
                                          {"message", report.message},
                                          {"points", report.number_of_points},
                                          {"projections", report.number_of_projections},
                                          {"projections_per_second", report.projections_per_second},
                                          {"projection_seconds", report.projection_seconds},
                                          {"setup_seconds", report.setup_seconds},
                                          {"selection_seconds", report.selection_seconds},
                                          {"starting_points", report.number_of_candidates},
                                          {"not_converged", report.not_converged},
                                          {"wrong_side", report.wrong_side},
                                          {"growing_rounds", report.rounds},
                                          {"seconds", seconds}};
              if (report.status == Morphology_status::cancelled) {
                ctx.warn(name + ": interrupted, nothing written");
                return 130;
              }
              if (report.status == Morphology_status::empty_result) ctx.warn(name + ": " + report.message);
              ctx.info(name + ": " + std::to_string(report.number_of_points) + " points, " +
                       std::to_string(report.number_of_projections) + " morphological projections (" +
                       std::to_string(std::lround(report.projections_per_second)) + "/s)");
              save_points(ctx, o->output, result, o->out.ascii);
              return 0;
            });
          }};
}

const bool registered_dilate = register_command(make_command(Morphology_side::dilation));
const bool registered_erode = register_command(make_command(Morphology_side::erosion));

}  // namespace
}  // namespace pmorph::cli
