// `pmorph collide A B`: TLDI collision and view-direction separation of two clouds (or sampled meshes).
#include "camera_options.h"
#include "cli.h"
#include "io_options.h"

#include <pmorph/collision/collide.h>
#include <pmorph/render/render_points.h>
#include <pmorph/render/splat_radii.h>

#include <iostream>

namespace pmorph::cli {
namespace {

struct Collide_command_options {
  std::string a, b, transform_a, transform_b, radius = "auto", png;
  double rho = Collision_options().compression_factor;
  // Oriented splats with stack surfaces by default: the configuration that meets issue 5's accuracy goals on
  // the benchmark's full grid (benchmark/README.md); --cylinders --no-stack-surfaces is the paper's test.
  bool solid = false, no_early_rejection = false, stack_surfaces = true, oriented_splats = true;
  Camera_options camera;
  Input_options in;
};

const bool registered = register_command(
    {"collide", "Collision and separation distance of two point clouds through their TLDIs",
     [](CLI::App& sub, Context&) {
       auto options = std::make_shared<Collide_command_options>();
       sub.add_option("a", options->a, "First point cloud or mesh")->required();
       sub.add_option("b", options->b, "Second point cloud or mesh")->required();
       sub.add_option("--transform-a", options->transform_a, "Row-major 4x4 matrix applied to A (16 numbers)");
       sub.add_option("--transform-b", options->transform_b, "Row-major 4x4 matrix applied to B (16 numbers)");
       sub.add_option("--rho", options->rho, "Thickness compression factor (Sec. 6.1)")->capture_default_str();
       sub.add_option("--radius", options->radius,
                      "Splat radius: auto (0.65 x distance to the 7th neighbour), a length, or % of the diagonal")
           ->capture_default_str();
       sub.add_option("--png", options->png, "Also render both clouds, colliding pixels in red");
       sub.add_flag("--solid", options->solid, "Closed clouds bound solids: containment counts as collision");
       sub.add_flag("--no-early-rejection", options->no_early_rejection, "Skip the early rejection test");
       sub.add_flag("--stack-surfaces,!--no-stack-surfaces", options->stack_surfaces,
                    "Also test the span between the front and back surfaces of stacked layers, not only the layers' "
                    "centres (default; --no-stack-surfaces: the paper's test)");
       sub.add_flag("--oriented-splats,!--cylinders", options->oriented_splats,
                    "Oriented splats along the inputs' normals (fitted to 10 neighbours when missing; default), or "
                    "the paper's view-aligned cylinders (--cylinders)");
       add_camera_options(sub, options->camera, false, 1024);
       add_input_options(sub, options->in);
       return std::function<int(Context&)>([options](Context& ctx) {
         if (!options->png.empty() && (options->png.size() < 4 || options->png.substr(options->png.size() - 4) != ".png"))
           throw Usage_error("--png: the output must be a .png file");
         if (!(options->rho >= 0)) throw Usage_error("--rho: must be >= 0");
         options->in.estimate_normals = !options->png.empty();
         Oriented_point_cloud a = load_points(ctx, options->a, options->in, "input_a");
         Oriented_point_cloud b = load_points(ctx, options->b, options->in, "input_b");
         apply_affine_transform(a, options->transform_a, "--transform-a");
         apply_affine_transform(b, options->transform_b, "--transform-b");
         Vector3 lo, hi;
         bounding_box({&a, &b}, lo, hi);
         Camera fallback;  // the paper's benchmark camera
         fallback.width = fallback.height = options->camera.resolution;
         const Camera camera = make_camera(options->camera, lo, hi, fallback);

         Splat_cloud sa, sb;
         sa.points = a.points;
         sb.points = b.points;
         if (options->radius == "auto") {
           if (!a.empty()) estimate_radii(sa, 7, 0.65, 1.0, true, ctx.progress("radii A"));
           if (!b.empty()) estimate_radii(sb, 7, 0.65, 1.0, true, ctx.progress("radii B"));
         } else {
           sa.radius = sb.radius = parse_size(options->radius, "--radius").resolve((hi - lo).norm());
         }
         if (options->oriented_splats) {
           for (auto [cloud, splats] : {std::pair{&a, &sa}, std::pair{&b, &sb}}) {
             if (cloud->empty()) continue;
             if (cloud->normals.size() == cloud->points.size())
               splats->normals = cloud->normals;
             else if (splats->points.size() > 10)  // PCA of 10 neighbours; a smaller cloud keeps cylinders
               estimate_normals(*splats);
           }
         }
         Collision_options collision;
         collision.compression_factor = options->rho;
         collision.solid = options->solid;
         collision.stack_surfaces = options->stack_surfaces;
         collision.early_rejection = !options->no_early_rejection;
         collision.callback = ctx.progress("collide");  // SIGINT: Operation_cancelled, exit 130, no PNG
         const Collision_result result = collide(sa, sb, camera, collision);

         ctx.report["collision"] = result.collides;
         ctx.report["distance"] = result.distance ? nlohmann::json(*result.distance) : nlohmann::json(nullptr);
         ctx.report["build_ms"] = result.build_ms;
         ctx.report["query_ms"] = result.query_ms;
         ctx.report["layers_a"] = result.layers_a;
         ctx.report["layers_b"] = result.layers_b;
         ctx.report["colliding_pixels"] = result.colliding_pixels.size();
         ctx.report["shared_pixels"] = result.shared_pixels;
         ctx.report["points_drawn_a"] = result.points_drawn_a;
         ctx.report["points_drawn_b"] = result.points_drawn_b;
         ctx.report["camera"] = camera_json(camera);
         ctx.report["rho"] = options->rho;
         if (result.points_drawn_a == 0 || result.points_drawn_b == 0)
           ctx.warn("a cloud has no point inside the camera's depth range [near, far]: nothing to compare");

         if (!options->png.empty()) {
           Render_options render;
           render.callback = ctx.progress("render");
           render.highlight_pixels.assign(std::size_t(camera.width) * camera.height, 0);
           for (std::uint32_t p : result.colliding_pixels) render.highlight_pixels[p] = 1;
           std::vector<Render_cloud> items(2);
           items[0].cloud = &a;
           items[0].radii = sa.radii;
           items[0].radius = sa.radius;
           items[1].cloud = &b;
           items[1].radii = sb.radii;
           items[1].radius = sb.radius;
           items[1].colour = Rgb{235, 170, 60};
           write_png(options->png, render_points(items, camera, render));
           ctx.report["png"] = options->png;
         }
         if (!ctx.json) {
           std::cout << "collision: " << (result.collides ? "yes" : "no") << '\n';
           if (result.distance && !result.collides) std::cout << "distance: " << *result.distance << '\n';
           if (!result.distance) std::cout << "distance: undefined (no pixel sees both clouds)\n";
           std::cout << "build: " << result.build_ms << " ms, query: " << result.query_ms << " ms, layers: "
                     << result.layers_a << " / " << result.layers_b << '\n';
         }
         return 0;
       });
     }});

}  // namespace
}  // namespace pmorph::cli
