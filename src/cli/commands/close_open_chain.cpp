// `pmorph close|open IN -o OUT --se SE --size S [--spacing H]` and
// `pmorph chain IN -o OUT --steps "dilate:sphere:1%,erode:cube:0.5%,close:sphere:2%"`: sequences of
// morphological operators with the morphological sampler between steps (one call to
// apply_morphology_sequence).
#include "cli.h"
#include "io_options.h"
#include "morphology_options.h"

#include <pmorph/morphology/morphology_sequence.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace pmorph::cli {
namespace {

constexpr const char* spacing_help =
    "Spacing σ_p of the morphological sampler between steps, absolute or %; default: min(σ, s) / 2 "
    "(σ the input's PSS support, s the smallest element)";

struct Sequence_options : Morphology_options {
  std::string steps;
  bool no_features = false;
};

void add_sequence_options(CLI::App& sub, Sequence_options& o) {
  add_morphology_options(sub, o, spacing_help);
  sub.add_flag("--no-features", o.no_features,
               "Morphological sampler without its crease lines (blue noise only; the comparison of the paper's Fig. 13)");
}

int run(Context& ctx, const Sequence_options& o, const std::string& name, Morphology_sequence_parameters parameters,
        const std::function<Morphology_sequence(const Oriented_point_cloud&, double)>& make_sequence) {
  check_output_path(o.output);
  parameters.surface = surface_kind_from_string(o.surface, "--surface");
  Input_options in = o.in;
  in.max_points = o.max_points;
  const Oriented_point_cloud cloud = load_points(ctx, o.input, in);
  if (!cloud.has_normals()) throw Input_error(o.input + ": the points have no normals");
  const double diagonal = bbox_diagonal(cloud);
  const Morphology_sequence sequence = make_sequence(cloud, diagonal);
  if (!o.pss_scale.empty()) parameters.pss_scale = parse_size(o.pss_scale, "--pss-scale").resolve(diagonal);
  if (!o.spacing.empty()) parameters.spacing = parse_size(o.spacing, "--spacing").resolve(diagonal);
  parameters.detect_features = !o.no_features;
  parameters.max_points = o.max_points;
  parameters.random_seed = ctx.seed;
  parameters.parallel = ctx.threads != 1;
  parameters.callback = ctx.progress(name);

  Morphological_samples result;
  const Morphology_sequence_report report = apply_morphology_sequence(cloud, sequence, parameters, result);
  nlohmann::json steps = nlohmann::json::array();
  for (const Morphology_step_report& s : report.steps)
    steps.push_back({{"operation", to_string(s.side)},
                     {"element", s.element},
                     {"size", s.scale},
                     {"input_points", s.input_points},
                     {"pss_support", s.pss_support},
                     {"status", to_string(s.morphology.status)},
                     {"dense_points", s.morphology.number_of_points},
                     {"dense_spacing", s.morphology.spacing},
                     {"projections", s.morphology.number_of_projections},
                     {"resampled_points", s.resampled_points},
                     {"feature_points", s.feature_points},
                     {"morphology_seconds", s.morphology_seconds},
                     {"sampler_seconds", s.sampler_seconds}});
  ctx.report["sequence"] = {{"operation", name},
                            {"spacing", report.spacing},
                            {"surface", to_string(parameters.surface)},
                            {"status", to_string(report.status)},
                            {"message", report.message},
                            {"points", result.size()},
                            {"seconds", report.seconds},
                            {"steps", steps}};
  if (report.status == Morphology_status::cancelled) {
    ctx.warn(name + ": interrupted, nothing written");
    return 130;
  }
  if (report.status == Morphology_status::empty_result) ctx.warn(name + ": " + report.message);
  std::ostringstream line;
  line << name << ": " << result.size() << " points, " << report.steps.size() << " steps, spacing "
       << report.spacing << ", " << report.seconds << " s";
  ctx.info(line.str());
  save_points(ctx, o.output, result.cloud, o.out.ascii);
  return 0;
}

Command make_command(Morphology_operation operation) {
  const std::string name = to_string(operation);
  return {name,
          operation == Morphology_operation::closing
              ? "Close a point cloud by a structuring element (dilation, morphological sampler, erosion)"
              : "Open a point cloud by a structuring element (erosion, morphological sampler, dilation)",
          [operation, name](CLI::App& sub, Context&) {
            auto o = std::make_shared<Sequence_options>();
            add_sequence_options(sub, *o);
            add_element_options(sub, *o);
            return std::function<int(Context&)>([o, operation, name](Context& ctx) {
              const Size_value size = parse_size(o->size, "--size");
              return run(ctx, *o, name, {}, [&](const Oriented_point_cloud&, double diagonal) {
                const double s = size.resolve(diagonal);
                return Morphology_sequence{{operation, load_structuring_element(ctx, o->element, s, o->in, "--se")}};
              });
            });
          }};
}

Command make_chain_command() {
  return {"chain", "Apply a chain of dilations, erosions, closings and openings, resampling between steps",
          [](CLI::App& sub, Context&) {
            auto o = std::make_shared<Sequence_options>();
            add_sequence_options(sub, *o);
            sub.add_option("--steps", o->steps,
                           "Comma-separated OP:ELEMENT:SIZE, OP one of dilate, erode, close, open, SIZE absolute "
                           "or % of the input's diagonal, e.g. \"close:sphere:2%,open:cube:1%\"")
                ->required();
            return std::function<int(Context&)>([o](Context& ctx) {
              return run(ctx, *o, "chain", {}, [&](const Oriented_point_cloud&, double diagonal) {
                return parse_steps(o->steps, diagonal, [&](const std::string& spec, double s) {
                  return load_structuring_element(ctx, spec, s, o->in, "--steps");
                });
              });
            });
          }};
}

const bool registered_close = register_command(make_command(Morphology_operation::closing));
const bool registered_open = register_command(make_command(Morphology_operation::opening));
const bool registered_chain = register_command(make_chain_command());

}  // namespace
}  // namespace pmorph::cli
