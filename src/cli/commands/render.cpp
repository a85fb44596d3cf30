// `pmorph render IN... -o OUT.png`: shaded splats of one or more clouds (or sampled meshes), one colour each.
#include "camera_options.h"
#include "cli.h"
#include "io_options.h"

#include <pmorph/render/render_points.h>

#include <chrono>

namespace pmorph::cli {
namespace {

struct Render_command_options {
  std::vector<std::string> inputs;
  std::string output, radius = "auto";
  Camera_options camera;
  Input_options in;
};

const std::vector<Rgb> palette{{90, 140, 220}, {235, 170, 60}, {110, 190, 110},
                               {190, 110, 200}, {120, 200, 210}, {200, 200, 120}};

const bool registered = register_command(
    {"render", "Render point clouds as shaded splats to a PNG (auto-framed camera by default)",
     [](CLI::App& sub, Context&) {
       auto options = std::make_shared<Render_command_options>();
       sub.add_option("inputs", options->inputs, "Point clouds or meshes (meshes are sampled)")->required();
       sub.add_option("-o,--output", options->output, "Output PNG")->required();
       sub.add_option("--radius", options->radius,
                      "Splat radius: auto (0.65 x distance to the 7th neighbour), a length, or % of the diagonal")
           ->capture_default_str();
       add_camera_options(sub, options->camera, true, 1024);
       add_input_options(sub, options->in);
       return std::function<int(Context&)>([options](Context& ctx) {
         if (options->output.size() < 4 || options->output.substr(options->output.size() - 4) != ".png")
           throw Usage_error("-o: the output must be a .png file");
         options->in.estimate_normals = true;
         std::vector<Oriented_point_cloud> clouds;
         for (std::size_t k = 0; k < options->inputs.size(); ++k)
           clouds.push_back(load_points(ctx, options->inputs[k], options->in, "input_" + std::to_string(k)));
         std::vector<const Oriented_point_cloud*> pointers;
         pointers.reserve(clouds.size());
         for (const auto& c : clouds) pointers.push_back(&c);
         Vector3 lo, hi;
         bounding_box(pointers, lo, hi);
         const Camera camera = make_camera(options->camera, lo, hi, std::nullopt);
         std::vector<Render_cloud> items(clouds.size());
         for (std::size_t k = 0; k < clouds.size(); ++k) {
           items[k].cloud = &clouds[k];
           items[k].colour = palette[k % palette.size()];
           if (options->radius != "auto") items[k].radius = parse_size(options->radius, "--radius").resolve((hi - lo).norm());
         }
         const auto start = std::chrono::steady_clock::now();
         Render_options render;
         render.callback = ctx.progress("render");  // SIGINT: Operation_cancelled, exit 130, no PNG
         const Image image = render_points(items, camera, render);
         const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
         write_png(options->output, image);
         ctx.report["output"] = options->output;
         ctx.report["camera"] = camera_json(camera);
         ctx.report["render_ms"] = ms;
         ctx.info("wrote " + options->output);
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
