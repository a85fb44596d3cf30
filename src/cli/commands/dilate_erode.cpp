// `pmorph dilate|erode IN -o OUT --se SE --size S [--size-ramp AXIS:SIZE] [--spacing H] [--surface KIND]`: a
// sampling of the dilation / erosion of a point cloud by a structuring element (one call to sample_morphology),
// of constant scale or of a scale varying linearly along an axis (make_varying_scale_element).
#include "cli.h"
#include "io_options.h"
#include "morphology_options.h"

#include <pmorph/mean_spacing.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/structuring_element/varying_scale.h>

#include <chrono>
#include <memory>
#include <optional>
#include <type_traits>
#include <variant>

namespace pmorph::cli {
namespace {

struct Size_ramp {
  Linear_scale_ramp ramp;
  int axis = 0;
};

// --size-ramp AXIS:SIZE: the scale goes from `s` (--size) at the low end of the input's bounding box along
// AXIS to SIZE at its high end, constant on the planes orthogonal to AXIS.
Size_ramp parse_size_ramp(const std::string& text, double s, const Oriented_point_cloud& cloud, double diagonal) {
  const std::size_t colon = text.find(':');
  const std::string axis = colon == std::string::npos ? std::string() : text.substr(0, colon);
  if (axis != "x" && axis != "y" && axis != "z")
    throw Usage_error("--size-ramp: expected AXIS:SIZE with AXIS x, y or z and SIZE absolute or % (e.g. x:3%), got '" +
                      text + "'");
  Size_ramp r;
  r.axis = axis[0] - 'x';
  Vector3 lo = cloud.points.front(), hi = lo;
  for (const Vector3& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(hi[r.axis] > lo[r.axis]))
    throw Parameter_error("--size-ramp: the input is flat along " + axis + ": no ramp along that axis");
  r.ramp.from = r.ramp.to = (lo + hi) / 2;
  r.ramp.from[r.axis] = lo[r.axis];
  r.ramp.to[r.axis] = hi[r.axis];
  r.ramp.scale_from = s;
  r.ramp.scale_to = parse_size(text.substr(colon + 1), "--size-ramp").resolve(diagonal);
  return r;
}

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
            auto ramp_text = std::make_shared<std::string>();
            sub.add_option("--size-ramp", *ramp_text,
                           "Element of varying scale: from --size at the low end of the input's bounding box "
                           "along AXIS (x, y or z) to SIZE (absolute or %) at its high end, e.g. x:3% "
                           "(sphere, cube, octahedron, lp:P)");
            return std::function<int(Context&)>([o, ramp_text, side, name](Context& ctx) {
              check_output_path(o->output);
              if (!ramp_text->empty() && o->element.rfind("points:", 0) == 0)
                throw Usage_error("--size-ramp: only for the analytic elements (sphere, cube, octahedron, lp:P)");
              const Size_value size = parse_size(o->size, "--size");
              const Surface_kind kind = surface_kind_from_string(o->surface, "--surface");
              o->in.max_points = o->max_points;
              Oriented_point_cloud cloud = load_points(ctx, o->input, o->in);
              if (!cloud.has_normals()) throw Input_error(o->input + ": the points have no normals");
              const double diagonal = bbox_diagonal(cloud);
              const double s = size.resolve(diagonal);
              std::optional<Size_ramp> ramp;
              if (!ramp_text->empty()) ramp = parse_size_ramp(*ramp_text, s, cloud, diagonal);
              const double smallest = ramp ? ramp->ramp.min_scale() : s;
              Pss_parameters pss;
              if (!o->pss_scale.empty()) pss.scale = parse_size(o->pss_scale, "--pss-scale").resolve(diagonal);
              Morphology_sampling_parameters parameters;
              const double mean_spacing = estimate_mean_spacing(cloud);
              parameters.spacing = o->spacing.empty() ? std::min(mean_spacing / 2, smallest / 2)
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
              const Morphology_report report =
                  !ramp ? sample_morphology(*surface, element, side, parameters, result)
                        : std::visit(
                              [&](const auto& e) -> Morphology_report {
                                using E = std::decay_t<decltype(e)>;
                                if constexpr (std::is_same_v<E, Point_sampled_element>)
                                  throw Usage_error("--size-ramp: not for a point-sampled element");
                                else
                                  return sample_morphology(*surface, make_varying_scale_element(e, ramp->ramp), side,
                                                           parameters, result);
                              },
                              element);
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
              if (ramp)
                ctx.report["morphology"]["size_ramp"] = {{"given", *ramp_text},
                                                         {"axis", std::string(1, char('x' + ramp->axis))},
                                                         {"from_coordinate", ramp->ramp.from[ramp->axis]},
                                                         {"to_coordinate", ramp->ramp.to[ramp->axis]},
                                                         {"size_from", ramp->ramp.scale_from},
                                                         {"size_to", ramp->ramp.scale_to}};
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
