// `pmorph demo [--output-dir DIR]`: the README's first run. Samples the built-in bracket, dilates it by a
// ball (which closes the bracket's narrow slot and rounds every edge) and erodes it by a cube, writes the
// three clouds as PLY and a side-by-side PNG picture, and says where they are. No input file needed.
#include "cli.h"
#include "io_options.h"

#include <pmorph/mean_spacing.h>
#include <pmorph/morphology/morphology_sampling.h>
#include <pmorph/render/camera.h>
#include <pmorph/render/image.h>
#include <pmorph/render/render_points.h>
#include <pmorph/sampling/mesh_sampling.h>
#include <pmorph/sampling/voxel_shape.h>

#include <chrono>
#include <filesystem>
#include <memory>

namespace pmorph::cli {
namespace {

struct Demo_options {
  std::string output_dir = "out";
  int resolution = 480;
};

// Side-by-side panels, all seen by the same camera so the sizes compare.
Image side_by_side(const std::vector<Image>& panels) {
  Image out(int(panels.size()) * panels.front().width, panels.front().height);
  for (std::size_t p = 0; p < panels.size(); ++p)
    for (int y = 0; y < out.height; ++y)
      for (int x = 0; x < panels[p].width; ++x) out.at(int(p) * panels[p].width + x, y) = panels[p].at(x, y);
  return out;
}

Oriented_point_cloud run(Context& ctx, const Point_set_surface& surface, const Any_structuring_element& element,
                         Morphology_side side, double spacing, const std::string& label) {
  Morphology_sampling_parameters parameters;
  parameters.spacing = spacing;
  parameters.random_seed = ctx.seed;
  parameters.parallel = ctx.threads != 1;
  parameters.callback = ctx.progress(label);
  Oriented_point_cloud result;
  const Morphology_report report = sample_morphology(surface, element, side, parameters, result);
  if (report.status == Morphology_status::cancelled) throw Operation_cancelled("demo: " + label + " cancelled");
  ctx.report[label] = {{"points", report.number_of_points},
                       {"projections", report.number_of_projections},
                       {"projections_per_second", report.projections_per_second},
                       {"status", to_string(report.status)}};
  return result;
}

const bool registered = register_command(
    {"demo", "Dilate and erode the built-in bracket model; write PLY files and a PNG picture",
     [](CLI::App& sub, Context&) {
       auto o = std::make_shared<Demo_options>();
       sub.add_option("--output-dir", o->output_dir, "Where the results go")->capture_default_str();
       sub.add_option("--resolution", o->resolution, "Height of the picture in pixels")
           ->check(CLI::Range(64, 4096))
           ->capture_default_str();
       return std::function<int(Context&)>([o](Context& ctx) {
         const auto start = std::chrono::steady_clock::now();
         std::filesystem::create_directories(o->output_dir);
         const Triangle_soup bracket = demo_bracket_soup();
         Mesh_sampling_options sampling;
         sampling.spacing = 0.01;  // ~30k points on the 1.35-diagonal bracket
         sampling.seed = ctx.seed;
         sampling.callback = ctx.progress("sampling");
         const Oriented_point_cloud input = sample_triangle_soup(bracket, sampling);
         Pss_parameters pss;
         pss.callback = ctx.progress("surface");
         const auto surface = make_point_set_surface(Surface_kind::apss, input, pss);

         // A ball of radius 0.08 > half the slot width (0.0625) closes the slot; the cube erosion keeps
         // the bracket's flat faces and sharp edges while thinning the upright.
         const Oriented_point_cloud dilated =
             run(ctx, *surface, Ball_element(0.08), Morphology_side::dilation, sampling.spacing, "dilation");
         const Oriented_point_cloud eroded =
             run(ctx, *surface, Cube_element(0.03), Morphology_side::erosion, sampling.spacing, "erosion");

         namespace fs = std::filesystem;
         const fs::path dir(o->output_dir);
         save_points(ctx, (dir / "bracket.ply").string(), input, false, "input");
         save_points(ctx, (dir / "bracket_dilated.ply").string(), dilated, false, "dilated");
         save_points(ctx, (dir / "bracket_eroded.ply").string(), eroded, false, "eroded");

         Vector3 lo, hi;
         bounding_box({&input, &dilated, &eroded}, lo, hi);
         const Camera camera = frame_bounding_box(lo, hi, o->resolution, o->resolution,
                                                  Vector3(-0.55, -0.45, -1.0), Vector3(0, 1, 0));
         std::vector<Image> panels;
         const Rgb colours[3] = {{150, 150, 150}, {70, 130, 220}, {230, 140, 50}};
         const Oriented_point_cloud* clouds[3] = {&eroded, &input, &dilated};
         for (int c = 0; c < 3; ++c) {
           Render_cloud rc;
           rc.cloud = clouds[c];
           rc.colour = colours[c];
           panels.push_back(render_points({rc}, camera));
         }
         const std::string picture = (dir / "bracket.png").string();
         write_png(picture, side_by_side(panels));
         ctx.report["picture"] = picture;
         ctx.report["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
         ctx.info("demo: built-in bracket (" + std::to_string(input.size()) + " points) eroded by a cube (" +
                  std::to_string(eroded.size()) + " points) and dilated by a ball (" +
                  std::to_string(dilated.size()) + " points)");
         ctx.info("demo: wrote " + (dir / "bracket.ply").string() + ", " + (dir / "bracket_eroded.ply").string() +
                  ", " + (dir / "bracket_dilated.ply").string() + " and the picture " + picture +
                  " (left to right: erosion, input, dilation)");
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
